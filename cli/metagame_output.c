/* metagame_output.c - the tables, files and plot of `tow metagame`
 * (metagame_output.h). Everything written is built from the result alone
 * (nothing from the clock), so a seed gives the same folder. */
#include "metagame_output.h"
#include "tow_plot.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void metagame_table_header(FILE *out)
{
    fprintf(out, "%5s  %-24s %6s %7s %11s %11s  %-24s %11s %11s %7s  %s\n", "round", "design",
            "before", "wins", "worst_mm", "mean_mm", "worst_against", "prev_vs_mm",
            "objective", "evals", "status");
}

void metagame_table_row(FILE *out, const tow_metagame_round *r, const tow_design_field *pop)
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

void metagame_standings(FILE *out, const tow_metagame_round *r, const tow_design_field *pop,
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

static char *rounds_text(const metagame_args *a, const tow_metagame_result *res,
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
            res->round_count, tow_metagame_mode_name(a->mode), res->initial_count, a->c.evals,
            a->c.seed, a->c.variants);
    metagame_table_header(f);
    for (int i = 0; i < res->round_count; i++)
        metagame_table_row(f, &res->rounds[i], pop);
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
        metagame_standings(f, &res->rounds[i], pop, 0);
        fputc('\n', f);
    }
    if (fclose(f)) {
        free(buf);
        return NULL;
    }
    return buf;
}

static char *result_json(const metagame_args *a, const tow_metagame_result *res,
                         const tow_design_field *pop)
{
    json_t *o = json_object();
    json_object_set_new(o, "mode", json_string(tow_metagame_mode_name(a->mode)));
    json_object_set_new(o, "seed", json_integer((json_int_t)a->c.seed));
    json_object_set_new(o, "evals_per_round", json_integer(a->c.evals));
    json_object_set_new(o, "variants", json_integer(a->c.variants));
    json_object_set_new(o, "initial_count", json_integer(res->initial_count));
    json_t *members = json_array();
    for (int i = 0; i < pop->count; i++) {
        json_t *m = json_object();
        json_object_set_new(m, "id", json_string(pop->entries[i].id));
        json_object_set_new(m, "source", json_string(pop->sources[i]));
        json_array_append_new(members, m);
    }
    json_object_set_new(o, "population", members);
    json_t *rounds = json_array();
    for (int i = 0; i < res->round_count; i++) {
        const tow_metagame_round *r = &res->rounds[i];
        json_t *x = json_object();
        json_object_set_new(x, "round", json_integer(r->round));
        json_object_set_new(x, "design", json_string(pop->entries[r->member].id));
        json_object_set_new(x, "before", json_integer(r->before_count));
        json_object_set_new(x, "ok", json_boolean(r->ok));
        json_object_set_new(x, "wins", json_integer(r->wins));
        json_object_set_new(x, "worst_pull_m", json_real(r->worst_pull_m));
        json_object_set_new(x, "mean_pull_m", json_real(r->mean_pull_m));
        json_object_set_new(x, "worst_against", json_string(pop->entries[r->worst_opponent].id));
        json_object_set_new(x, "previous_vs_new_m",
                            isnan(r->previous_vs_new_m) ? json_null() : json_real(r->previous_vs_new_m));
        json_object_set_new(x, "objective", json_real(r->objective));
        json_object_set_new(x, "evals", json_integer(r->evals));
        json_t *st = json_array();
        for (int k = 0; k < r->standing_count; k++) {
            const tow_metagame_standing *s = &r->standings[k];
            json_t *y = json_object();
            json_object_set_new(y, "rank", json_integer(s->rank));
            json_object_set_new(y, "member", json_string(pop->entries[s->member].id));
            json_object_set_new(y, "points", json_real(s->points));
            json_object_set_new(y, "wins", json_integer(s->wins));
            json_object_set_new(y, "worst_pull_m", json_real(s->worst_pull_m));
            json_object_set_new(y, "mean_pull_m", json_real(s->mean_pull_m));
            json_array_append_new(st, y);
        }
        json_object_set_new(x, "standings", st);
        json_array_append_new(rounds, x);
    }
    json_object_set_new(o, "rounds", rounds);
    char *text = json_dumps(o, JSON_INDENT(2) | JSON_REAL_PRECISION(12));
    json_decref(o);
    return text;
}

/* The margins plot, margins.png and margins.svg in the output folder
 * (atomic, in its manifest, like every other file there). */
static int write_plot(const tow_metagame_result *res, const tow_design_field *pop,
                      tow_outdir *dir, tow_diag_list *diag)
{
    plot_session ps;
    if (plot_begin(&ps, "metagame"))
        return -1;
    int rc = -1;
    char *body = NULL;
    size_t size = 0;
    char data[300];
    plot_path(&ps, "margins.dat", data, sizeof data);
    FILE *d = fopen(data, "w");
    if (!d)
        goto out;
    for (int i = 0; i < res->round_count; i++) {
        const tow_metagame_round *r = &res->rounds[i];
        fprintf(d, "%d %.9g %.9g ", r->round, 1000 * r->worst_pull_m, 1000 * r->mean_pull_m);
        if (isnan(r->previous_vs_new_m))
            fprintf(d, "NaN\n");
        else
            fprintf(d, "%.9g\n", 1000 * r->previous_vs_new_m);
    }
    if (fclose(d))
        goto out;
    FILE *f = open_memstream(&body, &size);
    if (!f)
        goto out;
    /* Two panels: the mean pull is tens of mm, the worst pull and the
     * previous design's pull against the new one are hundredths of a mm
     * among strong designs; on one axis those two would sit on the zero
     * line. The lower panel marks the tie band (|x(1)| <= 0.001 mm). */
    fprintf(f, "set multiplot layout 2,1 title 'tow metagame: each round''s design against "
               "the %d+ members before it'\n", res->initial_count);
    fputs("set grid\nset xtics 1\nset datafile missing 'NaN'\nset key top right\n"
          "set offsets 0.2, 0.2, graph 0.15, graph 0.15\nset xzeroaxis lt -1\n"
          "set ylabel 'mean pull (mm)'\nunset xlabel\nplot ", f);
    plot_quote(f, data);
    fputs(" using 1:3 with linespoints pt 5 title 'new design: mean pull vs. everything "
          "before it'\nset xlabel 'round'\nset ylabel 'pull (mm)'\nset key below\nplot ", f);
    plot_quote(f, data);
    fputs(" using 1:2 with linespoints lw 2 pt 7 title 'new design: worst pull vs. everything "
          "before it', '' using 1:4 with linespoints pt 9 title 'previous round''s design vs. "
          "the new one', 0.001 with lines dt 2 lc rgb 'gray50' title 'tie band (0.001 mm)', "
          "-0.001 with lines dt 2 lc rgb 'gray50' notitle\nunset multiplot\n", f);
    if (fclose(f))
        goto out;
    (void)pop;
    (void)diag;
    plot_dest dest = {dir, TOW_REPLACE_BACKUP};       /* into the output folder, in its manifest */
    rc = plot_render(&ps, "margins", &dest, 900, 720, body);
out:
    free(body);
    plot_end(&ps);
    return rc;
}

static int put(tow_outdir *d, const char *name, char *text, tow_diag_list *diag)
{
    if (!text) {
        fprintf(stderr, "tow metagame: out of memory\n");
        return -1;
    }
    int rc = tow_outdir_write(d, name, text, strlen(text), diag);
    free(text);
    return rc;
}

int metagame_write(const metagame_args *a, const tow_metagame_result *res,
                   const tow_design_field *pop)
{
    tow_diag_list diag = {0};
    tow_outdir *dir = tow_outdir_open(a->out, 1, &diag);
    tow_outdir *sub = dir ? tow_outdir_sub(dir, "population", &diag) : NULL;
    int rc = sub ? 0 : -1;
    if (rc == 0)
        rc = put(dir, "rounds.txt", rounds_text(a, res, pop), &diag);
    if (rc == 0)
        rc = put(dir, "rounds.csv", rounds_csv(res, pop), &diag);
    if (rc == 0)
        rc = put(dir, "standings.txt", standings_text(res, pop), &diag);
    if (rc == 0)
        rc = put(dir, "metagame.json", result_json(a, res, pop), &diag);
    for (int i = 0; rc == 0 && i < pop->count; i++) {
        char name[TOW_ENTRY_ID_MAX + 16];
        snprintf(name, sizeof name, "%02d_%s.msl", i + 1, pop->entries[i].id);
        rc = tow_outdir_write(sub, name, pop->texts[i], strlen(pop->texts[i]), &diag);
    }
    if (rc == 0 && a->plot)
        rc = write_plot(res, pop, dir, &diag);
    if (rc == 0)
        rc = tow_outdir_finish(dir, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    tow_outdir_close(sub);
    tow_outdir_close(dir);
    return rc;
}
