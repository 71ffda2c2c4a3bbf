/* names.c - the one naming of rounds and the one rounding of positions.
 *
 * The page, bracket.txt, results.json and the terminal used to name and
 * round each in its own way ("Round 2" on the page was "Quarterfinals" in
 * bracket.txt; -41.656 mm against -41.657 mm). Everything now asks here. */
#include "tow_report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

const char *tow_report_round_name(int round, int rounds, char *buf, size_t size)
{
    if (round == rounds)
        snprintf(buf, size, "Final");
    else if (round == rounds - 1)
        snprintf(buf, size, "Semifinals");
    else if (round == rounds - 2)
        snprintf(buf, size, "Quarterfinals");
    else
        snprintf(buf, size, "Round %d", round);
    return buf;
}

const char *tow_report_match_label(int round, int index, int rounds, char *buf, size_t size)
{
    if (round <= 0)
        snprintf(buf, size, "Match %d", index + 1);
    else if (round == rounds)
        snprintf(buf, size, "Final");
    else if (round == rounds - 1)
        snprintf(buf, size, "Semifinal %d", index + 1);
    else if (round == rounds - 2)
        snprintf(buf, size, "Quarterfinal %d", index + 1);
    else
        snprintf(buf, size, "Round %d, match %d", round, index + 1);
    return buf;
}

const char *tow_report_mm(double x_m, char *buf, size_t size)
{
    if (!isfinite(x_m)) {
        snprintf(buf, size, "n/a");
        return buf;
    }
    snprintf(buf, size, "%+.3f", 1000.0 * x_m);
    /* A value that rounds to zero keeps the sign of its side ("-0.000": the
     * block ended a hair left), but an exact zero (a mirrored tie, -0 or +0)
     * is "+0.000" whatever its bit of sign. */
    if (x_m == 0.0)
        snprintf(buf, size, "+0.000");
    return buf;
}

int tow_report_seed_drawn(const tow_bracket_match *m, const tow_bracket_entry *entries)
{
    const tow_bracket_entry *l = &entries[m->left], *r = &entries[m->right];
    return m->result.tiebreak == TOW_MATCH_TIEBREAK_SEED && l->lot_group > 0 &&
           l->lot_group == r->lot_group;
}

const char *tow_report_tiebreak_text(const tow_bracket_match *m, const tow_bracket_entry *entries)
{
    return tow_report_seed_drawn(m, entries) ? "seed (drawn)"
                                             : tow_match_tiebreak_name(m->result.tiebreak);
}

const char *tow_report_date_utc(char *buf, size_t size)
{
    time_t t = time(NULL);
    const char *epoch = getenv("SOURCE_DATE_EPOCH");
    if (epoch && *epoch) {
        char *end;
        long long v = strtoll(epoch, &end, 10);
        if (!*end && v >= 0)
            t = (time_t)v;
    }
    struct tm tm;
    if (!gmtime_r(&t, &tm) || !strftime(buf, size, "%Y-%m-%dT%H:%M:%SZ", &tm))
        snprintf(buf, size, "unknown");
    return buf;
}

const char *tow_report_result_text(const tow_match_result *r, int side, char *buf, size_t size)
{
    const char *word = r->winner_side == side ? "won" : "lost";
    if (r->tiebreak == TOW_MATCH_TIEBREAK_NONE)
        snprintf(buf, size, "%s", word);
    else if (r->tiebreak == TOW_MATCH_TIEBREAK_FAILURE)
        snprintf(buf, size, "%s on tie-break %s", word, tow_match_tiebreak_name(r->tiebreak));
    else    /* |x(1)| within the tie band: the chain of SPEC 5 decided */
        snprintf(buf, size, "tie, %s on tie-break %s", word,
                 tow_match_tiebreak_name(r->tiebreak));
    return buf;
}
