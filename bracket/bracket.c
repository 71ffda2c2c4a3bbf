/* bracket.c - single elimination (SPEC section 5).
 *
 * The bracket is a list of slot levels: level 0 holds the round-1 slots in
 * standard seeding order, level r + 1 the winners of level r pairwise, the
 * last level the champion. Seeds above the number of entrants are byes; with
 * size the next power of two there are fewer byes than top seeds, so a bye
 * always faces a real (top) seed and never another bye. */
#include "tow_bracket.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- Layout ---- */

int tow_bracket_size(int n)
{
    if (n <= 0)
        return 0;
    int s = 1;
    while (s < n && s <= (1 << 29))
        s <<= 1;
    return s;
}

int tow_bracket_seed_slots(int size, int *slots)
{
    if (size < 1 || (size & (size - 1)) != 0)
        return -1;
    /* Doubling: every seed s of the bracket of m slots is split into the
     * pair (s, 2m + 1 - s). Each pair sums to 2m + 1, so the best remaining
     * seed always meets the worst, and the halves of the previous bracket
     * stay apart: seeds 1 and 2 are in different halves from m = 2 on. */
    slots[0] = 1;
    for (int m = 1; m < size; m *= 2) {
        for (int i = m - 1; i >= 0; i--) {
            int s = slots[i];
            slots[2 * i] = s;
            slots[2 * i + 1] = 2 * m + 1 - s;
        }
    }
    return 0;
}

int *tow_bracket_level(const tow_bracket *b, int r)
{
    int off = 0;
    for (int k = 0; k < r; k++)
        off += b->size >> k;
    return b->slots + off;
}

int tow_bracket_init(tow_bracket *b, const int *seed_order, int n)
{
    memset(b, 0, sizeof *b);
    b->champion = -1;
    b->entrant_count = n > 0 ? n : 0;
    b->size = tow_bracket_size(n);
    if (b->size == 0)
        return 0;
    while ((1 << b->rounds) < b->size)
        b->rounds++;
    size_t total = 2 * (size_t)b->size;          /* size + size/2 + ... + 1 < 2 size */
    b->slots = malloc(total * sizeof *b->slots);
    int *order = malloc((size_t)b->size * sizeof *order);
    if (!b->slots || !order) {
        free(order);
        tow_bracket_free(b);
        return -1;
    }
    for (size_t i = 0; i < total; i++)
        b->slots[i] = -1;
    tow_bracket_seed_slots(b->size, order);
    for (int i = 0; i < b->size; i++)
        b->slots[i] = order[i] <= n ? seed_order[order[i] - 1] : -1;
    free(order);
    if (b->size == 1)
        b->champion = b->slots[0];
    return 0;
}

int tow_bracket_run(tow_bracket *b, const tow_bracket_entry *entries,
                    const tow_bracket_run_options *run)
{
    if (b->size <= 1)
        return 0;
    /* At most size - 1 matches in all. */
    b->matches = calloc((size_t)b->size, sizeof *b->matches);
    tow_match_job *jobs = malloc((size_t)b->size / 2 * sizeof *jobs);
    tow_match_result *res = calloc((size_t)b->size / 2, sizeof *res);
    int *where = malloc((size_t)b->size / 2 * sizeof *where);
    if (!b->matches || !jobs || !res || !where) {
        free(jobs);
        free(res);
        free(where);
        return -1;
    }
    for (int r = 0; r < b->rounds; r++) {
        int *in = tow_bracket_level(b, r), *next = tow_bracket_level(b, r + 1);
        int pairs = (b->size >> r) / 2, n = 0;
        for (int k = 0; k < pairs; k++) {
            int l = in[2 * k], rt = in[2 * k + 1];
            if (l < 0 || rt < 0) {
                next[k] = l >= 0 ? l : rt;       /* a bye: the opponent advances */
                continue;
            }
            jobs[n].left = &entries[l];
            jobs[n].right = &entries[rt];
            where[n++] = k;
        }
        if (run->progress) {
            char msg[96];
            snprintf(msg, sizeof msg, "round %d of %d: %d match%s", r + 1, b->rounds, n,
                     n == 1 ? "" : "es");
            run->progress(msg, run->hook_ctx);
        }
        tow_match_run_all(jobs, n, run->threads, run->with_trajectory, run->play,
                          run->play_ctx, res);
        for (int j = 0; j < n; j++) {
            int k = where[j], l = in[2 * k], rt = in[2 * k + 1];
            tow_bracket_match *m = &b->matches[b->match_count++];
            m->round = r + 1;
            m->index = j;
            m->left = l;
            m->right = rt;
            m->result = res[j];
            m->winner = m->result.winner_side == 0 ? l : rt;
            next[k] = m->winner;
            if (run->on_match)
                run->on_match(m, run->hook_ctx);
        }
    }
    b->champion = tow_bracket_level(b, b->rounds)[0];
    free(jobs);
    free(res);
    free(where);
    return 0;
}

void tow_bracket_free(tow_bracket *b)
{
    if (!b)
        return;
    for (int i = 0; i < b->match_count; i++) {
        free(b->matches[i].mot_file);
        tow_match_result_free(&b->matches[i].result);
    }
    free(b->matches);
    free(b->slots);
    memset(b, 0, sizeof *b);
    b->champion = -1;
}
