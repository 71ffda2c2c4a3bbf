/* match_reference.h - the SPEC 5 verdict of one plain run at a chosen
 * tolerance, for the tests and benches that check the match code
 * (match/match_runs.c: the failure chain, certification) against it.
 * Built from tow_simulate and tow_match_decide only, so it shares nothing
 * with what it checks but the decision rule itself. */
#ifndef TOW_MATCH_REFERENCE_H
#define TOW_MATCH_REFERENCE_H

#include "tow_bracket.h"

#include <stdio.h>
#include <string.h>

/* A bracket entry for muscle m, named id (file id.msl), with a seed. */
static inline void ref_entry(tow_bracket_entry *e, const tow_muscle *m, const char *id, int seed)
{
    memset(e, 0, sizeof *e);
    snprintf(e->id, sizeof e->id, "%s", id);
    snprintf(e->file, sizeof e->file, "%s.msl", id);
    e->muscle = m;
    e->seed = seed;
}

/* The verdict of one run of l v r: at the match's default tolerances when
 * rtol is 0, else at rtol (atol on x rtol/100, the replays' step limit).
 * *ok says whether the run finished; ws may be NULL (a workspace per call). */
static inline tow_match_result ref_verdict(tow_sim_workspace *ws, const tow_bracket_entry *l,
                                           const tow_bracket_entry *r, double rtol, int *ok)
{
    tow_sim_options o;
    tow_match_sim_options(&o, 0);
    if (rtol > 0) {
        o.rtol = rtol;
        o.atol_x_m = rtol / 100.0;
        o.max_steps = TOW_MATCH_CERTIFY_MAX_STEPS;
    }
    tow_sim_result s;
    *ok = (ws ? tow_simulate_in(ws, l->muscle, r->muscle, &o, &s, NULL)
              : tow_simulate(l->muscle, r->muscle, &o, &s, NULL)) == 0;
    tow_match_result m;
    memset(&m, 0, sizeof m);
    m.ok = 1;
    m.x1_m = s.x_final_m;
    m.x_integral_m_s = s.x_integral_m_s;
    m.excitation_integral_s[0] = s.excitation_integral[0];
    m.excitation_integral_s[1] = s.excitation_integral[1];
    tow_match_decide(&m, l, r);
    return m;
}

#endif
