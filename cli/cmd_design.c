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
#include "check_report.h"
#include "design_output.h"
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
          "  --plot PREFIX      also plot the sensitivity table to PREFIX.png and PREFIX.svg\n"
          "                     (a trailing .png or .svg is taken off)\n\n"
          "Exit status: 0 a legal design was written; 1 the search failed (or found\n"
          "nothing legal); 2 a wrong call or a file that cannot be used.\n", out);
}

enum { OPT_START = 1, OPT_OUT, OPT_PLOT, OPT_HELP };

static int parse(int argc, char **argv, design_args *a)
{
    memset(a, 0, sizeof *a);
    design_common_defaults(&a->c);
    a->out = "designed.msl";
    struct option opts[64];
    int n = 0;
    for (; n < DESIGN_COMMON_COUNT; n++)
        opts[n] = DESIGN_COMMON_OPTIONS[n];
    opts[n++] = (struct option){"start", required_argument, NULL, OPT_START};
    opts[n++] = (struct option){"out", required_argument, NULL, OPT_OUT};
    opts[n++] = (struct option){"plot", required_argument, NULL, OPT_PLOT};
    opts[n++] = (struct option){"help", no_argument, NULL, OPT_HELP};
    opts[n] = (struct option){NULL, 0, NULL, 0};
    int c, idx;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
        int handled = design_common_option("design", c, optarg, argc, argv, &a->c);
        if (handled < 0)
            return -1;
        if (handled)
            continue;
        switch (c) {
        case 'h': case OPT_HELP: usage(stdout); return 1;
        case OPT_START: case OPT_OUT: case OPT_PLOT:
            if (!*optarg) {
                fprintf(stderr, "tow design: --%s needs a non-empty value\n", opts[idx].name);
                return -1;
            }
            if (c == OPT_START) a->start = optarg;
            else if (c == OPT_OUT) a->out = optarg;
            else {
                plot_strip_extension(optarg); /* --plot fig.png: fig.png and fig.svg */
                a->plot = optarg;
            }
            break;
        default:
            cli_bad_option("design", c, argc, argv);
            return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "tow design: unexpected argument '%s' (see tow design --help)\n",
                argv[optind]);
        return -1;
    }
    return design_common_finish("design", &a->c);
}

/* A --start file as a design point. */
static int load_start(const design_args *a, const tow_design_space *sp, tow_design_point *p)
{
    tow_diag_list diag = {0};
    tow_muscle start;
    int rc = tow_entry_load_one(a->start, &start, &diag);
    tow_diag_print(&diag, stderr);
    tow_diag_free(&diag);
    if (rc) {
        fprintf(stderr, "tow design: --start %s must load as exactly one muscle\n", a->start);
        return -1;
    }
    char why[256];
    int clamped = tow_design_point_from_model(sp, &start, p, why, sizeof why);
    tow_muscle_free(&start);
    if (clamped < 0) {
        fprintf(stderr, "tow design: --start %s: %s\n", a->start, why);
        return -1;
    }
    if (clamped > 0)
        fprintf(stderr, "tow design: warning: --start %s: %d variable%s moved into the rules' "
                        "ranges\n", a->start, clamped, clamped == 1 ? "" : "s");
    return 0;
}

/* The answer as written against the --validate field (no variants: the
 * file itself, as a tournament would play it). */
static int validate(const design_args *a, const tow_design_space *sp,
                    const tow_design_field *field, const tow_design_point *best,
                    tow_design_eval *out)
{
    tow_design_problem pb;
    design_problem(&a->c, sp, field, &pb);
    pb.variants = 0;
    if (tow_design_evaluate(&pb, best, out) != 0) {
        fprintf(stderr, "tow design: out of memory\n");
        return -1;
    }
    return 0;
}

int cmd_design(int argc, char **argv)
{
    design_args a;
    int rc = parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    tow_rules rules;
    if (tow_cli_load_rules("tow design", a.c.rules, &rules) != 0)
        return 2;
    int status = 2;
    tow_design_field field, vfield;
    tow_design_field_init(&field);
    tow_design_field_init(&vfield);
    tow_design_result *res = calloc(1, sizeof *res);
    tow_design_point *start = malloc(sizeof *start);
    tow_design_eval validation = {0};
    int have_validation = 0;
    tow_design_sensitivity rows[TOW_DESIGN_VARS_MAX];
    char *text = NULL, *comment = NULL;
    tow_diag_list diag = {0};
    tow_design_space space;
    if (!res || !start) {
        fprintf(stderr, "tow design: out of memory\n");
        goto out;
    }
    if (tow_design_space_init(&space, &rules, a.c.family, a.c.shape, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        goto out;
    }
    if (design_load_fields("design", &a.c, &rules, &field, &vfield) != 0)
        goto out;
    if (a.start && load_start(&a, &space, start) != 0)
        goto out;

    tow_design_problem pb;
    design_problem(&a.c, &space, &field, &pb);
    tow_design_options opt;
    design_search_options(&a.c, &opt);
    opt.starts = a.start ? start : NULL;
    opt.start_count = a.start ? 1 : 0;
    design_progress ps;
    design_progress_init(&ps, "design");
    if (!a.c.quiet) {
        opt.progress = design_on_progress;
        opt.progress_ctx = &ps;
    }
    double t0 = design_now_s();
    int run = tow_design_run(&pb, &opt, res, &diag);
    double search_s = design_now_s() - t0;
    if (!a.c.quiet && ps.tty)
        fputc('\n', stderr);
    tow_diag_print(&diag, stderr);
    if (run != 0) {
        status = 1;
        goto out;
    }
    long sens_evals = tow_design_sensitivity_table(&pb, &res->best, res->best_eval.objective, rows);
    if (sens_evals < 0) {
        fprintf(stderr, "tow design: out of memory\n");
        goto out;
    }
    if (vfield.count > 0) {
        if (validate(&a, &space, &vfield, &res->best, &validation) != 0)
            goto out;
        have_validation = 1;
    }

    design_report rep = {&a, &rules, &pb, &field, res, rows, &vfield,
                         have_validation ? &validation : NULL, search_s, sens_evals, NULL};
    comment = design_comment(&rep);
    text = comment ? tow_design_msl_text(&res->best, a.c.name, comment) : NULL;
    if (!text) {
        fprintf(stderr, "tow design: out of memory\n");
        goto out;
    }
    /* Under tow-mpi every rank has played every batch and holds the same
     * answer; rank 0 alone writes it (two writers would race, the second
     * keeping the first's file as a backup) and the others exit with its
     * status. */
    if (!tow_parallel_is_root()) {
        status = 0;
        goto out;
    }
    /* Never destroy a user's file: an existing --out is kept as FILE.~N~. */
    char kept[4400] = "";
    if (tow_write_file(a.out, text, strlen(text), TOW_REPLACE_BACKUP, kept, sizeof kept, NULL,
                       &diag) != 0) {
        tow_diag_print(&diag, stderr);
        goto out;
    }
    if (kept[0])
        fprintf(stderr, "tow design: the previous %s is kept as %s\n", a.out, kept);
    /* The written file, judged exactly as `tow check` judges it. */
    tow_entry chk;
    tow_entry_options judge = {&rules};
    if (tow_entry_load(a.out, &judge, &chk) != 0 || !chk.report.valid) {
        fprintf(stderr, "tow design: internal error: the written entry %s does not pass the "
                        "check (see tow check %s)\n", a.out, a.out);
        tow_entry_free(&chk);
        status = 1;
        goto out;
    }
    rep.check = &chk.report;
    if (a.plot && design_plot_sensitivity(&rep, a.plot) != 0) {
        tow_entry_free(&chk);
        status = 1;
        goto out;
    }
    if (a.c.json)
        design_print_json(&rep, stdout);
    else
        design_print_text(&rep, stdout);
    tow_entry_free(&chk);
    status = 0;
out:
    free(text);
    free(comment);
    if (have_validation)
        tow_design_eval_free(&validation);
    if (res)
        tow_design_result_free(res);
    free(res);
    free(start);
    tow_design_field_free(&field);
    tow_design_field_free(&vfield);
    tow_diag_free(&diag);
    tow_rules_free(&rules);
    return status;
}
