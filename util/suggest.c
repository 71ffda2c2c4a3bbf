/* suggest.c - "did you mean": the nearest known word to a slip of the
 * keyboard, by edit distance. The one helper every place that suggests
 * uses (commands, options, .msl keywords). See tow_util.h. */
#include "tow_util.h"

#include <string.h>

#define SUGGEST_MAX_CHARS 64    /* longer words are never slips of a known one */

int tow_edit_distance(const char *a, const char *b)
{
    size_t n = strlen(a), m = strlen(b);
    if (n > SUGGEST_MAX_CHARS || m > SUGGEST_MAX_CHARS)
        return n > m ? (int)n : (int)m;         /* no better bound is needed */
    /* Three rows of the optimal-string-alignment table: d[i][j] is the
     * distance between the first i bytes of a and the first j of b. */
    int rows[3][SUGGEST_MAX_CHARS + 1];
    int *two = rows[0], *one = rows[1], *cur = rows[2];
    for (size_t j = 0; j <= m; j++)
        one[j] = (int)j;
    for (size_t i = 1; i <= n; i++) {
        cur[0] = (int)i;
        for (size_t j = 1; j <= m; j++) {
            int cost = a[i - 1] != b[j - 1];
            int best = one[j - 1] + cost;                       /* keep or replace */
            if (one[j] + 1 < best)
                best = one[j] + 1;                              /* a byte of a too many */
            if (cur[j - 1] + 1 < best)
                best = cur[j - 1] + 1;                          /* a byte of b left out */
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                two[j - 2] + 1 < best)
                best = two[j - 2] + 1;                          /* two neighbours swapped */
            cur[j] = best;
        }
        int *t = two;
        two = one;
        one = cur;
        cur = t;
    }
    return one[m];
}

/* How many edits still read as a slip for a word of len bytes. */
static int slip_limit(size_t len)
{
    return len <= 4 ? 1 : len <= 8 ? 2 : 3;
}

void tow_suggest_init(tow_suggestion *s, const char *word)
{
    s->word = word;
    s->best = NULL;
    s->distance = 0;
}

void tow_suggest_consider(tow_suggestion *s, const char *candidate)
{
    if (!s->word || !candidate || !*candidate || !strcmp(s->word, candidate))
        return;
    int d = tow_edit_distance(s->word, candidate);
    size_t len = strlen(candidate);
    if (d > slip_limit(len) || d >= (int)len)
        return;
    if (!s->best || d < s->distance) {
        s->best = candidate;
        s->distance = d;
    }
}

const char *tow_suggest(const char *word, const char *const *candidates, size_t n)
{
    tow_suggestion s;
    tow_suggest_init(&s, word);
    for (size_t i = 0; i < n; i++)
        tow_suggest_consider(&s, candidates[i]);
    return s.best;
}
