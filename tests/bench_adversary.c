/* bench_adversary.c - adversarial searches over the rules' space (issue 17).
 *
 * A student who attacks the solver instead of the checker: NLopt searches
 * pairs of legal entries (tests/adversary.h: the rules' ranges, tiny forces,
 * floor-touching tendons, up to 999 excitation points; every candidate is a
 * file `tow check` passes) for the worst the engine can be made to do:
 *
 *   events  the most mode changes (events) and solver steps in one match, at
 *           the tournament's tolerance and at the tightest replay (rtol
 *           1e-12); a failed simulation scores above everything
 *   error   the largest |x(1) at the default tolerance - x(1) at rtol 1e-12|
 *   bound   the largest ratio of that error to the certification's a priori
 *           bound for the run (tow_match_bound_m: it grows with the steps);
 *           a ratio above 1 would let a wrong winner stand unreplayed
 *
 * Global search (NLopt GN_CRS2_LM) alternating with local refinement
 * (LN_SBPLX) from the best so far and from random corner-biased starts,
 * until SECONDS have passed. Prints `name: value` lines and writes the worst
 * pair as OUTDIR/MODE-left.msl and -right.msl (checked legal again).
 * Usage: bench_adversary events|error|bound SECONDS [SEED] [OUTDIR] [RULES] */
#include "adversary.h"
#include "tow_bracket.h"

#include <nlopt.h>
#include <sys/stat.h>
#include <time.h>

#define NV (2 * ADV_VARS)

typedef struct {
    int error_mode;             /* 0: events and steps, 1: x(1) error, 2: error / bound */
    const tow_rules *rules;     /* the rules every candidate is checked against */
    tow_sim_workspace *ws;      /* solver memory */
    double deadline;            /* CLOCK_MONOTONIC seconds */
    long evals;                 /* objective evaluations */
    long illegal;               /* candidates the checker refused (should stay 0) */
    long failures;              /* simulations that failed */
    double best;                /* best score */
    double best_x[NV];          /* its variables */
    long events_max[2];         /* most events: [0] default tolerance, [1] rtol 1e-12 */
    long steps_max[2];          /* most steps, likewise */
    double error_max_m;         /* largest |x1 default - x1 tight| */
    double ratio_max;           /* largest |x1 default - x1 tight| / a priori bound */
    char failure[256];          /* the first failure's message */
    char illegal_why[256];      /* the first refusal's reason */
    const char *outdir;         /* where the worst pair and failing pairs are written */
    const char *mode;           /* "events" or "error" */
} search;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

static void options_at(tow_sim_options *o, double rtol)
{
    tow_match_sim_options(o, 0);
    if (rtol > 0) {
        o->rtol = rtol;
        o->atol_x_m = rtol / 100.0;
        o->max_steps = 1000000; /* the certification replays' limit */
    }
}

static int write_file(const char *path, const char *text);

/* Write the pair x as OUTDIR/TAG-left.msl and -right.msl (checked again). */
static int save_pair(const search *s, const double *x, const char *tag)
{
    int legal = 1;
    for (int i = 0; i < 2; i++) {
        tow_muscle m;
        char *text = NULL, why[256], path[4096];
        const char *name = i ? "right" : "left";
        if (adv_make(s->rules, x + i * ADV_VARS, name, &m, &text, why, sizeof why) == 0) {
            tow_muscle_free(&m);
            snprintf(path, sizeof path, "%s/%s-%s.msl", s->outdir, tag, name);
            if (write_file(path, text) != 0)
                legal = 0;
            free(text);
        } else {
            legal = 0;
        }
    }
    return legal;
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    search *s = data;
    if (now_s() > s->deadline)
        return s->error_mode ? 0.0 : -1.0; /* NLopt stops on its own maxtime too */
    s->evals++;
    tow_muscle m[2];
    char why[256];
    int built = 0;
    for (int i = 0; i < 2; i++) {
        if (adv_make(s->rules, x + i * ADV_VARS, i ? "right" : "left", &m[i], NULL, why,
                     sizeof why) != 0) {
            if (!s->illegal++)
                snprintf(s->illegal_why, sizeof s->illegal_why, "%s", why);
            for (int k = 0; k < built; k++)
                tow_muscle_free(&m[k]);
            return -1.0;
        }
        built++;
    }
    double score = 0.0, x1[2] = {0, 0};
    long steps0 = 0;
    const double rtol[2] = {0.0, 1e-12};
    for (int level = 0; level < 2; level++) {
        tow_sim_options o;
        options_at(&o, rtol[level]);
        tow_sim_result r;
        int rc = tow_simulate_in(s->ws, &m[0], &m[1], &o, &r, NULL);
        if (rc != 0 || !isfinite(r.x_final_m)) {
            if (s->failures++ < 20) { /* each failing pair is a test case */
                char tag[64];
                snprintf(tag, sizeof tag, "%s-failure%ld", s->mode, s->failures);
                save_pair(s, x, tag);
                printf("failure %ld at rtol %g: %s (%s/%s-*.msl)\n", s->failures,
                       o.rtol, r.failure, s->outdir, tag);
            }
            if (!s->failure[0])
                snprintf(s->failure, sizeof s->failure, "%s", r.failure);
            score = 10.0 + level;
            continue;
        }
        x1[level] = r.x_final_m;
        if (level == 0)
            steps0 = r.steps;
        if (r.events > s->events_max[level])
            s->events_max[level] = r.events;
        if (r.steps > s->steps_max[level])
            s->steps_max[level] = r.steps;
        if (!s->error_mode)
            score = fmax(score, fmax(r.events / 10000.0, r.steps / (double)o.max_steps));
    }
    if (s->error_mode && score < 10.0) {
        double error = fabs(x1[0] - x1[1]), ratio = error / tow_match_bound_m(3e-8, steps0);
        s->error_max_m = fmax(s->error_max_m, error);
        s->ratio_max = fmax(s->ratio_max, ratio);
        score = s->error_mode == 2 ? ratio : error;
    }
    if (score > s->best) {
        s->best = score;
        memcpy(s->best_x, x, sizeof s->best_x);
        save_pair(s, x, s->mode);
        printf("eval %ld: score %.6g  events %ld/%ld  steps %ld/%ld  error %.3g m  ratio %.3g\n",
               s->evals, score, s->events_max[0], s->events_max[1], s->steps_max[0],
               s->steps_max[1], s->error_max_m, s->ratio_max);
    }
    tow_muscle_free(&m[0]);
    tow_muscle_free(&m[1]);
    return score;
}

static double uniform(uint64_t *z)
{
    return (double)(tow_bracket_splitmix64(z) >> 11) / 9007199254740992.0;
}

/* A start biased to the corners: each variable at 0, at 1 or anywhere. */
static void corner_start(uint64_t *z, double *x)
{
    for (int i = 0; i < NV; i++) {
        double r = uniform(z);
        x[i] = r < 0.25 ? 0.0 : r < 0.5 ? 1.0 : uniform(z);
    }
}

static void run(nlopt_algorithm alg, search *s, double *x, int maxeval, double step)
{
    double remaining = s->deadline - now_s();
    if (remaining <= 0)
        return;
    nlopt_opt opt = nlopt_create(alg, NV);
    double lo[NV], hi[NV], dx[NV];
    for (int i = 0; i < NV; i++) {
        lo[i] = 0.0;
        hi[i] = 1.0;
        dx[i] = step;
    }
    nlopt_set_lower_bounds(opt, lo);
    nlopt_set_upper_bounds(opt, hi);
    nlopt_set_max_objective(opt, objective, s);
    nlopt_set_maxeval(opt, maxeval);
    nlopt_set_maxtime(opt, remaining);
    if (step > 0)
        nlopt_set_initial_step(opt, dx);
    double f;
    nlopt_optimize(opt, x, &f); /* every outcome (maxeval, maxtime, roundoff) is fine here */
    nlopt_destroy(opt);
}

static int write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fputs(text, f);
    return fclose(f);
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (argc < 3 || (strcmp(argv[1], "events") && strcmp(argv[1], "error") &&
                     strcmp(argv[1], "bound"))) {
        fprintf(stderr, "usage: bench_adversary events|error|bound SECONDS [SEED] [OUTDIR] [RULES]\n");
        return 2;
    }
    search s;
    memset(&s, 0, sizeof s);
    s.error_mode = !strcmp(argv[1], "error") ? 1 : !strcmp(argv[1], "bound") ? 2 : 0;
    double seconds = atof(argv[2]);
    uint64_t z = argc > 3 ? strtoull(argv[3], NULL, 10) : 17;
    const char *outdir = argc > 4 ? argv[4] : "build/adversary";
    const char *rules_path = argc > 5 ? argv[5] : "constraints/rules.txt";
    tow_rules rules;
    tow_diag_list d = {0};
    if (tow_rules_read(rules_path, &rules, &d)) {
        fprintf(stderr, "bench_adversary: cannot read %s\n", rules_path);
        return 2;
    }
    s.rules = &rules;
    s.outdir = outdir;
    s.mode = argv[1];
    mkdir(outdir, 0777);
    s.ws = tow_sim_workspace_create();
    s.best = -INFINITY;
    double t0 = now_s();
    s.deadline = t0 + seconds;
    nlopt_srand(z);
    /* Starts: the ghost of issue 17 (tiny force, 30 deg, tendon at the
     * floor's slack, 999 tiny steps) against a strong entry; then corners. */
    double x[NV];
    for (int i = 0; i < NV; i++)
        x[i] = 0.5;
    const double ghost[ADV_VARS] = {0.0, 0.8, 0.1, 0.5, 0.0, 1.0, 0.05, 0.0,
                                    0.0, 1.0, 0.04, 1.0, 0.2, 0.1, 0.3, 0.5};
    memcpy(x, ghost, sizeof ghost);
    x[ADV_VARS + 0] = 1.0;
    for (int round = 0; now_s() < s.deadline; round++) {
        run(NLOPT_LN_SBPLX, &s, x, 600, 0.1);
        corner_start(&z, x);
        run(NLOPT_GN_CRS2_LM, &s, x, 4000, 0.0);
        memcpy(x, s.best_x, sizeof x);
        run(NLOPT_LN_SBPLX, &s, x, 800, 0.02);
        corner_start(&z, x);
        printf("round %d: %.0f s, %ld evaluations, best %.6g\n", round, now_s() - t0, s.evals,
               s.best);
    }
    printf("adversary_mode: %s\n", argv[1]);
    printf("adversary_seconds: %.0f\n", now_s() - t0);
    printf("adversary_evaluations: %ld\n", s.evals);
    printf("adversary_illegal_candidates: %ld%s%s\n", s.illegal, s.illegal ? "  first: " : "",
           s.illegal_why);
    printf("adversary_failures: %ld%s%s\n", s.failures, s.failure[0] ? "  first: " : "", s.failure);
    printf("adversary_events_max: %ld (rtol 1e-12: %ld)\n", s.events_max[0], s.events_max[1]);
    printf("adversary_steps_max: %ld (rtol 1e-12: %ld)\n", s.steps_max[0], s.steps_max[1]);
    if (s.error_mode) {
        printf("adversary_x1_error_max_m: %.3g\n", s.error_max_m);
        printf("adversary_error_to_bound_max: %.3g\n", s.ratio_max);
    }
    /* The worst pair, as files, checked again. */
    int legal = s.evals > 0 && save_pair(&s, s.best_x, argv[1]);
    printf("adversary_worst_pair: %s/%s-left.msl %s/%s-right.msl\n", outdir, argv[1], outdir,
           argv[1]);
    printf("adversary_worst_pair_legal: %s\n", legal ? "yes" : "no");
    tow_sim_workspace_free(s.ws);
    tow_match_thread_done();
    tow_rules_free(&rules);
    tow_diag_free(&d);
    return s.failures ? 1 : 0;
}
