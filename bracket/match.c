/* match.c - one tug-of-war match (SPEC section 5): simulate, orient, decide.
 *
 * Mirror symmetry by construction: the physics is mirror-symmetric, but a
 * numerical integration of (A, B) and of (B, A) differs by rounding, and
 * near a tie rounding could name different winners. So every pair is
 * simulated in one canonical orientation and the other orientation is
 * obtained by mirroring the numbers (negating x, exchanging the sides),
 * which makes swap(A, B) give exactly -x1 and the same winner. */
#include "tow_bracket.h"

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
    /* Tie 2: the more economical muscle (smaller excitation integral). */
    double e0 = r->excitation_integral_s[0], e1 = r->excitation_integral_s[1];
    if (fabs(e0 - e1) > TOW_MATCH_TIE_EXCITATION_S) {
        r->winner_side = e0 < e1 ? 0 : 1;
        r->tiebreak = TOW_MATCH_TIEBREAK_EXCITATION;
        return;
    }
    /* Tie 3: the better seed; equal seeds (only outside a seeded run) fall
     * to the id so the chain always ends in a winner independent of side. */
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

/* Solver memory of this thread, kept from match to match (a league plays
 * hundreds of thousands); tow_match_thread_done() gives it back. */
static _Thread_local tow_sim_workspace *thread_ws;

void tow_match_thread_done(void)
{
    tow_sim_workspace_free(thread_ws);
    thread_ws = NULL;
}

/* One simulation attempt; 0 when it reached t = 1 s with finite numbers. */
static int attempt(const tow_muscle *m1, const tow_muscle *m2, const tow_sim_options *opt,
                   tow_sim_result *res, char *why, size_t why_size)
{
    tow_diag_list diag = {0};
    memset(res, 0, sizeof *res);
    if (!thread_ws)
        thread_ws = tow_sim_workspace_create();
    int rc = thread_ws ? tow_simulate_in(thread_ws, m1, m2, opt, res, &diag)
                       : tow_simulate(m1, m2, opt, res, &diag);
    int ok = rc == 0 && res->ok && isfinite(res->x_final_m) &&
             isfinite(res->x_integral_m_s) && isfinite(res->excitation_integral[0]) &&
             isfinite(res->excitation_integral[1]);
    if (!ok) {
        if (res->failure[0])
            snprintf(why, why_size, "%s", res->failure);
        else if (diag.count > 0 && diag.items[diag.count - 1].message)
            snprintf(why, why_size, "%s", diag.items[diag.count - 1].message);
        else
            snprintf(why, why_size, "simulation returned non-finite results");
    }
    tow_diag_free(&diag);
    return ok ? 0 : -1;
}

/* Take over the numbers (and the trajectory) of a finished simulation. */
static void take_result(tow_match_result *out, tow_sim_result *res)
{
    out->x1_m = res->x_final_m;
    out->x_dot1_m_s = res->x_dot_final_m_s;
    out->x_integral_m_s = res->x_integral_m_s;
    for (int s = 0; s < 2; s++) {
        out->excitation_integral_s[s] = res->excitation_integral[s];
        out->peak_force_N[s] = res->peak_force_N[s];
    }
    out->support_hits = res->support_hits;
    out->steps += res->steps;
    out->trajectory = res->trajectory;          /* ownership moves to the match */
    memset(&res->trajectory, 0, sizeof res->trajectory);
}

void tow_match_play(const tow_bracket_entry *left, const tow_bracket_entry *right,
                    int with_trajectory, tow_match_result *out)
{
    memset(out, 0, sizeof *out);
    /* No orientation of our own: tow_simulate already runs every pair in one
     * canonical orientation and mirrors it, so swapping left and right
     * negates x(t) bit for bit. */
    const tow_bracket_entry *a = left, *b = right;

    tow_sim_options opt;
    tow_match_sim_options(&opt, with_trajectory);
    tow_sim_result res;
    char why[256];
    out->ok = 1;
    if (attempt(a->muscle, b->muscle, &opt, &res, why, sizeof why) != 0) {
        /* Kinks in the right-hand side can trip the step-size control; a
         * tighter tolerance with more steps is the first remedy. */
        out->failure = strdup(why);
        out->replayed = 1;
        out->steps += res.steps;
        tow_sim_result_free(&res);
        opt.rtol *= TOW_MATCH_REPLAY_RTOL_FACTOR;
        opt.atol_x_m *= TOW_MATCH_REPLAY_RTOL_FACTOR;
        opt.max_steps = opt.max_steps > 0 ? opt.max_steps * 10 : opt.max_steps;
        if (attempt(a->muscle, b->muscle, &opt, &res, why, sizeof why) != 0)
            out->ok = 0;
    }
    if (out->ok) {
        take_result(out, &res);
    } else {
        /* Failure rule: no trustworthy position, so the match is a tie with
         * no side preferred by x, decided by the excitation integrals (known
         * from the models without simulating) and then the seed. */
        out->steps += res.steps;
        out->x1_m = 0.0;
        out->x_integral_m_s = 0.0;
        out->excitation_integral_s[0] =
            tow_muscle_excitation_integral(a->muscle, 0.0, TOW_MATCH_DURATION_S);
        out->excitation_integral_s[1] =
            tow_muscle_excitation_integral(b->muscle, 0.0, TOW_MATCH_DURATION_S);
    }
    tow_sim_result_free(&res);
    tow_match_decide(out, a, b);
}

void tow_match_play_fn(const tow_bracket_entry *left, const tow_bracket_entry *right,
                       int with_trajectory, tow_match_result *out, void *ctx)
{
    (void)ctx;
    tow_match_play(left, right, with_trajectory, out);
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
