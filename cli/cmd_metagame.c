/* cmd_metagame.c - `tow metagame`: designers against each other (issue 13).
 *
 * The command line of design/design_metagame.c: parse, load the initial
 * population (the training population of `tow design` by default), play the
 * rounds (each a `tow design` against the population as it stands), print
 * each round's row and standings as it ends, and write the folder. */
#include "cli_util.h"
#include "commands.h"
#include "design_options.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define METAGAME_ROUNDS_DEFAULT 5
#define METAGAME_STANDINGS_SHOWN 5  /* standings rows printed per round */

static void usage(FILE *out)
{
    fprintf(out,
        "usage: tow metagame [options]\n\n"
        "Iterated best responses over a population: each round designs a muscle against the\n"
        "population as it stands (as `tow design` does), adds it, and ranks every member in a\n"
        "league. Each round's row says how its design does as written against every member\n"
        "before it (status ok: it beats them all; FAILED: it could not) and how the previous\n"
        "round's design does against it. Every match is played in tournament conditions\n"
        "(passive fiber force off). See docs/design.md.\n\noptions:\n"
        "  --rounds N         designs to add (default %d)\n"
        "  --mode M           population (default: each round maximizes its worst case over\n"
        "                     the whole population) or fictitious (fictitious play: the mean\n"
        "                     over the history, the initial population weighted as one member)\n"
        "  --cold             do not also start each round from the previous design\n"
        "  --out DIR          output folder (default metagame): rounds.txt, rounds.csv,\n"
        "                     standings.txt, metagame.json, population/*.msl, margins.png/.svg\n"
        "  --no-plot          no margins.png/.svg (no gnuplot needed)\n",
        METAGAME_ROUNDS_DEFAULT);
    design_common_usage(out);
    fputs("\n(--against gives the initial population; --name is the designs' name stem;\n"
          "--evals is the budget of each round; round N uses seed + N - 1.)\n\n"
          "Exit status: 0 every round played (a round that failed to beat everyone is\n"
          "reported, not an error); 1 a round's search failed or the folder could not be\n"
          "written; 2 a wrong call or a file that cannot be used.\n", out);
}

/* The command line of `tow metagame`. */
typedef struct {
    design_common c;            /* the options shared with `tow design` */
    int rounds;                 /* --rounds */
    tow_metagame_mode mode;     /* --mode */
    int warm_start;             /* 0 with --cold: no start from the previous design */
    const char *out;            /* --out DIR */
    int plot;                   /* 0 with --no-plot */
} metagame_args;

enum { OPT_ROUNDS = 1, OPT_MODE, OPT_COLD, OPT_OUT, OPT_NO_PLOT };

static int own_option(int c, char *v, const char *name, void *ctx)
{
    metagame_args *a = ctx;
    switch (c) {
    case OPT_ROUNDS: return cli_int("metagame", name, v, 1, 1000, &a->rounds);
    case OPT_MODE:
        if (tow_metagame_mode_parse(v, &a->mode) != 0) {
            fprintf(stderr, "tow metagame: --mode takes population or fictitious, found '%s'\n",
                    v);
            return -1;
        }
        return 0;
    case OPT_COLD: a->warm_start = 0; return 0;
    case OPT_NO_PLOT: a->plot = 0; return 0;
    default: return cli_text("metagame", name, v, &a->out);
    }
}

static int parse(int argc, char **argv, metagame_args *a)
{
    memset(a, 0, sizeof *a);
    design_common_defaults(&a->c);
    a->rounds = METAGAME_ROUNDS_DEFAULT;
    a->mode = TOW_META_POPULATION;
    a->warm_start = 1;
    a->plot = 1;
    a->out = "metagame";
    static const struct option own[] = {
        {"rounds", required_argument, NULL, OPT_ROUNDS},
        {"mode", required_argument, NULL, OPT_MODE},
        {"cold", no_argument, NULL, OPT_COLD},
        {"out", required_argument, NULL, OPT_OUT},
        {"no-plot", no_argument, NULL, OPT_NO_PLOT},
        {NULL, 0, NULL, 0},
    };
    int rc = design_parse("metagame", argc, argv, own, own_option, a, usage, &a->c);
    if (rc == 0 && a->c.job.validate_count > 0) {
        fprintf(stderr, "tow metagame: --validate is for tow design (check the written\n"
                        "population with tow league instead)\n");
        return -1;
    }
    return rc;
}

typedef struct {
    int printed_header;         /* the table header is out */
    int quiet;                  /* --quiet */
    tow_design_progress_line progress;   /* the round's progress line */
    char prefix[48];            /* its prefix */
} round_printer;

static void on_round(const tow_metagame_round *r, const tow_design_field *pop, void *ctx)
{
    round_printer *rp = ctx;
    if (!rp->quiet && rp->progress.tty)
        fputc('\n', stderr);
    if (!rp->printed_header) {
        tow_metagame_table_header(stdout);
        rp->printed_header = 1;
    }
    tow_metagame_table_row(stdout, r, pop);
    tow_metagame_standings(stdout, r, pop, METAGAME_STANDINGS_SHOWN);
    fflush(stdout);
    snprintf(rp->prefix, sizeof rp->prefix, "metagame round %d", r->round + 1);
    tow_design_progress_line_init(&rp->progress, rp->prefix);
}

/* Write the folder: whatever rounds were played, also after a failed round. */
static int write_folder(const metagame_args *a, const tow_metagame_result *res,
                        const tow_design_field *pop, double t0)
{
    if (res->round_count == 0)
        return 0;
    tow_diag_list diag = {0};
    int rc = tow_metagame_write(a->out, a->plot, a->mode, &a->c.job, res, pop, &diag);
    cli_diag(&diag);
    if (rc == 0)
        printf("wrote %s/ (%d rounds in %.1f s)\n", a->out, res->round_count,
               tow_design_now_s() - t0);
    return rc;
}

int cmd_metagame(int argc, char **argv)
{
    metagame_args a;
    int rc = parse(argc, argv, &a);
    if (rc)
        return rc > 0 ? 0 : 2;
    tow_rules rules;
    tow_design_job job;
    tow_metagame_result res;
    memset(&res, 0, sizeof res);
    int status = design_setup("metagame", &a.c, &rules, &job);
    if (status != 0)
        goto out;
    tow_metagame_options mo = {.rounds = a.rounds, .mode = a.mode, .search = job.search,
                               .warm_start = a.warm_start};
    round_printer rp = {0, a.c.quiet, {0}, "metagame round 1"};
    tow_design_progress_line_init(&rp.progress, rp.prefix);
    if (!a.c.quiet) {
        mo.search.progress = tow_design_progress_print;
        mo.search.progress_ctx = &rp.progress;
    }
    printf("tow metagame: %d rounds, mode %s, %d initial members, %ld evaluations per round\n",
           a.rounds, tow_metagame_mode_name(a.mode), job.train.count, a.c.job.evals);
    double t0 = tow_design_now_s();
    tow_diag_list diag = {0};
    int run = tow_metagame_run(&job.train, &job.problem, &mo, on_round, &rp, &res, &diag);
    cli_diag(&diag);
    status = run == 0 ? 0 : 1;
    /* Under tow-mpi rank 0 alone writes the folder (see cmd_design.c). */
    if (tow_parallel_is_root() && write_folder(&a, &res, &job.train, t0) != 0)
        status = 1;
out:
    tow_metagame_result_free(&res);
    tow_design_job_free(&job);
    tow_rules_free(&rules);
    return status;
}
