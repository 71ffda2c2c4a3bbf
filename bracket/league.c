/* league.c - every entry against every other (issue 4).
 *
 * Points go by where the block is at t = 1 s: 1 for a win, 0.5 each for a
 * tie (|x1| <= 1e-6 m), 0 for a loss. The tie-break chain of SPEC 5 still
 * names a match winner (the match objects are the tournament's), but a
 * league can honour a draw, so it does. Standings: points, then head-to-head
 * points among the entries level on points, then total margin (the sum of
 * the entry's pulls toward its own side), then seed, then id.
 *
 * Total margins are compared with the tie band of a pull
 * (TOW_MATCH_TIE_X_M): copies of one muscle and a copy trimmed by a
 * nanosecond differ in total margin by rounding noise (1e-9 m), and no
 * difference a student cannot see may decide a place. A band alone is not
 * an order (a ~ b and b ~ c without a ~ c), so the entries level on points
 * and head-to-head are sorted by margin and chained into groups: each
 * margin within the band of the next one's is in its group. Within a group
 * the seed decides, which pull seeding drew by lot among equal pulls. */
#include "tow_bracket.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 1 if standing a ranks before standing b. by_group: compare total margins
 * by their margin_group (set by group_margins), else by value. */
static int before(const tow_league_standing *a, const tow_league_standing *b,
                  const tow_bracket_entry *entries, int by_group)
{
    if (a->points != b->points)
        return a->points > b->points;
    if (a->head_to_head != b->head_to_head)
        return a->head_to_head > b->head_to_head;
    if (by_group && a->margin_group != b->margin_group)
        return a->margin_group < b->margin_group;
    if (!by_group && a->total_margin_m != b->total_margin_m)
        return a->total_margin_m > b->total_margin_m;
    int sa = entries[a->entry].seed, sb = entries[b->entry].seed;
    if (sa != sb)
        return sa > 0 && (sb <= 0 || sa < sb);
    return strcmp(entries[a->entry].id, entries[b->entry].id) < 0;
}

/* Insertion sort: stable, no global context, fine for class sizes. */
static void sort_standings(tow_league_standing *st, int n, const tow_bracket_entry *entries,
                           int by_group)
{
    for (int i = 1; i < n; i++) {
        tow_league_standing key = st[i];
        int j = i - 1;
        while (j >= 0 && before(&key, &st[j], entries, by_group)) {
            st[j + 1] = st[j];
            j--;
        }
        st[j + 1] = key;
    }
}

/* st sorted with margins by value: number the margin groups, a new group
 * wherever the points or head-to-head change or the margin falls more than
 * the band below the previous one. */
static void group_margins(tow_league_standing *st, int n)
{
    int group = 0;
    for (int i = 0; i < n; i++) {
        if (i > 0 && (st[i].points != st[i - 1].points ||
                      st[i].head_to_head != st[i - 1].head_to_head ||
                      st[i - 1].total_margin_m - st[i].total_margin_m > TOW_MATCH_TIE_X_M))
            group++;
        st[i].margin_group = group;
    }
}

int tow_league_rank(tow_league *lg, const tow_bracket_entry *entries)
{
    int n = lg->n;
    free(lg->standings);
    lg->standings = calloc((size_t)(n > 0 ? n : 1), sizeof *lg->standings);
    if (!lg->standings)
        return -1;
    tow_league_standing *st = lg->standings;   /* indexed by entry until sorted */
    for (int i = 0; i < n; i++)
        st[i].entry = i;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            if (i == j)
                continue;
            double pull = lg->pull_m[(size_t)i * n + j];
            st[i].total_margin_m += pull;
            if (pull > TOW_MATCH_TIE_X_M) {
                st[i].points += 1.0;
                st[i].wins++;
            } else if (pull < -TOW_MATCH_TIE_X_M) {
                st[i].losses++;
            } else {
                st[i].points += 0.5;
                st[i].ties++;
            }
        }
    }
    /* Head-to-head: points against the entries with the same points. */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (i != j && st[i].points == st[j].points) {
                double pull = lg->pull_m[(size_t)i * n + j];
                st[i].head_to_head += pull > TOW_MATCH_TIE_X_M ? 1.0
                                      : pull < -TOW_MATCH_TIE_X_M ? 0.0 : 0.5;
            }
    sort_standings(st, n, entries, 0);
    group_margins(st, n);
    sort_standings(st, n, entries, 1);
    for (int i = 0; i < n; i++)
        st[i].rank = i + 1;
    return 0;
}

int tow_league_run(tow_league *lg, const tow_bracket_entry *entries, int n,
                   const tow_bracket_run_options *run, int batch)
{
    memset(lg, 0, sizeof *lg);
    lg->n = n > 0 ? n : 0;
    long long pairs = (long long)lg->n * (lg->n - 1) / 2;
    if (pairs > 0x7fffffff)
        return -1;
    lg->match_count = 0;
    lg->pull_m = calloc((size_t)lg->n * lg->n + 1, sizeof *lg->pull_m);
    lg->matches = calloc((size_t)pairs + 1, sizeof *lg->matches);
    if (batch <= 0 || batch > pairs)
        batch = pairs > 0 ? (int)pairs : 1;
    tow_match_job *jobs = malloc((size_t)batch * sizeof *jobs);
    tow_match_result *res = calloc((size_t)batch, sizeof *res);
    if (!lg->pull_m || !lg->matches || !jobs || !res) {
        free(jobs);
        free(res);
        return -1;
    }
    /* Walk the pairs (i, j), i < j, in batches of `batch` jobs. */
    int bi = 0, bj = 1;
    long long done = 0;
    while (done < pairs) {
        int k = 0, ci = bi, cj = bj;
        while (k < batch && done + k < pairs) {
            jobs[k].left = &entries[ci];
            jobs[k].right = &entries[cj];
            k++;
            if (++cj >= n) {
                ci++;
                cj = ci + 1;
            }
        }
        if (run->progress) {
            char msg[96];
            snprintf(msg, sizeof msg, "league: matches %lld-%lld of %lld", done + 1,
                     done + k, pairs);
            run->progress(msg, run->hook_ctx);
        }
        tow_match_run_all(jobs, k, run->threads, run->with_trajectory, run->play,
                          run->play_ctx, res);
        for (int q = 0; q < k; q++) {
            tow_bracket_match *m = &lg->matches[lg->match_count];
            m->round = 0;
            m->index = lg->match_count++;
            m->left = bi;
            m->right = bj;
            m->result = res[q];
            m->winner = m->result.winner_side == 0 ? bi : bj;
            double pull = tow_match_pull_m(&m->result, 0);
            lg->pull_m[(size_t)bi * n + bj] = pull;
            lg->pull_m[(size_t)bj * n + bi] = pull == 0.0 ? 0.0 : -pull;
            if (run->on_match)
                run->on_match(m, run->hook_ctx);
            if (++bj >= n) {
                bi++;
                bj = bi + 1;
            }
        }
        done += k;
    }
    free(jobs);
    free(res);
    return tow_league_rank(lg, entries);
}

void tow_league_free(tow_league *lg)
{
    if (!lg)
        return;
    for (int i = 0; i < lg->match_count; i++) {
        free(lg->matches[i].mot_file);
        tow_match_result_free(&lg->matches[i].result);
    }
    free(lg->matches);
    free(lg->pull_m);
    free(lg->standings);
    memset(lg, 0, sizeof *lg);
}
