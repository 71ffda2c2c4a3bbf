/* match.c - one tug-of-war match (SPEC section 5): decide, orient (the
 * simulations are match_runs.c's).
 *
 * Mirror symmetry by construction: the physics is mirror-symmetric, but a
 * numerical integration of (A, B) and of (B, A) differs by rounding, and
 * near a tie rounding could name different winners. So every pair is
 * simulated in one canonical orientation and the other orientation is
 * obtained by mirroring the numbers (negating x, exchanging the sides),
 * which makes swap(A, B) give exactly -x1 and the same winner. */
#include "match_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *tow_match_tiebreak_name(tow_match_tiebreak t)
{
    switch (t) {
    case TOW_MATCH_TIEBREAK_NONE:       return "none";
    case TOW_MATCH_TIEBREAK_X_INTEGRAL: return "x_integral";
    case TOW_MATCH_TIEBREAK_EXCITATION: return "excitation_integral";
    case TOW_MATCH_TIEBREAK_SEED:       return "seed";
    case TOW_MATCH_TIEBREAK_FAILURE:    return "failure";
    }
    return "none";
}

void tow_match_sim_options(tow_sim_options *opt, int with_trajectory)
{
    tow_sim_options_default(opt);
    opt->motion = TOW_MOTION_FREE;
    opt->start_m = 0.0;
    opt->speed_m_s = 0.0;
    opt->duration_s = TOW_MATCH_DURATION_S;
    opt->passive_on = 0;            /* the tournament rules switch passive force off */
    opt->sample_interval_s = with_trajectory ? TOW_MATCH_SAMPLE_S : 0.0;
}

void tow_match_entrant(tow_bracket_entry *out, const char *id, const char *file,
                       const tow_muscle *muscle, const char *sha256)
{
    memset(out, 0, sizeof *out);
    snprintf(out->id, sizeof out->id, "%s", id ? id : "");
    snprintf(out->file, sizeof out->file, "%s", file ? file : "");
    snprintf(out->muscle_name, sizeof out->muscle_name, "%s", muscle ? muscle->name : "");
    snprintf(out->sha256, sizeof out->sha256, "%s", sha256 ? sha256 : "");
    out->qualifying_pull_m = NAN;
    out->muscle = muscle;
}

/* 1 when a should be muscle 1 of the canonical simulation of {a, b}. The
 * key must not depend on the request, so it is the house flag, then the id
 * (unique in a run). */
static int canonical_left(const tow_bracket_entry *a, const tow_bracket_entry *b)
{
    if (a->reference != b->reference)
        return a->reference;
    return strcmp(a->id, b->id) <= 0;
}

/* A seed of 0 means "not seeded" and ranks after every real seed. */
static int seed_rank(const tow_bracket_entry *e)
{
    return e->seed > 0 ? e->seed : 0x7fffffff;
}

void tow_match_decide(tow_match_result *r, const tow_bracket_entry *left,
                      const tow_bracket_entry *right)
{
    r->margin_m = fabs(r->x1_m);
    /* The failure rule: no simulation finished. The side whose state
     * stopped it loses; with no side to blame, the better seed wins (the
     * excitation integral could be bought by an entry that fails on purpose). */
    if (r->failure_rule == TOW_MATCH_FAILED_LEFT_LOSES ||
        r->failure_rule == TOW_MATCH_FAILED_RIGHT_LOSES) {
        r->winner_side = r->failure_rule == TOW_MATCH_FAILED_LEFT_LOSES ? 1 : 0;
        r->tiebreak = TOW_MATCH_TIEBREAK_FAILURE;
        return;
    }
    if (r->failure_rule == TOW_MATCH_FAILED_NO_SIDE)
        goto by_seed;
    if (r->x1_m < -TOW_MATCH_TIE_X_M) {          /* x(1) < 0 is muscle 1's side */
        r->winner_side = 0;
        r->tiebreak = TOW_MATCH_TIEBREAK_NONE;
        return;
    }
    if (r->x1_m > TOW_MATCH_TIE_X_M) {
        r->winner_side = 1;
        r->tiebreak = TOW_MATCH_TIEBREAK_NONE;
        return;
    }
    /* Tie 1: the side the block spent more of the match on. */
    if (fabs(r->x_integral_m_s) > TOW_MATCH_TIE_X_INTEGRAL_M_S) {
        r->winner_side = r->x_integral_m_s < 0 ? 0 : 1;
        r->tiebreak = TOW_MATCH_TIEBREAK_X_INTEGRAL;
        return;
    }
    /* Tie 2: the more economical muscle (smaller excitation integral). The
     * integrals are exact (a quadrature of the clamped excitation, exact for
     * its cubic pieces), so the band needs no certification. */
    double e0 = r->excitation_integral_s[0], e1 = r->excitation_integral_s[1];
    if (fabs(e0 - e1) > TOW_MATCH_TIE_EXCITATION_S) {
        r->winner_side = e0 < e1 ? 0 : 1;
        r->tiebreak = TOW_MATCH_TIEBREAK_EXCITATION;
        return;
    }
    /* Tie 3: the better seed; equal seeds (only outside a seeded run) fall
     * to the id so the chain always ends in a winner independent of side. */
by_seed:
    r->tiebreak = TOW_MATCH_TIEBREAK_SEED;
    int s0 = seed_rank(left), s1 = seed_rank(right);
    if (s0 != s1)
        r->winner_side = s0 < s1 ? 0 : 1;
    else
        r->winner_side = canonical_left(left, right) ? 0 : 1;
}

static void swap_d(double *a, double *b)
{
    double t = *a;
    *a = *b;
    *b = t;
}

void tow_match_mirror(tow_match_result *r)
{
    /* Negating 0.0 gives -0.0, which prints as "-0": keep an exact zero positive. */
    r->x1_m = r->x1_m == 0.0 ? 0.0 : -r->x1_m;
    r->x_dot1_m_s = r->x_dot1_m_s == 0.0 ? 0.0 : -r->x_dot1_m_s;
    r->x_integral_m_s = r->x_integral_m_s == 0.0 ? 0.0 : -r->x_integral_m_s;
    swap_d(&r->excitation_integral_s[0], &r->excitation_integral_s[1]);
    swap_d(&r->peak_force_N[0], &r->peak_force_N[1]);
    r->winner_side = 1 - r->winner_side;
    if (r->failure_rule == TOW_MATCH_FAILED_LEFT_LOSES)
        r->failure_rule = TOW_MATCH_FAILED_RIGHT_LOSES;
    else if (r->failure_rule == TOW_MATCH_FAILED_RIGHT_LOSES)
        r->failure_rule = TOW_MATCH_FAILED_LEFT_LOSES;
    for (int i = 0; i < r->trajectory.count; i++) {
        tow_sample *s = &r->trajectory.rows[i];
        s->x_m = s->x_m == 0.0 ? 0.0 : -s->x_m;
        s->x_dot_m_s = s->x_dot_m_s == 0.0 ? 0.0 : -s->x_dot_m_s;
        swap_d(&s->excitation[0], &s->excitation[1]);
        swap_d(&s->activation[0], &s->activation[1]);
        swap_d(&s->activation_dot[0], &s->activation_dot[1]);
        swap_d(&s->fiber_length_m[0], &s->fiber_length_m[1]);
        swap_d(&s->tendon_force_N[0], &s->tendon_force_N[1]);
    }
}

void tow_match_play(const tow_bracket_entry *left, const tow_bracket_entry *right,
                    int with_trajectory, tow_match_result *out)
{
    /* No orientation of our own: tow_simulate already runs every pair in one
     * canonical orientation and mirrors it, so swapping left and right
     * negates x(t) bit for bit. */
    match_run(left, right, with_trajectory, 0, out);
    tow_match_decide(out, left, right);
}

void tow_match_play_replayed(const tow_bracket_entry *left, const tow_bracket_entry *right,
                             int with_trajectory, int replays, tow_match_result *out)
{
    match_run(left, right, with_trajectory, replays, out);
    tow_match_decide(out, left, right);
}

void tow_match_play_fn(const tow_bracket_entry *left, const tow_bracket_entry *right,
                       int with_trajectory, tow_match_result *out, void *ctx)
{
    (void)ctx;
    tow_match_play(left, right, with_trajectory, out);
}

void tow_match_play_replayed_fn(const tow_bracket_entry *left, const tow_bracket_entry *right,
                                int with_trajectory, tow_match_result *out, void *ctx)
{
    tow_match_play_replayed(left, right, with_trajectory, ctx ? *(const int *)ctx : 0, out);
}

int tow_match_thin_trajectory(tow_match_result *r, double interval_s)
{
    tow_trajectory *t = &r->trajectory;
    if (t->count <= 2 || !(interval_s > 0))
        return 0;
    /* In place: samples are kept when they reach the next multiple of the
     * interval (with slack for rounding of the sample times), last one always. */
    int kept = 0;
    double next = t->rows[0].time_s;
    for (int i = 0; i < t->count; i++) {
        if (i == t->count - 1 || t->rows[i].time_s >= next - 1e-9 * interval_s) {
            t->rows[kept++] = t->rows[i];
            while (next <= t->rows[i].time_s + 1e-9 * interval_s)
                next += interval_s;
        }
    }
    t->count = kept;
    tow_sample *smaller = realloc(t->rows, (size_t)kept * sizeof *smaller);
    if (smaller) {
        t->rows = smaller;
        t->capacity = kept;
    }
    return 0;
}

double tow_match_pull_m(const tow_match_result *r, int side)
{
    if (r->failure_rule == TOW_MATCH_FAILED_LEFT_LOSES ||
        r->failure_rule == TOW_MATCH_FAILED_RIGHT_LOSES) {
        int loser = r->failure_rule == TOW_MATCH_FAILED_LEFT_LOSES ? 0 : 1;
        return side == loser ? -TOW_SUPPORT_GAP_M : TOW_SUPPORT_GAP_M;
    }
    double p = side == 0 ? -r->x1_m : r->x1_m;
    return p == 0.0 ? 0.0 : p;
}

void tow_match_result_free(tow_match_result *r)
{
    if (!r)
        return;
    free(r->failure);
    free(r->trajectory.rows);
    memset(r, 0, sizeof *r);
}
