/* design_sensitivity.c - the objective change when one variable moves by
 * +-5 % (tow_design.h), for the design report and its plot.
 *
 * Every legal move is one candidate of a single batch, so the table costs
 * one tow_match_run_all call however many variables there are. A move that
 * leaves the variable's range is not evaluated (and says so); one that
 * breaks a rule is evaluated by the pipeline only to name the rule. */
#include "tow_design.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

long tow_design_sensitivity_table(const tow_design_problem *pb, const tow_design_point *best,
                                  double best_objective, tow_design_sensitivity *rows)
{
    const tow_design_space *sp = pb->space;
    int n = sp->var_count, count = 0;
    tow_design_point *pts = malloc((size_t)2 * n * sizeof *pts);
    int *slot = malloc((size_t)2 * n * sizeof *slot);  /* row * 2 + direction of each candidate */
    tow_design_eval *ev = calloc((size_t)2 * n, sizeof *ev);
    if (!pts || !slot || !ev) {
        free(pts);
        free(slot);
        free(ev);
        return -1;
    }
    for (int i = 0; i < n; i++) {
        tow_design_sensitivity *row = &rows[i];
        memset(row, 0, sizeof *row);
        tow_design_var_name(sp, i, row->name, sizeof row->name);
        row->value = best->v[i];
        for (int d = 0; d < 2; d++) {
            double moved = best->v[i] * (d ? 1.0 + TOW_DESIGN_SENS_STEP : 1.0 - TOW_DESIGN_SENS_STEP);
            if (best->v[i] == 0.0) {
                row->status[d] = TOW_SENS_ZERO;
                snprintf(row->why[d], sizeof row->why[d], "value 0: no relative change");
                continue;
            }
            if (moved < sp->lo[i] || moved > sp->hi[i]) {
                row->status[d] = TOW_SENS_BOUND;
                snprintf(row->why[d], sizeof row->why[d], "outside [%g, %g]", sp->lo[i],
                         sp->hi[i]);
                continue;
            }
            double v[TOW_DESIGN_VARS_MAX];
            memcpy(v, best->v, sizeof v);
            v[i] = moved;
            tow_design_decode(sp, v, &pts[count]);
            slot[count++] = 2 * i + d;
        }
    }
    long rc = count;
    if (count > 0 && tow_design_evaluate_batch(pb, pts, count, ev) != 0)
        rc = -1;
    for (int k = 0; k < count; k++) {
        if (rc >= 0) {
            tow_design_sensitivity *row = &rows[slot[k] / 2];
            int d = slot[k] % 2;
            row->status[d] = ev[k].legal ? TOW_SENS_LEGAL : TOW_SENS_ILLEGAL;
            if (ev[k].legal)
                row->delta[d] = ev[k].objective - best_objective;
            else
                snprintf(row->why[d], sizeof row->why[d], "%.95s", ev[k].why);
        }
        tow_design_eval_free(&ev[k]);
    }
    free(pts);
    free(slot);
    free(ev);
    return rc;
}
