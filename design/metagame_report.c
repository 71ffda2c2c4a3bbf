/* metagame_report.c - the tables, files and plot of `tow metagame`
 * (tow_design.h). Everything written is built from the result alone
 * (nothing from the clock), so a seed gives the same folder. */
#include "tow_design.h"
#include "tow_plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void tow_metagame_table_header(FILE *out)
{
    fprintf(out, "%5s  %-24s %6s %7s %11s %11s  %-24s %11s %11s %7s  %s\n", "round", "design",
            "before", "wins", "worst_mm", "mean_mm", "worst_against", "prev_vs_mm",
            "objective", "evals", "status");
}

void tow_metagame_table_row(FILE *out, const tow_metagame_round *r, const tow_design_field *pop)
{
    char prev[32];
    if (isnan(r->previous_vs_new_m))
        snprintf(prev, sizeof prev, "-");
    else
        snprintf(prev, sizeof prev, "%+.3f", 1000 * r->previous_vs_new_m);
    fprintf(out, "%5d  %-24s %6d %3d/%-3d %+11.3f %+11.3f  %-24s %11s %+11.6f %7ld  %s\n",
            r->round, pop->entries[r->member].id, r->before_count, r->wins, r->before_count,
            1000 * r->worst_pull_m, 1000 * r->mean_pull_m, pop->entries[r->worst_opponent].id,
            prev, r->objective, r->evals, r->ok ? "ok" : "FAILED");
}

void tow_metagame_standings(FILE *out, const tow_metagame_round *r, const tow_design_field *pop,
                        int top)
{
    int n = top > 0 && top < r->standing_count ? top : r->standing_count;
    fprintf(out, "  standings after round %d (league of %d members):\n", r->round,
            r->standing_count);
    fprintf(out, "  %4s  %-24s %7s %5s %11s %11s  %s\n", "rank", "member", "points", "wins",
            "worst_mm", "mean_mm", "source");
    for (int k = 0; k < n; k++) {
        const tow_metagame_standing *s = &r->standings[k];
        fprintf(out, "  %4d  %-24s %7.1f %5d %+11.3f %+11.3f  %s\n", s->rank,
                pop->entries[s->member].id, s->points, s->wins, 1000 * s->worst_pull_m,
                1000 * s->mean_pull_m, pop->sources[s->member]);
    }
}

static char *rounds_text(tow_metagame_mode mode, const tow_design_job_options *o, const tow_metagame_result *res,
                         const tow_design_field *pop)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return NULL;
    fprintf(f, "tow metagame: %d rounds, mode %s, %d initial members, %ld evaluations per round, "
               "seed %lu, %d variants\n"
               "worst_mm / mean_mm: the round's design as written against the members before it;\n"
               "prev_vs_mm: the previous round's design against it (negative: the new one wins);\n"
               "status ok: it beats every member before it.\n\n",
            res->round_count, tow_metagame_mode_name(mode), res->initial_count, o->evals, o->seed,
            o->variants);
    tow_metagame_table_header(f);
    for (int i = 0; i < res->round_count; i++)
        tow_metagame_table_row(f, &res->rounds[i], pop);
    if (fclose(f)) {
        free(buf);
        return NULL;
    }
    return buf;
}

static char *rounds_csv(const tow_metagame_result *res, const tow_design_field *pop)
{
    tow_strbuf b = {0};
    tow_strbuf_puts(&b, "round,design,before,wins,worst_pull_m,mean_pull_m,worst_against,"
                        "previous_vs_new_m,objective,evals,ok\n");
    for (int i = 0; i < res->round_count; i++) {
        const tow_metagame_round *r = &res->rounds[i];
        char w[32], m[32], p[32], o[32];
        tow_strbuf_printf(&b, "%d,%s,%d,%d,%s,%s,%s,%s,%s,%ld,%d\n", r->round,
                          pop->entries[r->member].id, r->before_count, r->wins,
                          tow_format_exact(w, sizeof w, r->worst_pull_m),
                          tow_format_exact(m, sizeof m, r->mean_pull_m),
                          pop->entries[r->worst_opponent].id,
                          isnan(r->previous_vs_new_m) ? ""
                                                      : tow_format_exact(p, sizeof p, r->previous_vs_new_m),
                          tow_format_exact(o, sizeof o, r->objective), r->evals, r->ok);
    }
    return tow_strbuf_finish(&b);
}

static char *standings_text(const tow_metagame_result *res, const tow_design_field *pop)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return NULL;
    for (int i = 0; i < res->round_count; i++) {
        tow_metagame_standings(f, &res->rounds[i], pop, 0);
        fputc('\n', f);
    }
    if (fclose(f)) {
        free(buf);
        return NULL;
    }
    return buf;
}

#define SET(o, k, v) tow_json_set(&b, (o), (k), (v))
#define ADD(a, v) tow_json_append(&b, (a), (v))

static void round_json(tow_json *bp, json_t *x, const tow_metagame_round *r,
                       const tow_design_field *pop)
{
    tow_json b = {0};
    SET(x, "round", json_integer(r->round));
    SET(x, "design", json_string(pop->entries[r->member].id));
    SET(x, "before", json_integer(r->before_count));
    SET(x, "ok", json_boolean(r->ok));
    SET(x, "wins", json_integer(r->wins));
    SET(x, "worst_pull_m", json_real(r->worst_pull_m));
    SET(x, "mean_pull_m", json_real(r->mean_pull_m));
    SET(x, "worst_against", json_string(pop->entries[r->worst_opponent].id));
    SET(x, "previous_vs_new_m",
        isnan(r->previous_vs_new_m) ? json_null() : json_real(r->previous_vs_new_m));
    SET(x, "objective", json_real(r->objective));
    SET(x, "evals", json_integer(r->evals));
    json_t *st = SET(x, "standings", tow_json_array(&b));
    for (int k = 0; k < r->standing_count; k++) {
        const tow_metagame_standing *s = &r->standings[k];
        json_t *y = ADD(st, tow_json_object(&b));
        SET(y, "rank", json_integer(s->rank));
        SET(y, "member", json_string(pop->entries[s->member].id));
        SET(y, "points", json_real(s->points));
        SET(y, "wins", json_integer(s->wins));
        SET(y, "worst_pull_m", json_real(s->worst_pull_m));
        SET(y, "mean_pull_m", json_real(s->mean_pull_m));
    }
    bp->failed |= b.failed;
}

static char *result_json(tow_metagame_mode mode, const tow_design_job_options *o,
                         const tow_metagame_result *res, const tow_design_field *pop)
{
    tow_json b = {0};
    json_t *root = tow_json_object(&b);
    SET(root, "mode", json_string(tow_metagame_mode_name(mode)));
    SET(root, "seed", json_integer((json_int_t)o->seed));
    SET(root, "evals_per_round", json_integer(o->evals));
    SET(root, "variants", json_integer(o->variants));
    SET(root, "initial_count", json_integer(res->initial_count));
    json_t *members = SET(root, "population", tow_json_array(&b));
    for (int i = 0; i < pop->count; i++) {
        json_t *m = ADD(members, tow_json_object(&b));
        SET(m, "id", json_string(pop->entries[i].id));
        SET(m, "source", json_string(pop->sources[i]));
    }
    json_t *rounds = SET(root, "rounds", tow_json_array(&b));
    for (int i = 0; i < res->round_count; i++)
        round_json(&b, ADD(rounds, tow_json_object(&b)), &res->rounds[i], pop);
    return tow_json_dump(&b, root, JSON_INDENT(2) | JSON_REAL_PRECISION(12));
}

static int margins_data(FILE *const *out, const void *ctx)
{
    const tow_metagame_result *res = ctx;
    for (int i = 0; i < res->round_count; i++) {
        const tow_metagame_round *r = &res->rounds[i];
        fprintf(out[0], "%d %.9g %.9g ", r->round, 1000 * r->worst_pull_m, 1000 * r->mean_pull_m);
        if (isnan(r->previous_vs_new_m))
            fprintf(out[0], "NaN\n");
        else
            fprintf(out[0], "%.9g\n", 1000 * r->previous_vs_new_m);
    }
    return 0;
}

/* Two panels: the mean pull is tens of mm, the worst pull and the
 * previous design's pull against the new one are hundredths of a mm
 * among strong designs; on one axis those two would sit on the zero
 * line. The lower panel marks the tie band (|x(1)| <= 0.001 mm). */
static void margins_body(FILE *f, const char *const *paths, const void *ctx)
{
    const tow_metagame_result *res = ctx;
    fprintf(f, "set multiplot layout 2,1 title 'tow metagame: each round''s design against "
               "the %d+ members before it'\n", res->initial_count);
    fputs("set grid\nset xtics 1\nset datafile missing 'NaN'\nset key top right\n"
          "set offsets 0.2, 0.2, graph 0.15, graph 0.15\nset xzeroaxis lt -1\n"
          "set ylabel 'mean pull (mm)'\nunset xlabel\nplot ", f);
    plot_quote(f, paths[0]);
    fputs(" using 1:3 with linespoints pt 5 title 'new design: mean pull vs. everything "
          "before it'\nset xlabel 'round'\nset ylabel 'pull (mm)'\nset key below\nplot ", f);
    plot_quote(f, paths[0]);
    fputs(" using 1:2 with linespoints lw 2 pt 7 title 'new design: worst pull vs. everything "
          "before it', '' using 1:4 with linespoints pt 9 title 'previous round''s design vs. "
          "the new one', 0.001 with lines dt 2 lc rgb 'gray50' title 'tie band (0.001 mm)', "
          "-0.001 with lines dt 2 lc rgb 'gray50' notitle\nunset multiplot\n", f);
}

/* The margins plot, margins.png and margins.svg in the output folder
 * (atomic, in its manifest, like every other file there). */
static int write_plot(const tow_metagame_result *res, tow_outdir *dir)
{
    plot_figure fig = {"metagame", 900, 720, 1, {"margins.dat"}, margins_data, margins_body, res};
    plot_dest dest = {dir, TOW_REPLACE_BACKUP};
    return plot_figure_render(&fig, "margins", &dest);
}

static int put(tow_outdir *d, const char *name, char *text, tow_diag_list *diag)
{
    if (!text) {
        tow_diag_add(diag, TOW_DIAG_ERROR, tow_outdir_path(d), 0, "%s: out of memory", name);
        return -1;
    }
    int rc = tow_outdir_write(d, name, text, strlen(text), diag);
    free(text);
    return rc;
}

int tow_metagame_write(const char *path, int plot, tow_metagame_mode mode,
                       const tow_design_job_options *o, const tow_metagame_result *res,
                       const tow_design_field *pop, tow_diag_list *diag)
{
    tow_outdir *dir = tow_outdir_open(path, 1, diag);
    tow_outdir *sub = dir ? tow_outdir_sub(dir, "population", diag) : NULL;
    int rc = sub ? 0 : -1;
    if (rc == 0)
        rc = put(dir, "rounds.txt", rounds_text(mode, o, res, pop), diag);
    if (rc == 0)
        rc = put(dir, "rounds.csv", rounds_csv(res, pop), diag);
    if (rc == 0)
        rc = put(dir, "standings.txt", standings_text(res, pop), diag);
    if (rc == 0)
        rc = put(dir, "metagame.json", result_json(mode, o, res, pop), diag);
    for (int i = 0; rc == 0 && i < pop->count; i++) {
        char name[TOW_ENTRY_ID_MAX + 16];
        snprintf(name, sizeof name, "%02d_%s.msl", i + 1, pop->entries[i].id);
        rc = tow_outdir_write(sub, name, pop->texts[i], strlen(pop->texts[i]), diag);
    }
    if (rc == 0 && plot)
        rc = write_plot(res, dir);
    if (rc == 0)
        rc = tow_outdir_finish(dir, diag);
    tow_outdir_close(sub);
    tow_outdir_close(dir);
    return rc;
}
