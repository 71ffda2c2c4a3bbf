/* cmd_design.c - `tow design`: search for a strong legal muscle (issues 6, 13).
 *
 * The command line of the design stage (design/tow_design.h): parse, load
 * the fields, run the search, write the answer as a commented entry, check
 * the written file as `tow check` would, and report the margins (against the
 * training field and a --validate field), the search and a sensitivity
 * table (and plot). The output file depends only on the inputs, the seed and
 * the budget (never on timing or --jobs), so the same seed gives the same
 * bytes; timings go to stdout only. */
#include "cli_util.h"
#include "tow_entry.h"
#include "commands.h"
#include "design_options.h"
#include "tow_plot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fputs("usage: tow design [options]\n\n"
          "Search the rules' design space (F0, l0, lsT, alpha0, vmax, tau_act, tau_deact and the\n"
          "excitation) for the muscle that pulls the block furthest toward its own side at\n"
          "t = 1 s against a training field, in its worst case over the field and over copies\n"
          "of itself moved by the precision a student writes: structured starts at the corners\n"
          "of the rules, then NLopt COBYLA from the best starts by successive halving, then a\n"
          "polish. Every match is played in tournament conditions (passive fiber force off).\n"
          "See docs/design.md.\n\noptions:\n", out);
    design_common_usage(out);
    fputs("  --start FILE.msl   also start from this muscle (repaired into the rules if needed)\n"
          "  --out FILE         the entry to write (default designed.msl; an existing file is\n"
          "                     kept as FILE.~N~)\n"
          "  --digits D         significant digits of every value written (default 4; 1 to\n"
          "                     17, 17 = exact): the file is judged again as rounded, its\n"
          "                     margin shown beside the unrounded one, and its excitation\n"
          "                     has as few steps as keep the worst pull within 1 %\n"
          "  --plot PREFIX      also plot the sensitivity table to PREFIX.png and PREFIX.svg\n"
          "                     (a trailing .png or .svg is taken off)\n\n"
          "With --json, variables and each pull_m are the written file's (rounded),\n"
          "unrounded_variables and unrounded_pull_m the search's answer before rounding.\n\n"
          "Exit status: 0 a legal design was written; 1 the search failed (or found\n"
          "nothing legal); 2 a wrong call or a file that cannot be used.\n", out);
}

/* The command line of `tow design`. */
typedef struct {
    design_common c;            /* the options shared with `tow metagame` */
    const char *start;          /* --start FILE, or NULL */
    const char *out;            /* --out: the entry to write */
    const char *plot;           /* --plot PREFIX: the sensitivity plot, or NULL */
} design_args;

enum { OPT_START = 1, OPT_OUT, OPT_PLOT, OPT_DIGITS };

static int own_option(int c, char *v, const char *name, void *ctx)
{
    design_args *a = ctx;
    switch (c) {
    case OPT_DIGITS: return cli_int("design", name, v, 1, 17, &a->c.job.digits);
    case OPT_PLOT:
        if (cli_text("design", name, v, &a->plot))
            return -1;
        plot_strip_extension(v); /* --plot fig.png: fig.png and fig.svg */
        return 0;
    default: return cli_text("design", name, v, c == OPT_START ? &a->start : &a->out);
    }
}

static int parse(int argc, char **argv, design_args *a)
{
    memset(a, 0, sizeof *a);
    design_common_defaults(&a->c);
    a->out = "designed.msl";
    static const struct option own[] = {
        {"start", required_argument, NULL, OPT_START},
        {"out", required_argument, NULL, OPT_OUT},
        {"plot", required_argument, NULL, OPT_PLOT},
        {"digits", required_argument, NULL, OPT_DIGITS},
        {NULL, 0, NULL, 0},
    };
    return design_parse("design", argc, argv, own, own_option, a, usage, &a->c);
}

/* A --start file as the search's first start. 0 or -1 (printed). */
static int load_start(const char *path, const tow_design_job *job, tow_design_point *p)
{
    tow_diag_list diag = {0};
    char why[256];
    int moved = tow_design_job_start_point(job, path, p, why, sizeof why, &diag);
    cli_diag(&diag);
    if (moved == -1)
        fprintf(stderr, "tow design: --start %s must load as exactly one muscle\n", path);
    else if (moved == -2)
        fprintf(stderr, "tow design: --start %s: %s\n", path, why);
    else if (moved > 0)
        fprintf(stderr, "tow design: warning: --start %s: %d variable%s moved into the rules' "
                        "ranges\n", path, moved, moved == 1 ? "" : "s");
    return moved < 0 ? -1 : 0;
}

/* The search with its progress line. 0, or the exit status. */
static int search(const design_args *a, tow_design_job *job, tow_design_outcome *oc)
{
    tow_design_progress_line ps;
    tow_design_progress_line_init(&ps, "design");
    if (!a->c.quiet) {
        job->search.progress = tow_design_progress_print;
        job->search.progress_ctx = &ps;
    }
    tow_diag_list diag = {0};
    int run = tow_design_job_run(job, oc, &diag);
    if (!a->c.quiet && ps.tty)
        fputc('\n', stderr);
    cli_diag(&diag);
    if (run == TOW_DESIGN_RUN_MEMORY)
        fprintf(stderr, "tow design: out of memory\n");
    return run == 0 ? 0 : run == TOW_DESIGN_RUN_FAILED ? 1 : 2;
}

/* The answer as a file, checked, plotted and reported. The exit status. */
static int report(const design_args *a, const tow_rules *rules, const tow_design_job *job,
                  const tow_design_outcome *oc)
{
    tow_design_report rep = {a->out, a->plot, rules, &a->c.job, job, oc, NULL};
    char *comment = tow_design_report_comment(&rep);
    char *text = comment ? tow_design_msl_text(&oc->written.point, a->c.job.name, comment)
                         : NULL;
    char *json = NULL;
    free(comment);
    if (!text) {
        fprintf(stderr, "tow design: out of memory\n");
        return 2;
    }
    /* Under tow-mpi every rank has played every batch and holds the same
     * answer; rank 0 alone writes it (two writers would race, the second
     * keeping the first's file as a backup) and the others exit with its
     * status. */
    if (!tow_parallel_is_root()) {
        free(text);
        return 0;
    }
    tow_entry chk;
    memset(&chk, 0, sizeof chk);
    int status = tow_design_write_entry(a->out, text, rules, &chk, stderr);
    rep.check = &chk.report;
    if (status == 0 && a->plot && tow_design_plot_sensitivity(&rep, a->plot) != 0)
        status = 1;
    if (status == 0 && a->c.json && !(json = tow_design_report_json(&rep)))
        status = 2;     /* (out of memory: nothing printed) */
    if (status == 0 && json)
        printf("%s\n", json);
    else if (status == 0)
        tow_design_report_text(&rep, stdout);
    tow_entry_free(&chk);
    free(json);
    free(text);
    return status;
}

int cmd_design(int argc, char **argv)
{
    design_args a;
    int rc = parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    tow_rules rules;
    tow_design_job job;
    tow_design_outcome oc;
    tow_design_point start;
    memset(&oc, 0, sizeof oc);
    int status = design_setup("design", &a.c, &rules, &job);
    if (status == 0 && a.start && load_start(a.start, &job, &start) != 0)
        status = 2;
    if (status == 0 && a.start) {
        job.search.starts = &start;
        job.search.start_count = 1;
    }
    if (status == 0)
        status = search(&a, &job, &oc);
    if (status == 0)
        status = report(&a, &rules, &job, &oc);
    tow_design_outcome_free(&oc);
    tow_design_job_free(&job);
    tow_rules_free(&rules);
    return status;
}
