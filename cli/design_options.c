/* design_options.c - see design_options.h. */
#include "design_options.h"

#include "cli_util.h"

#include <stdlib.h>
#include <string.h>

/* Option codes above the printable range, so commands can add their own letters. */
enum {
    OPT_AGAINST = 1000, OPT_ARCHETYPES, OPT_VALIDATE, OPT_OBJECTIVE, OPT_EVALS, OPT_SEED,
    OPT_FAMILY, OPT_PULSES, OPT_KNOTS, OPT_SLOTS, OPT_VARIANTS, OPT_GLOBAL, OPT_LOCAL_STARTS,
    OPT_RULES, OPT_NAME, OPT_JOBS, OPT_JSON, OPT_QUIET
};

const struct option DESIGN_COMMON_OPTIONS[] = {
    {"against", required_argument, NULL, OPT_AGAINST},
    {"archetypes", required_argument, NULL, OPT_ARCHETYPES},
    {"validate", required_argument, NULL, OPT_VALIDATE},
    {"objective", required_argument, NULL, OPT_OBJECTIVE},
    {"evals", required_argument, NULL, OPT_EVALS},
    {"seed", required_argument, NULL, OPT_SEED},
    {"family", required_argument, NULL, OPT_FAMILY},
    {"pulses", required_argument, NULL, OPT_PULSES},
    {"knots", required_argument, NULL, OPT_KNOTS},
    {"slots", required_argument, NULL, OPT_SLOTS},
    {"variants", required_argument, NULL, OPT_VARIANTS},
    {"global", required_argument, NULL, OPT_GLOBAL},
    {"local-starts", required_argument, NULL, OPT_LOCAL_STARTS},
    {"rules", required_argument, NULL, OPT_RULES},
    {"name", required_argument, NULL, OPT_NAME},
    {"jobs", required_argument, NULL, OPT_JOBS},
    {"json", no_argument, NULL, OPT_JSON},
    {"quiet", no_argument, NULL, OPT_QUIET},
    {NULL, 0, NULL, 0},
};
const int DESIGN_COMMON_COUNT = (int)(sizeof DESIGN_COMMON_OPTIONS / sizeof DESIGN_COMMON_OPTIONS[0]) - 1;

void design_common_defaults(design_common *a)
{
    memset(a, 0, sizeof *a);
    tow_design_job_options_default(&a->job);
}

/* --against PATH [PATH...]: the paths up to the next option. */
static int take_paths(const char *cmd, const char *opt, const char *v, int argc, char **argv,
                      const char **paths, int *count)
{
    for (;;) {
        if (*count == TOW_DESIGN_PATHS_MAX) {
            fprintf(stderr, "tow %s: at most %d %s paths\n", cmd, TOW_DESIGN_PATHS_MAX, opt);
            return -1;
        }
        paths[(*count)++] = v;
        if (optind >= argc || argv[optind][0] == '-')
            return 0;
        v = argv[optind++];
    }
}

int design_common_option(const char *cmd, int c, const char *v, int argc, char **argv,
                         design_common *a)
{
    long n;
    double d;
    tow_design_job_options *o = &a->job;
    switch (c) {
    case OPT_AGAINST:
        return take_paths(cmd, "--against", v, argc, argv, o->against, &o->against_count) ? -1 : 1;
    case OPT_VALIDATE:
        return take_paths(cmd, "--validate", v, argc, argv, o->validate, &o->validate_count) ? -1 : 1;
    case OPT_OBJECTIVE:
        if (tow_design_objective_parse(v, &o->objective) != 0) {
            fprintf(stderr, "tow %s: --objective takes worst, mean or wins, found '%s'\n", cmd, v);
            return -1;
        }
        return 1;
    case OPT_FAMILY:
        if (tow_design_family_parse(v, &o->family) != 0) {
            fprintf(stderr, "tow %s: --family takes train, pulses or grid, found '%s'\n", cmd, v);
            return -1;
        }
        a->family_given = 1;
        return 1;
    case OPT_ARCHETYPES:
        return cli_int(cmd, "--archetypes", v, 0, 10000, &o->archetypes) ? -1 : 1;
    case OPT_EVALS:
        if (cli_long(cmd, "--evals", v, 1, 100000000L, &n)) return -1;
        o->evals = n;
        return 1;
    case OPT_SEED:
        if (cli_long(cmd, "--seed", v, 0, 2147483647L, &n)) return -1;
        o->seed = (unsigned long)n;
        return 1;
    case OPT_PULSES: case OPT_KNOTS: case OPT_SLOTS: {
        long hi = c == OPT_PULSES ? TOW_DESIGN_PULSES_MAX : TOW_DESIGN_SHAPE_MAX;
        const char *opt = c == OPT_PULSES ? "--pulses" : c == OPT_KNOTS ? "--knots" : "--slots";
        if (cli_int(cmd, opt, v, 1, hi, &o->shape)) return -1;
        a->shape_option = c == OPT_PULSES ? 'p' : c == OPT_KNOTS ? 'k' : 'g';
        return 1;
    }
    case OPT_VARIANTS:
        return cli_int(cmd, "--variants", v, 0, TOW_DESIGN_VARIANTS_MAX, &o->variants) ? -1 : 1;
    case OPT_GLOBAL:
        if (cli_double(cmd, "--global", v, &d)) return -1;
        if (d < 0 || d > 1) {
            fprintf(stderr, "tow %s: --global takes a share of the budget from 0 to 1, found '%s'\n",
                    cmd, v);
            return -1;
        }
        o->global_fraction = d;
        return 1;
    case OPT_LOCAL_STARTS:
        return cli_int(cmd, "--local-starts", v, 1, TOW_DESIGN_STARTS_MAX + 1, &o->local_starts) ? -1 : 1;
    case OPT_JOBS:
        return cli_int(cmd, "--jobs", v, 1, 1024, &o->threads) ? -1 : 1;
    case OPT_RULES:
        a->rules = v;
        return cli_text(cmd, "--rules", v, &o->rules_path) ? -1 : 1;
    case OPT_NAME:
        return cli_text(cmd, "--name", v, &o->name) ? -1 : 1;
    case OPT_JSON:  a->json = 1;  return 1;
    case OPT_QUIET: a->quiet = 1; return 1;
    }
    return 0;
}

int design_common_finish(const char *cmd, design_common *a)
{
    /* A shape option names its family; given with another family it is a mistake. */
    static const struct { char opt; tow_design_family family; const char *name; } shapes[] = {
        {'p', TOW_EXC_PULSES, "--pulses"}, {'k', TOW_EXC_TRAIN, "--knots"},
        {'g', TOW_EXC_GRID, "--slots"}};
    for (int i = 0; i < 3; i++)
        if (a->shape_option == shapes[i].opt) {
            if (a->family_given && a->job.family != shapes[i].family) {
                fprintf(stderr, "tow %s: %s belongs to --family %s, not %s\n", cmd, shapes[i].name,
                        tow_design_family_name(shapes[i].family), tow_design_family_name(a->job.family));
                return -1;
            }
            a->job.family = shapes[i].family;
        }
    char why[96];
    if (tow_design_name_check(a->job.name, why, sizeof why) != 0) {
        fprintf(stderr, "tow %s: --name %s\n", cmd, why);
        return -1;
    }
    return 0;
}

int design_setup(const char *cmd, const design_common *a, tow_rules *rules, tow_design_job *job)
{
    char prog[64];
    snprintf(prog, sizeof prog, "tow %s", cmd);
    memset(job, 0, sizeof *job);
    if (tow_cli_load_rules(prog, a->rules, rules) != 0)
        return 2;
    tow_diag_list diag = {0};
    int rc = tow_design_job_init(job, &a->job, rules, &diag);
    cli_diag(&diag);
    if (rc == TOW_DESIGN_JOB_NO_OPPONENT)
        fprintf(stderr, "tow %s: no legal opponent to design against (give --against)\n", cmd);
    else if (rc == TOW_DESIGN_JOB_NO_VALIDATE)
        fprintf(stderr, "tow %s: no legal entry in the --validate field\n", cmd);
    return rc ? 2 : 0;
}

void design_common_usage(FILE *out)
{
    fprintf(out,
        "  --against PATH...  training opponents: .msl files and folders of them (default:\n"
        "                     the training population: %d generated archetypes and the\n"
        "                     shipped strong designs of constraints/population/); illegal\n"
        "                     ones are skipped with a warning\n"
        "  --archetypes N     generated archetypes in the training field (default %d without\n"
        "                     --against, 0 with it)\n"
        "  --validate PATH... also report the margins against this field (never trained on)\n"
        "  --objective O      worst (default: the smallest pull over the field), mean, or\n"
        "                     wins (matches won, the mean pull ordering equal counts)\n"
        "  --evals N          search budget in evaluations (default %d, one epoch; one\n"
        "                     evaluation plays every opponent once per variant; a larger\n"
        "                     budget adds epochs and never gives a worse answer)\n"
        "  --seed S           seed of the variants' signs and of --global (default 1): same\n"
        "                     seed, same file\n"
        "  --family F         excitation: train (default: a pulse train with a duty envelope),\n"
        "                     pulses (K free pulses) or grid (M slots, one level each)\n"
        "  --knots M          duty knots of a train (default %d; 1 to %d)\n"
        "  --pulses K         pulses of the pulses family (default %d; 1 to %d)\n"
        "  --slots M          slots of the grid family (default %d; 1 to %d)\n"
        "  --variants N       perturbed copies a candidate is also judged as, moved by the\n"
        "                     precision a student writes (default %d; 0 to %d; 0 = off)\n"
        "  --global F         share of the budget for NLopt ISRES first (default 0)\n"
        "  --local-starts N   starts the local search begins with (default %d)\n"
        "  --name NAME        the muscle's name (default designed)\n"
        "  --rules FILE       rules file (default: the shipped constraints/rules.txt)\n"
        "  --jobs N           matches of one batch in parallel (default: all cores);\n"
        "                     results are identical whatever N\n"
        "  --json             print the report as JSON\n"
        "  --quiet            no progress line on stderr\n",
        TOW_DESIGN_ARCHETYPES_DEFAULT, TOW_DESIGN_ARCHETYPES_DEFAULT, TOW_DESIGN_EVALS_DEFAULT,
        TOW_DESIGN_KNOTS_DEFAULT, TOW_DESIGN_SHAPE_MAX, TOW_DESIGN_PULSES_DEFAULT,
        TOW_DESIGN_PULSES_MAX, TOW_DESIGN_SLOTS_DEFAULT, TOW_DESIGN_SHAPE_MAX,
        TOW_DESIGN_VARIANTS_DEFAULT, TOW_DESIGN_VARIANTS_MAX, TOW_DESIGN_LOCAL_STARTS_DEFAULT);
}

int design_parse(const char *cmd, int argc, char **argv, const struct option *own,
                 design_own_option take, void *ctx, void (*usage)(FILE *), design_common *a)
{
    struct option opts[64];
    int n = 0;
    for (; n < DESIGN_COMMON_COUNT; n++)
        opts[n] = DESIGN_COMMON_OPTIONS[n];
    for (int i = 0; own[i].name && n < 62; i++)
        opts[n++] = own[i];
    opts[n++] = (struct option){"help", no_argument, NULL, 'h'};
    opts[n] = (struct option){NULL, 0, NULL, 0};
    int c, idx;
    cli_getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, &idx)) != -1) {
        int handled = design_common_option(cmd, c, optarg, argc, argv, a);
        if (handled < 0)
            return -1;
        if (handled)
            continue;
        if (c == 'h') {
            usage(stdout);
            return 1;
        }
        if (c >= 1 && c <= DESIGN_OWN_MAX) {
            char name[64];
            snprintf(name, sizeof name, "--%s", opts[idx].name);
            if (take(c, optarg, name, ctx) != 0)
                return -1;
            continue;
        }
        cli_bad_option_among(cmd, c, argc, argv, opts);
        return -1;
    }
    if (optind < argc) {
        fprintf(stderr, "tow %s: unexpected argument '%s' (see tow %s --help)\n", cmd,
                argv[optind], cmd);
        return -1;
    }
    return design_common_finish(cmd, a);
}
