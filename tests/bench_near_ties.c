/* bench_near_ties.c - certified winners on constructed near-ties (issue 17).
 *
 * For random legal pairs (tests/random_entry.h, and one in ten from the
 * attacker's space of tests/adversary.h: tiny forces, floor-touching
 * tendons, up to 999 points), the right entry's excitation is scaled by s
 * in [0, 1] and s is bisected until x(1) at the default tolerance is within
 * 2e-8 m of a target: a third at the band's edges (+-1e-6 m, within
 * 3e-7 m), a third inside the band, a third anywhere with |x(1)| < 1e-5 m. Each near-tie is played as a tournament match
 * from both sides (tow_match_play: certification included) and compared
 * with the SPEC 5 verdict on the same pair at rtol 1e-12. Prints `name:
 * value` lines; exit 1 if any certified winner differs from the reference.
 * Also counts how often the first run alone (what the engine did before
 * certification) would have named another winner.
 * Usage: bench_near_ties [COUNT] [SEED] [RULES] */
#include "adversary.h"
#include "random_entry.h"
#include "tow_bracket.h"
#include "match_reference.h"

#include <time.h>

/* Scale the excitation values of m (original values u0) by s. */
static void scale_excitation(tow_muscle *m, const double *u0, double s, double *buf)
{
    int n = m->excitation.n;
    for (int q = 0; q < n; q++)
        buf[q] = u0[q] * s;
    double *x = malloc((size_t)n * sizeof *x);
    memcpy(x, m->excitation.x, (size_t)n * sizeof *x);
    tow_fn_kind kind = m->excitation.kind;
    tow_function_free(&m->excitation);
    tow_function_init(&m->excitation, kind, TOW_EXTEND_HOLD, x, buf, n);
    free(x);
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    int want = argc > 1 ? atoi(argv[1]) : 1000;
    rnd_state r = {argc > 2 ? strtoull(argv[2], NULL, 10) : 1717ull};
    const char *rules_path = argc > 3 ? argv[3] : "constraints/rules.txt";
    tow_rules rules;
    tow_diag_list d = {0};
    if (tow_rules_read(rules_path, &rules, &d)) {
        fprintf(stderr, "bench_near_ties: cannot read %s\n", rules_path);
        return 2;
    }
    tow_sim_workspace *ws = tow_sim_workspace_create();
    long built = 0, tried = 0, mismatches = 0, mirror_breaks = 0, first_run_wrong = 0;
    long in_band = 0, runs_hist[4] = {0, 0, 0, 0}, uncertain = 0, failed = 0, adversarial = 0;
    double t0 = clock() / (double)CLOCKS_PER_SEC;
    static double u0[ADV_POINTS_MAX], buf[ADV_POINTS_MAX];
    while (built < want && tried < 50L * want) {
        tried++;
        tow_muscle a, b;
        int adv = tried % 10 == 0;
        if (adv) {
            double v[2 * ADV_VARS];
            for (int i = 0; i < 2 * ADV_VARS; i++)
                v[i] = rnd_uniform(&r, 0, 1);
            v[ADV_VARS] = 0.7 + 0.3 * v[ADV_VARS]; /* the scaled side must be able to win */
            char why[256];
            if (adv_make(&rules, v, "a", &a, NULL, why, sizeof why))
                continue;
            if (adv_make(&rules, v + ADV_VARS, "b", &b, NULL, why, sizeof why)) {
                tow_muscle_free(&a);
                continue;
            }
        } else {
            random_legal_muscle(&a, "a", &r);
            random_legal_muscle(&b, "b", &r);
        }
        if (!b.has_excitation || b.excitation.n > ADV_POINTS_MAX) {
            tow_muscle_free(&a);
            tow_muscle_free(&b);
            continue;
        }
        memcpy(u0, b.excitation.y, (size_t)b.excitation.n * sizeof *u0);
        tow_bracket_entry ea, eb;
        ref_entry(&ea, &a, "a", 1);
        ref_entry(&eb, &b, "b", 2);
        /* The target x(1): a third at the band's edges (+-1e-6 m, within
         * 3e-7), a third inside the band, a third anywhere within 1e-5 m. */
        double pick = rnd_uniform(&r, 0, 3), sign = rnd_uniform(&r, 0, 1) < 0.5 ? -1 : 1;
        double target = sign * (pick < 1 ? 1e-6 + rnd_uniform(&r, -3e-7, 3e-7)
                                : pick < 2 ? rnd_uniform(&r, 0, 1e-6) : rnd_uniform(&r, 0, 1e-5));
        double lo = 0.0, hi = 1.0, x = 1.0, g_lo = 0.0;
        int ok = 1;
        for (int it = 0; it < 80 && ok; it++) {
            double s = it == 0 ? 0.0 : it == 1 ? 1.0 : 0.5 * (lo + hi);
            scale_excitation(&b, u0, s, buf);
            tow_match_result m = ref_verdict(ws, &ea, &eb, 0.0, &ok);
            x = m.x1_m;
            double g = x - target;
            if (it == 0)
                g_lo = g;
            else if (it == 1 && (g < 0) == (g_lo < 0))
                break; /* x(1) does not pass the target as s goes from 0 to 1 */
            else if (it >= 2 && fabs(g) < 2e-8)
                break;
            else if (it >= 2 && (g < 0) == (g_lo < 0))
                lo = s;
            else if (it >= 2)
                hi = s;
        }
        if (ok && fabs(x) < 1e-5) {
            built++;
            adversarial += adv;
            in_band += fabs(x) <= TOW_MATCH_TIE_X_M;
            int ok_ref, ok_first;
            tow_match_result ref = ref_verdict(ws, &ea, &eb, TOW_MATCH_CERTIFY_RTOL_2, &ok_ref);
            tow_match_result first = ref_verdict(ws, &ea, &eb, 0.0, &ok_first);
            tow_match_result m1, m2;
            tow_match_play(&ea, &eb, 0, &m1);
            tow_match_play(&eb, &ea, 0, &m2);
            if (!ok_ref || !m1.ok)
                failed++;
            if (m1.winner_side != ref.winner_side || m2.winner_side != 1 - ref.winner_side) {
                mismatches++;
                printf("mismatch: pair %ld (seed state %llu): x1 %.6g ref %.6g runs %d\n", built,
                       (unsigned long long)r.state, m1.x1_m, ref.x1_m, m1.runs);
            }
            if (m2.x1_m != -m1.x1_m)
                mirror_breaks++;
            first_run_wrong += first.winner_side != ref.winner_side;
            runs_hist[m1.runs < 3 ? m1.runs : 3]++;
            uncertain += !m1.certain;
            tow_match_result_free(&m1);
            tow_match_result_free(&m2);
        }
        tow_muscle_free(&a);
        tow_muscle_free(&b);
    }
    double cpu = clock() / (double)CLOCKS_PER_SEC - t0;
    printf("near_ties: %ld (%ld from the attacker's space, %ld inside the tie band)\n", built,
           adversarial, in_band);
    printf("near_ties_pairs_tried: %ld\n", tried);
    printf("near_ties_winner_differs_from_rtol_1e-12: %ld\n", mismatches);
    printf("near_ties_first_run_alone_wrong: %ld\n", first_run_wrong);
    printf("near_ties_mirror_not_exact: %ld\n", mirror_breaks);
    printf("near_ties_decided_after_runs: 1: %ld  2: %ld  3: %ld\n", runs_hist[1], runs_hist[2],
           runs_hist[3]);
    printf("near_ties_not_certain_at_rtol_1e-12: %ld\n", uncertain);
    printf("near_ties_failures: %ld\n", failed);
    printf("near_ties_cpu_s: %.1f\n", cpu);
    tow_sim_workspace_free(ws);
    tow_match_thread_done();
    tow_rules_free(&rules);
    tow_diag_free(&d);
    return mismatches || mirror_breaks || failed || built < want ? 1 : 0;
}
