/* report.c - results.json and bracket.txt.
 *
 * Reads the finished competition only. Untrusted text (file and muscle
 * names) is made valid UTF-8 before it reaches JSON and never reaches a file
 * path (ids do, and ids are sanitized). Nothing here depends on timing or
 * thread count, so the same entries give byte-identical files. Every
 * jansson result goes through util's builder (tow_json): one failed step
 * anywhere and the producer returns NULL, never a document with a part
 * missing. The page itself is report_html.c. */
#include "report_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

static const char *entry_id(const tow_report *rep, int i)
{
    return i >= 0 && i < rep->entry_count ? rep->entries[i].id : "";
}

json_t *report_match_json(const tow_report *rep, const tow_bracket_match *m)
{
    const tow_match_result *r = &m->result;
    tow_json b = {0};
    json_t *o = tow_json_object(&b);
    char label[64], mm[32];
    int rounds = rep->bracket ? rep->bracket->rounds : 0;
    tow_json_set(&b, o, "round", json_integer(m->round));
    tow_json_set(&b, o, "index", json_integer(m->index));
    tow_json_set(&b, o, "label", json_string(tow_report_match_label(m->round, m->index, rounds,
                                                                    label, sizeof label)));
    tow_json_set(&b, o, "left", json_string(entry_id(rep, m->left)));
    tow_json_set(&b, o, "right", json_string(entry_id(rep, m->right)));
    tow_json_set(&b, o, "x1", tow_json_num(r->x1_m));
    tow_json_set(&b, o, "x1_mm", json_string(tow_report_mm(r->x1_m, mm, sizeof mm)));
    tow_json_set(&b, o, "margin", tow_json_num(r->margin_m));
    tow_json_set(&b, o, "winner", json_string(entry_id(rep, m->winner)));
    tow_json_set(&b, o, "loser", json_string(entry_id(rep, m->winner == m->left ? m->right
                                                                                : m->left)));
    tow_json_set(&b, o, "tiebreak", json_string(tow_match_tiebreak_name(r->tiebreak)));
    tow_json_set(&b, o, "x_dot1", tow_json_num(r->x_dot1_m_s));
    tow_json_set(&b, o, "x_integral", tow_json_num(r->x_integral_m_s));
    json_t *ex = tow_json_array(&b);
    tow_json_append(&b, ex, tow_json_num(r->excitation_integral_s[0]));
    tow_json_append(&b, ex, tow_json_num(r->excitation_integral_s[1]));
    tow_json_set(&b, o, "excitation_integral", ex);
    json_t *pk = tow_json_array(&b);
    tow_json_append(&b, pk, tow_json_num(r->peak_force_N[0]));
    tow_json_append(&b, pk, tow_json_num(r->peak_force_N[1]));
    tow_json_set(&b, o, "peak_force", pk);
    tow_json_set(&b, o, "support_hits", json_integer(r->support_hits));
    tow_json_set(&b, o, "ok", json_boolean(r->ok));
    tow_json_set(&b, o, "replayed", json_boolean(r->replayed));
    tow_json_set(&b, o, "failure", tow_json_str(r->failure));   /* null when none */
    /* certification (issue 17): the run that decided and its error bound */
    tow_json_set(&b, o, "runs", json_integer(r->runs));
    tow_json_set(&b, o, "rtol", r->ok ? tow_json_num(r->decided_rtol) : json_null());
    tow_json_set(&b, o, "solver", json_string(!r->ok ? "none"
                                              : r->decided_solver == TOW_SOLVER_BDF ? "bdf"
                                                                                    : "erk"));
    tow_json_set(&b, o, "x1_bound", r->ok ? tow_json_num(r->x1_bound_m) : json_null());
    tow_json_set(&b, o, "certain", json_boolean(r->ok && r->certain));
    tow_json_set(&b, o, "motion_file", m->mot_file ? json_string(m->mot_file) : json_null());
    /* issue 22: the seeds that decided were drawn by lot among equal pulls */
    tow_json_set(&b, o, "seed_drawn",
                 json_boolean(rep->entries && tow_report_seed_drawn(m, rep->entries)));
    return tow_json_finish(&b, o);
}

/* Entry indexes in seed order (by_seed[s - 1]; -1 where no entry has seed
 * s): caller frees; NULL when out of memory. */
static int *seed_index(const tow_report *rep)
{
    int n = rep->entry_count;
    int *by_seed = malloc((size_t)(n > 0 ? n : 1) * sizeof *by_seed);
    for (int s = 0; by_seed && s < n; s++)
        by_seed[s] = -1;
    for (int i = 0; by_seed && i < n; i++)
        if (rep->entries[i].seed >= 1 && rep->entries[i].seed <= n)
            by_seed[rep->entries[i].seed - 1] = i;
    return by_seed;
}

/* The draw of pull seeding (issue 22): its seed and every lot drawn, each
 * group of equal pulls with the seeds it filled and its entries in the order
 * the lot gave. null without pull seeding; NULL when out of memory. */
static json_t *draw_json(const tow_report *rep)
{
    if (!rep->have_draw)
        return json_null();
    tow_json b = {0};
    json_t *o = tow_json_object(&b), *lots = tow_json_array(&b);
    char seed[24];
    snprintf(seed, sizeof seed, "%" PRIu64, rep->draw_seed);
    tow_json_set(&b, o, "seed", json_string(seed));
    tow_json_set(&b, o, "seed_from", json_string(rep->draw_seed_given
                                                     ? "--draw-seed"
                                                     : "SHA-256 of the rules, the house muscle "
                                                       "and the entry files (sorted)"));
    tow_json_set(&b, o, "equal_pulls_within", tow_json_num(TOW_BRACKET_PULL_EQUAL_M));
    int *by_seed = seed_index(rep);
    if (!by_seed)
        b.failed = 1;
    for (int s = 0; by_seed && s < rep->entry_count;) {
        int e = by_seed[s];
        int among = e >= 0 ? rep->entries[e].lot_among : 0;
        if (e < 0 || rep->entries[e].lot_group <= 0 || among < 2 || s + among > rep->entry_count) {
            s++;
            continue;
        }
        json_t *lot = tow_json_object(&b), *seeds = tow_json_array(&b), *drawn = tow_json_array(&b);
        tow_json_set(&b, lot, "group", json_integer(rep->entries[e].lot_group));
        tow_json_set(&b, lot, "among", json_integer(among));
        tow_json_append(&b, seeds, json_integer(s + 1));
        tow_json_append(&b, seeds, json_integer(s + among));
        tow_json_set(&b, lot, "seeds", seeds);
        for (int k = s; k < s + among; k++)
            tow_json_append(&b, drawn, json_string(by_seed[k] >= 0 ? rep->entries[by_seed[k]].id
                                                                   : ""));
        tow_json_set(&b, lot, "drawn", drawn);
        tow_json_append(&b, lots, lot);
        s += among;
    }
    free(by_seed);
    tow_json_set(&b, o, "lots", lots);
    return tow_json_finish(&b, o);
}

static json_t *entrants_json(const tow_report *rep)
{
    /* In seed order, which is the order people read a draw in. */
    tow_json b = {0};
    json_t *a = tow_json_array(&b);
    for (int s = 1; s <= rep->entry_count; s++) {
        for (int i = 0; i < rep->entry_count; i++) {
            const tow_bracket_entry *e = &rep->entries[i];
            if (e->seed != s)
                continue;
            json_t *o = tow_json_object(&b);
            tow_json_set(&b, o, "id", json_string(e->id));
            tow_json_set(&b, o, "file", tow_json_str(e->file));
            tow_json_set(&b, o, "muscle", tow_json_str(e->muscle_name));
            tow_json_set(&b, o, "seed", json_integer(e->seed));
            tow_json_set(&b, o, "qualifying_pull", tow_json_num(e->qualifying_pull_m));
            tow_json_set(&b, o, "sha256", e->sha256[0] ? json_string(e->sha256) : json_null());
            tow_json_set(&b, o, "qualifying_pull_bound",
                         isfinite(e->qualifying_pull_m) ? tow_json_num(e->qualifying_pull_bound_m)
                                                        : json_null());
            json_t *lot = json_null();
            if (e->lot_group > 0) {
                lot = tow_json_object(&b);
                tow_json_set(&b, lot, "group", json_integer(e->lot_group));
                tow_json_set(&b, lot, "among", json_integer(e->lot_among));
            }
            tow_json_set(&b, o, "seed_by_lot", lot);
            tow_json_append(&b, a, o);
        }
    }
    return tow_json_finish(&b, a);
}

static json_t *disq_json(const tow_report *rep)
{
    tow_json b = {0};
    json_t *a = tow_json_array(&b);
    for (int i = 0; i < rep->disq_count; i++) {
        const tow_excluded *d = &rep->disq[i];
        json_t *o = tow_json_object(&b), *rs = tow_json_array(&b);
        tow_json_set(&b, o, "id", json_string(d->id));
        tow_json_set(&b, o, "file", tow_json_str(d->file));
        for (int k = 0; k < d->reason_count; k++)
            tow_json_append(&b, rs, tow_json_str(d->reasons[k]));
        tow_json_set(&b, o, "reasons", rs);
        tow_json_append(&b, a, o);
    }
    return tow_json_finish(&b, a);
}

/* ---- results.json ----
 * A league of 1,000 entries has half a million matches and a million-number
 * margin matrix. As one jansson tree they took 10 s to build, print and free
 * (most of it freeing ten million small objects), an eighth of the league.
 * So those two arrays are streamed: the document is printed by jansson with
 * a placeholder string in their place, and each element (a match object, a
 * matrix row) is built, printed by jansson and freed at once, one element per
 * line. The placeholders are control-character tokens that cleaned user text
 * cannot hold; should one appear twice anyway, the whole tree is printed the
 * ordinary way instead. */

#define STREAM_MATCHES "\x1ftow:matches\x1f"
#define STREAM_PULL "\x1ftow:pull\x1f"
#define STREAMED_MATCHES "\"\\u001Ftow:matches\\u001F\""    /* as jansson prints them */
#define STREAMED_PULL "\"\\u001Ftow:pull\\u001F\""
#define RESULTS_FLAGS (JSON_INDENT(1) | JSON_REAL_PRECISION(17))
#define ELEMENT_FLAGS JSON_REAL_PRECISION(17)               /* one line each */

static int append_text(const char *text, size_t size, void *data)
{
    tow_strbuf *b = data;
    tow_strbuf_add(b, text, size);
    return b->failed ? -1 : 0;
}

/* Append one element's text and free the element. */
static void append_element(tow_strbuf *b, json_t *e, int first, int depth)
{
    tow_strbuf_puts(b, first ? "[\n" : ",\n");
    for (int i = 0; i < depth + 1; i++)
        tow_strbuf_puts(b, " ");
    if (!e || json_dump_callback(e, append_text, b, ELEMENT_FLAGS) != 0)
        b->failed = 1;
    json_decref(e);
}

static void close_array(tow_strbuf *b, int count, int depth)
{
    if (count == 0) {
        tow_strbuf_puts(b, "[]");
        return;
    }
    tow_strbuf_puts(b, "\n");
    for (int i = 0; i < depth; i++)
        tow_strbuf_puts(b, " ");
    tow_strbuf_puts(b, "]");
}

static void stream_matches(tow_strbuf *b, const tow_report *rep, int depth)
{
    int count = 0;
    if (rep->bracket)
        for (int i = 0; i < rep->bracket->match_count; i++)
            append_element(b, report_match_json(rep, &rep->bracket->matches[i]), count++ == 0, depth);
    if (rep->league)
        for (int i = 0; i < rep->league->match_count; i++)
            append_element(b, report_match_json(rep, &rep->league->matches[i]), count++ == 0, depth);
    close_array(b, count, depth);
}

static json_t *pull_row(const tow_league *lg, int i)
{
    tow_json b = {0};
    json_t *row = tow_json_array(&b);
    for (int j = 0; row && j < lg->n; j++)
        tow_json_append(&b, row, tow_json_num(lg->pull_m[(size_t)i * lg->n + j]));
    return tow_json_finish(&b, row);
}

static void stream_pull(tow_strbuf *b, const tow_league *lg, int depth)
{
    for (int i = 0; i < lg->n; i++)
        append_element(b, pull_row(lg, i), i == 0, depth);
    close_array(b, lg->n, depth);
}

/* Where the only copy of a placeholder starts in text (its line gives the
 * depth), or NULL when it is missing or not alone. */
static const char *find_once(const char *text, const char *placeholder, int *depth)
{
    const char *at = strstr(text, placeholder);
    if (!at || strstr(at + 1, placeholder))
        return NULL;
    const char *line = at;
    while (line > text && line[-1] != '\n')
        line--;
    *depth = 0;
    while (line[*depth] == ' ')
        (*depth)++;
    return at;
}

/* The document without the streamed arrays (placeholders in their place);
 * NULL when out of memory. */
static json_t *results_root(const tow_report *rep, int streamed)
{
    tow_json j = {0};
    json_t *root = tow_json_object(&j);
    if (!root)
        return NULL;
    tow_json_set(&j, root, "format", json_string("tow-results"));
    tow_json_set(&j, root, "format_version", json_integer(1));
    tow_json_set(&j, root, "kind", json_string(rep->kind));
    tow_json_set(&j, root, "units", json_string("SI: m, m s, s, N"));
    tow_json_set(&j, root, "tool", json_string("tow " TOW_VERSION));
    tow_json_set(&j, root, "command", tow_json_str(rep->command_line));
    /* The one field that differs between two runs of the same command: on
     * a line of its own, so a comparison can leave it out. */
    tow_json_set(&j, root, "date", rep->date_utc ? json_string(rep->date_utc) : json_null());
    tow_json_set(&j, root, "rules", tow_json_str(rep->rules));
    tow_json_set(&j, root, "rules_sha256", rep->rules_sha256 ? json_string(rep->rules_sha256)
                                                             : json_null());
    tow_json_set(&j, root, "seeding", json_string(rep->seeding ? rep->seeding : "name"));
    tow_json_set(&j, root, "draw", draw_json(rep));
    tow_json_set(&j, root, "house", tow_json_str(rep->house));
    tow_json_set(&j, root, "house_sha256", rep->house_sha256 ? json_string(rep->house_sha256)
                                                             : json_null());
    tow_json_set(&j, root, "motion", json_boolean(rep->motion));
    tow_json_set(&j, root, "entrants", entrants_json(rep));
    tow_json_set(&j, root, "disqualified", disq_json(rep));

    int champion = -1;
    if (rep->bracket) {
        const tow_bracket *b = rep->bracket;
        tow_json_set(&j, root, "size", json_integer(b->size));
        tow_json_set(&j, root, "rounds", json_integer(b->rounds));
        json_t *byes = tow_json_array(&j);
        int *l0 = b->size ? tow_bracket_level(b, 0) : NULL;
        for (int k = 0; l0 && b->size > 1 && k < b->size / 2; k++) {
            int a = l0[2 * k], c = l0[2 * k + 1];
            if ((a < 0) != (c < 0)) {
                json_t *o = tow_json_object(&j);
                tow_json_set(&j, o, "round", json_integer(1));
                tow_json_set(&j, o, "entry", json_string(entry_id(rep, a >= 0 ? a : c)));
                tow_json_append(&j, byes, o);
            }
        }
        tow_json_set(&j, root, "byes", byes);
        champion = b->champion;
    }
    if (rep->league) {
        const tow_league *lg = rep->league;
        json_t *st = tow_json_array(&j);
        for (int i = 0; i < lg->n && lg->standings; i++) {
            const tow_league_standing *s = &lg->standings[i];
            json_t *o = tow_json_object(&j);
            tow_json_set(&j, o, "rank", json_integer(s->rank));
            tow_json_set(&j, o, "id", json_string(entry_id(rep, s->entry)));
            tow_json_set(&j, o, "points", tow_json_num(s->points));
            tow_json_set(&j, o, "wins", json_integer(s->wins));
            tow_json_set(&j, o, "ties", json_integer(s->ties));
            tow_json_set(&j, o, "losses", json_integer(s->losses));
            tow_json_set(&j, o, "head_to_head", tow_json_num(s->head_to_head));
            tow_json_set(&j, o, "total_margin", tow_json_num(s->total_margin_m));
            tow_json_append(&j, st, o);
        }
        tow_json_set(&j, root, "standings", st);
        /* The margin matrix: rows and columns in entry (name) order. */
        json_t *mx = tow_json_object(&j), *ids = tow_json_array(&j);
        json_t *rows = streamed ? json_string(STREAM_PULL) : tow_json_array(&j);
        for (int i = 0; i < lg->n; i++) {
            tow_json_append(&j, ids, json_string(entry_id(rep, i)));
            if (!streamed)
                tow_json_append(&j, rows, pull_row(lg, i));
        }
        tow_json_set(&j, mx, "ids", ids);
        tow_json_set(&j, mx, "meaning", json_string(
            "pull[i][j]: how far ids[i] pulled the block toward its own side at t = 1 s "
            "against ids[j], m"));
        tow_json_set(&j, mx, "pull", rows);
        tow_json_set(&j, root, "margin_matrix", mx);
        champion = lg->n > 0 && lg->standings ? lg->standings[0].entry : -1;
    }
    if (streamed) {
        tow_json_set(&j, root, "matches", json_string(STREAM_MATCHES));
    } else {
        json_t *ms = tow_json_array(&j);
        for (int i = 0; rep->bracket && i < rep->bracket->match_count; i++)
            tow_json_append(&j, ms, report_match_json(rep, &rep->bracket->matches[i]));
        for (int i = 0; rep->league && i < rep->league->match_count; i++)
            tow_json_append(&j, ms, report_match_json(rep, &rep->league->matches[i]));
        tow_json_set(&j, root, "matches", ms);
    }
    tow_json_set(&j, root, "champion", champion >= 0 ? json_string(entry_id(rep, champion))
                                                      : json_null());
    return tow_json_finish(&j, root);
}

/* The whole document as one tree, printed by jansson. */
static char *results_as_tree(const tow_report *rep)
{
    json_t *root = results_root(rep, 0);
    tow_strbuf b = {0};
    if (!root || json_dump_callback(root, append_text, &b, RESULTS_FLAGS) != 0)
        b.failed = 1;
    json_decref(root);
    tow_strbuf_puts(&b, "\n"); /* jansson ends without a newline; a text file should not */
    return tow_strbuf_finish(&b);
}

char *tow_report_results_json(const tow_report *rep)
{
    json_t *root = results_root(rep, 1);
    tow_strbuf head = {0};
    if (!root || json_dump_callback(root, append_text, &head, RESULTS_FLAGS) != 0)
        head.failed = 1;
    json_decref(root);
    char *text = tow_strbuf_finish(&head);
    if (!text)
        return NULL;
    int depth_m = 0, depth_p = 0;
    const char *at_m = find_once(text, STREAMED_MATCHES, &depth_m);
    const char *at_p = rep->league ? find_once(text, STREAMED_PULL, &depth_p) : NULL;
    if (!at_m || (rep->league && !at_p) || (at_p && at_p > at_m)) {
        free(text); /* a placeholder not where it belongs: no streaming */
        return results_as_tree(rep);
    }
    tow_strbuf b = {0};
    const char *rest = text;
    if (at_p) {
        tow_strbuf_add(&b, rest, (size_t)(at_p - rest));
        stream_pull(&b, rep->league, depth_p);
        rest = at_p + strlen(STREAMED_PULL);
    }
    tow_strbuf_add(&b, rest, (size_t)(at_m - rest));
    stream_matches(&b, rep, depth_m);
    tow_strbuf_puts(&b, at_m + strlen(STREAMED_MATCHES));
    tow_strbuf_puts(&b, "\n");
    free(text);
    return tow_strbuf_finish(&b);
}

/* ---- bracket.txt ---- */

/* Where a lot decided a seed: "seed 3 by lot among 5 equal pulls: ID",
 * after a blank line when lead. Returns the lines written. */
static int text_lots(tow_strbuf *b, const tow_report *rep, int lead)
{
    int *by_seed = rep->have_draw ? seed_index(rep) : NULL;
    int shown = 0;
    for (int s = 0; by_seed && s < rep->entry_count; s++) {
        int e = by_seed[s];
        if (e < 0 || rep->entries[e].lot_group <= 0)
            continue;
        const tow_bracket_entry *en = &rep->entries[e];
        if (!shown++)
            tow_strbuf_printf(b, "%sSeeds by lot (draw seed %" PRIu64 ", %s; qualifying pulls "
                                 "within 0.001 mm are equal):\n",
                              lead ? "\n" : "", rep->draw_seed,
                              rep->draw_seed_given ? "given" : "derived from the inputs");
        char mm[32];
        tow_strbuf_printf(b, "  seed %d by lot among %d equal pulls: %s (pull %s mm)\n", en->seed,
                          en->lot_among, en->id,
                          isfinite(en->qualifying_pull_m)
                              ? tow_report_mm(en->qualifying_pull_m, mm, sizeof mm) : "failed");
    }
    free(by_seed);
    return shown;
}

static void text_disq(tow_strbuf *b, const tow_report *rep)
{
    if (rep->disq_count == 0)
        return;
    tow_strbuf_printf(b, "\nDisqualified (%d):\n", rep->disq_count);
    for (int i = 0; i < rep->disq_count; i++) {
        const tow_excluded *d = &rep->disq[i];
        char *f = tow_utf8_clean(d->file);
        tow_strbuf_printf(b, "  %s (%s)\n", d->id, f ? f : "?");
        free(f);
        for (int k = 0; k < d->reason_count; k++) {
            char *why = tow_utf8_clean(d->reasons[k]);
            tow_strbuf_printf(b, "    - %s\n", why ? why : "?");
            free(why);
        }
    }
}

char *tow_report_text(const tow_report *rep)
{
    tow_strbuf b = {0};
    if (rep->bracket) {
        const tow_bracket *br = rep->bracket;
        tow_strbuf_printf(&b, "Tug of war tournament: %d entrant%s, bracket of %d, seeding %s\n",
                    rep->entry_count, rep->entry_count == 1 ? "" : "s", br->size,
                    rep->seeding ? rep->seeding : "name");
        text_lots(&b, rep, 1);
        for (int r = 1; r <= br->rounds; r++) {
            char buf[32];
            tow_strbuf_printf(&b, "\n%s\n", tow_report_round_name(r, br->rounds, buf, sizeof buf));
            int *lv = tow_bracket_level(br, r - 1);
            int pairs = (br->size >> (r - 1)) / 2;
            for (int k = 0; k < pairs; k++) {
                int l = lv[2 * k], rt = lv[2 * k + 1];
                if (l < 0 || rt < 0) {
                    int who = l >= 0 ? l : rt;
                    if (who >= 0)
                        tow_strbuf_printf(&b, "  (%d) %-24s bye\n", rep->entries[who].seed,
                                    rep->entries[who].id);
                    continue;
                }
                const tow_bracket_match *m = NULL;
                for (int q = 0; q < br->match_count && !m; q++)
                    if (br->matches[q].round == r && br->matches[q].left == l &&
                        br->matches[q].right == rt)
                        m = &br->matches[q];
                if (!m)
                    continue;
                char mm[32];
                tow_strbuf_printf(&b, "  (%d) %-20s vs (%d) %-20s x(1) = %9s mm  -> %s",
                            rep->entries[l].seed, rep->entries[l].id, rep->entries[rt].seed,
                            rep->entries[rt].id, tow_report_mm(m->result.x1_m, mm, sizeof mm),
                            rep->entries[m->winner].id);
                if (m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE)
                    tow_strbuf_printf(&b, " (tie-break: %s)", tow_report_tiebreak_text(m, rep->entries));
                if (!m->result.ok)
                    tow_strbuf_puts(&b, " (simulation failed: failure rule)");
                tow_strbuf_puts(&b, "\n");
            }
        }
        if (br->champion >= 0)
            tow_strbuf_printf(&b, "\nChampion: %s (seed %d)\n", rep->entries[br->champion].id,
                        rep->entries[br->champion].seed);
        else
            tow_strbuf_puts(&b, "\nChampion: none (no qualified entries)\n");
    }
    if (rep->league) {
        const tow_league *lg = rep->league;
        tow_strbuf_printf(&b, "Tug of war league: %d entrant%s, %d match%s\n\n", lg->n,
                    lg->n == 1 ? "" : "s", lg->match_count, lg->match_count == 1 ? "" : "es");
        if (text_lots(&b, rep, 0))
            tow_strbuf_puts(&b, "\n");
        tow_strbuf_printf(&b, "  %4s  %-24s %6s %4s %4s %4s %14s\n", "rank", "entry", "points", "won",
                    "tied", "lost", "total margin");
        for (int i = 0; i < lg->n; i++) {
            const tow_league_standing *s = &lg->standings[i];
            char mm[32];
            tow_strbuf_printf(&b, "  %4d  %-24s %6.1f %4d %4d %4d %11s mm\n", s->rank,
                        rep->entries[s->entry].id, s->points, s->wins, s->ties, s->losses,
                        tow_report_mm(s->total_margin_m, mm, sizeof mm));
        }
        if (lg->n > 0)
            tow_strbuf_printf(&b, "\nChampion: %s\n", rep->entries[lg->standings[0].entry].id);
        else
            tow_strbuf_puts(&b, "\nChampion: none (no qualified entries)\n");
    }
    text_disq(&b, rep);
    return tow_strbuf_finish(&b);
}

/* ---- Files ---- */
