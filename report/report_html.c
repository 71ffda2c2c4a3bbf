/* report_html.c - index.html: one self-contained offline page that a class
 * reads at a glance.
 *
 * Top to bottom: the placements (champion, runner-up, semifinalists), a
 * legend that says how to read every number, the bracket (bracket_html.c)
 * or the standings and heat map, the match viewer, the entrants with where
 * each one went, an entry report per entrant (its study, entry_data.c), the
 * disqualified files with their reasons, and the provenance of the run.
 * Everything but the charts is static HTML, so it shows without scripts;
 * the scripts are report/page/ (html.c puts them in). */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Page data: this many matches at most carry curves (a big league would
 * otherwise make a page no browser opens); heat map up to this many
 * entries; entry reports up to TOW_REPORT_MAX_ENTRY_REPORTS entrants. */
#define PAGE_MAX_CURVE_MATCHES 2000
#define PAGE_MAX_HEATMAP_ENTRIES 200
#define PAGE_COMPACT_HEATMAP_ENTRIES 40  /* above: a canvas, one block per match */

typedef struct {
    const tow_bracket_match *m;     /* first match */
    int count;                      /* how many */
} match_list;

static match_list page_matches(const tow_report *rep)
{
    match_list l = {NULL, 0};
    if (rep->bracket) {
        l.m = rep->bracket->matches;
        l.count = rep->bracket->match_count;
    } else if (rep->league) {
        l.m = rep->league->matches;
        l.count = rep->league->match_count;
    }
    return l;
}

static int rounds_of(const tow_report *rep)
{
    return rep->bracket ? rep->bracket->rounds : 0;
}

static const char *label_of(const tow_report *rep, const tow_bracket_match *m, char *buf,
                            size_t size)
{
    return tow_report_match_label(m->round, m->index, rounds_of(rep), buf, size);
}

/* ---- Where each entrant went ---- */

/* Had a bye in round 1? */
static int had_bye(const tow_report *rep, int e)
{
    const tow_bracket *b = rep->bracket;
    if (!b || b->size < 2)
        return 0;
    int *l0 = tow_bracket_level(b, 0);
    for (int k = 0; k < b->size / 2; k++)
        if ((l0[2 * k] == e && l0[2 * k + 1] < 0) || (l0[2 * k + 1] == e && l0[2 * k] < 0))
            return 1;
    return 0;
}

/* The match in which entrant e went out (NULL: never lost). */
static const tow_bracket_match *lost_in(const tow_report *rep, int e)
{
    match_list l = page_matches(rep);
    if (!rep->bracket)
        return NULL;
    for (int i = 0; i < l.count; i++)
        if ((l.m[i].left == e || l.m[i].right == e) && l.m[i].winner != e)
            return &l.m[i];
    return NULL;
}

/* One line: "Champion", "Runner-up: lost the Final to X (x(1) = ... mm)",
 * "eliminated in Quarterfinal 2 by X (...)"; for a league the rank. */
static void result_text(tow_strbuf *b, const tow_report *rep, int e)
{
    if (rep->league) {
        const tow_league *lg = rep->league;
        for (int i = 0; i < lg->n; i++)
            if (lg->standings[i].entry == e) {
                const tow_league_standing *s = &lg->standings[i];
                tow_strbuf_printf(b, "rank %d of %d: %d won, %d tied, %d lost, %.1f points",
                                  s->rank, lg->n, s->wins, s->ties, s->losses, s->points);
            }
        return;
    }
    const tow_bracket *br = rep->bracket;
    if (br->champion == e) {
        tow_strbuf_puts(b, "Champion");
        return;
    }
    const tow_bracket_match *m = lost_in(rep, e);
    if (!m)
        return;
    char label[64], mm[32];
    int winner = m->winner;
    if (m->round == br->rounds)
        tow_strbuf_puts(b, "Runner-up: lost the Final to ");
    else if (m->round == br->rounds - 1)
        tow_strbuf_printf(b, "Semifinalist: lost %s to ", label_of(rep, m, label, sizeof label));
    else
        tow_strbuf_printf(b, "eliminated in %s by ", label_of(rep, m, label, sizeof label));
    tow_strbuf_printf(b, "%s (x(1) = %s mm)", rep->entries[winner].id,
                      tow_report_mm(m->result.x1_m, mm, sizeof mm));
}

/* The whole way: "Round 1: bye; Quarterfinal 1: beat X (x(1) = ...); ...". */
static char *path_text(const tow_report *rep, int e)
{
    tow_strbuf b = {0};
    if (had_bye(rep, e))
        tow_strbuf_puts(&b, "Round 1: bye; ");
    match_list l = page_matches(rep);
    int shown = 0;
    for (int i = 0; i < l.count && rep->bracket; i++) {
        const tow_bracket_match *m = &l.m[i];
        if (m->left != e && m->right != e)
            continue;
        char label[64], mm[32];
        int other = m->left == e ? m->right : m->left;
        tow_strbuf_printf(&b, "%s%s: %s %s (x(1) = %s mm)", shown++ ? "; " : "",
                          label_of(rep, m, label, sizeof label), m->winner == e ? "beat" : "lost to",
                          rep->entries[other].id, tow_report_mm(m->result.x1_m, mm, sizeof mm));
    }
    tow_strbuf_puts(&b, shown ? " - " : "");
    result_text(&b, rep, e);
    return tow_strbuf_finish(&b);
}

/* ---- Sections ---- */

static void placements_html(tow_strbuf *b, const tow_report *rep)
{
    tow_strbuf_puts(b, "<div id=\"placements\">");
    if (rep->league) {
        const tow_league *lg = rep->league;
        for (int i = 0; i < lg->n && i < 3; i++) {
            static const char *place[] = {"League winner", "Second", "Third"};
            tow_strbuf_printf(b, "<div class=\"place%s\"><span class=\"label\">%s</span><b>",
                              i == 0 ? " gold" : "", place[i]);
            html_esc(b, rep->entries[lg->standings[i].entry].id);
            tow_strbuf_printf(b, "</b> %.1f points</div>", lg->standings[i].points);
        }
        if (lg->n == 0)
            tow_strbuf_puts(b, "<div class=\"place\">No qualified entrants</div>");
        tow_strbuf_puts(b, "</div>\n");
        return;
    }
    const tow_bracket *br = rep->bracket;
    tow_strbuf_puts(b, "<div class=\"place gold\" id=\"champion\"><span class=\"label\">Champion"
                       "</span><b>");
    if (br->champion >= 0)
        html_esc(b, rep->entries[br->champion].id);
    else
        tow_strbuf_puts(b, "none");
    tow_strbuf_puts(b, "</b></div>");
    match_list l = page_matches(rep);
    /* Runner-up first, then the semifinalists: the order of the podium. */
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < l.count; i++) {
            const tow_bracket_match *m = &l.m[i];
            int loser = m->winner == m->left ? m->right : m->left;
            if (m->round != br->rounds - pass)
                continue;
            char label[64], mm[32];
            tow_strbuf_printf(b, "<div class=\"place\"><span class=\"label\">%s</span><b>",
                              pass == 0 ? "Runner-up" : "Semifinalist");
            html_esc(b, rep->entries[loser].id);
            tow_strbuf_printf(b, "</b> <a href=\"#match-%d\" data-match=\"%d\">%s, x(1) = %s mm"
                                 "</a></div>", i, i, label_of(rep, m, label, sizeof label),
                              tow_report_mm(m->result.x1_m, mm, sizeof mm));
        }
    tow_strbuf_puts(b, "</div>\n");
}

static void legend_html(tow_strbuf *b, const tow_report *rep)
{
    tow_strbuf_puts(b,
        "<section id=\"legend\"><h2>How to read this page</h2><dl>\n"
        "<dt>A match</dt><dd>One second of pulling a 20 kg block from rest at the centre, "
        "passive fiber force off (the rules). ");
    /* A bracket draws a match as a box; a league names it "row v column". */
    tow_strbuf_puts(b, rep->bracket
        ? "The <b>upper</b> entrant of a box is muscle 1 (<span class=\"sw left\"></span> "
          "left), the <b>lower</b> one muscle 2 (<span class=\"sw right\"></span> right).</dd>\n"
        : "In a match \"A vs B\" (the viewer's list) A is muscle 1 "
          "(<span class=\"sw left\"></span> left) and B muscle 2 "
          "(<span class=\"sw right\"></span> right).</dd>\n");
    tow_strbuf_puts(b,
        "<dt>x(1)</dt><dd>Where the block is at t = 1 s, in mm. <b>x(1) &lt; 0</b>: the block "
        "ended on the left, so the left entrant (muscle 1) won; <b>x(1) &gt; 0</b>: the right "
        "entrant (muscle 2) won. Every number is rounded once, to 0.001 mm, the same on this "
        "page, in bracket.txt, in results.json (x1_mm) and on the terminal.</dd>\n"
        "<dt>A tie and the tie-break chain</dt><dd>|x(1)| &le; 0.001 mm (1e-6 m) is a tie, "
        "decided in order by <ol><li><b>x_integral</b>: the side the block spent more of the "
        "match on (the integral of x over the second), when it is more than 1e-6 m&nbsp;s "
        "(0.001 mm for a second);</li><li><b>excitation_integral</b>: the entrant that used "
        "less excitation, when the two integrals differ by more than 1e-6 s;</li><li><b>seed</b>: "
        "the better (lower) seed; <b>seed (drawn)</b> when the two seeds were drawn by lot "
        "among equal qualifying pulls.</li></ol> Each rule decides only when its number is "
        "certainly beyond its band: a match near a band is played again at tighter "
        "tolerances until the solver's error cannot change the verdict. A difference no one "
        "can see (a nanosecond later step, rounding) decides nothing. Two entries that build "
        "to the same muscle tie exactly. Each match says which rule decided when it was not "
        "x(1).</dd>\n");
    if (rep->bracket)
        tow_strbuf_puts(b,
            "<dt>Seeding</dt><dd><b>pull</b>: before the tournament every entrant pulls "
            "against the house muscle (a legal reference muscle shipped with the rules); the "
            "<b>qualifying pull</b> is how far, in mm, it drew the block toward its own side in "
            "that one second. The largest pull is seed 1. Pulls within 0.001 mm (1e-6 m) of "
            "each other are equal (certified like a match), and equal pulls are ordered by "
            "<b>lot</b>, drawn from the draw seed in results.json (given with --draw-seed or "
            "derived from the files, so a rerun draws the same), never by names or file "
            "order; the entrants table says where a lot decided. Seeds are placed in the standard "
            "order (1 and 2 can meet only in the Final); when the field is not a power of two "
            "the top seeds get a <b>bye</b>: they go straight to round 2, shown as a dashed "
            "chip.</dd>\n"
            "<dt>Rounds</dt><dd>Round 1, Round 2, ... then Quarterfinals (8 left), Semifinals "
            "(4 left) and the Final.</dd>\n");
    else
        tow_strbuf_puts(b,
            "<dt>League</dt><dd>Every entrant meets every other once. A win is 1 point, a tie "
            "(|x(1)| &le; 0.001 mm) half a point each. Ties on points: head-to-head points (shown "
            "only for entries level on points), then total margin (the sum of an entrant's pulls "
            "toward its own side, mm). Standings, heat map and entry reports are in rank order. "
            "The heat map cell (row, column) is how far the row entrant pulled the block toward "
            "itself against the column entrant: green when the row entrant won, full colour from "
            "the printed scale (the 95th percentile) on; above 40 entries it is one block per "
            "match, named when pointed at.</dd>\n");
    tow_strbuf_puts(b,
        "<dt>The viewer</dt><dd>For the chosen match: the excitation each muscle file "
        "defines, the activation that follows it, the fiber length over l0 (dashed lines in "
        "each entrant's colour, grey where both agree: the ends of the range where the fiber "
        "can make active force; beyond them, shaded, a fully activated muscle pulls with no "
        "active force), the tendon force, and the block position. The animation has a zoom "
        "and a distance scale: the whole track with both supports and muscles always shows, "
        "and under it a magnifier of the block's centre, so a 0.9 mm win is visible.</dd>\n"
        "</dl></section>\n");
}

static void viewer_html(tow_strbuf *b, const tow_report *rep)
{
    match_list l = page_matches(rep);
    char **labels = calloc((size_t)l.count + 1, sizeof *labels);
    if (!labels) {
        b->failed = 1;
        return;
    }
    for (int i = 0; i < l.count; i++) {
        tow_strbuf o = {0};
        char label[64], mm[32];
        tow_strbuf_printf(&o, "%s: %s vs %s (x(1) = %s mm)", label_of(rep, &l.m[i], label, sizeof label),
                          rep->entries[l.m[i].left].id, rep->entries[l.m[i].right].id,
                          tow_report_mm(l.m[i].result.x1_m, mm, sizeof mm));
        labels[i] = tow_strbuf_finish(&o);
    }
    html_viewer(b, (const char *const *)labels, l.count);
    for (int i = 0; i < l.count; i++)
        free(labels[i]);
    free(labels);
}

/* Diverging colour of a pull: green when the row entry won, red when it
 * lost, full colour at |pull| >= scale (the scale is printed with the map). */
static void heat_colour(char *buf, size_t size, double pull, double scale)
{
    double v = scale > 0 ? pull / scale : 0.0;
    if (!isfinite(v))
        v = 0.0;
    v = v > 1 ? 1 : v < -1 ? -1 : v;
    int fade = (int)lround(255.0 * (1.0 - fabs(v)));
    if (v >= 0)
        snprintf(buf, size, "rgb(%d,255,%d)", fade, fade);
    else
        snprintf(buf, size, "rgb(255,%d,%d)", fade, fade);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The colour scale of the heat map, m: the 95th percentile of |pull| over
 * the played pairs (one entrant's +-163 mm does not wash out everyone
 * else's few mm); *beyond: how many cells are at or past it. */
static double heat_scale(const tow_league *lg, int *beyond)
{
    size_t n = (size_t)lg->n, count = 0;
    double *v = malloc((n * n + 1) * sizeof *v);
    double scale = 0.0;
    *beyond = 0;
    if (!v)
        return 0.0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            if (i != j && isfinite(lg->pull_m[i * n + j]))
                v[count++] = fabs(lg->pull_m[i * n + j]);
    if (count) {
        qsort(v, count, sizeof *v, cmp_double);
        scale = v[(size_t)floor(0.95 * (double)(count - 1))];
        for (size_t k = 0; k < count; k++)
            *beyond += v[k] > scale;
    }
    free(v);
    return scale;
}

/* Entries level on points with standing i (head-to-head only means
 * something among them). */
static int level_on_points(const tow_league *lg, int i)
{
    for (int k = 0; k < lg->n; k++)
        if (k != i && lg->standings[k].points == lg->standings[i].points)
            return 1;
    return 0;
}

/* Match index of the pair (lo, hi) of entry indices in league order. */
static long pair_match(const tow_league *lg, int i, int j)
{
    int lo = i < j ? i : j, hi = i < j ? j : i;
    return (long)lo * (2L * lg->n - lo - 1) / 2 + (hi - lo - 1);
}

static void league_html(tow_strbuf *b, const tow_report *rep, double scale, int beyond)
{
    const tow_league *lg = rep->league;
    tow_strbuf_puts(b, "<section id=\"standings-section\"><h2>Standings</h2>\n<table id=\"standings\">"
                       "<tr><th>rank</th><th class=\"l\">entry</th><th>points</th><th>won</th>"
                       "<th>tied</th><th>lost</th><th title=\"points against the entries level on "
                       "points with it; shown only where entries are level on points\">"
                       "head-to-head</th><th>total margin (mm)</th></tr>\n");
    for (int i = 0; i < lg->n; i++) {
        const tow_league_standing *s = &lg->standings[i];
        char mm[32], h2h[32] = "-";
        if (level_on_points(lg, i))
            snprintf(h2h, sizeof h2h, "%.1f", s->head_to_head);
        tow_strbuf_puts(b, "<tr data-entry=\"");
        html_esc(b, rep->entries[s->entry].id);
        tow_strbuf_printf(b, "\"><td>%d</td><td class=\"l\">", s->rank);
        html_esc(b, rep->entries[s->entry].id);
        tow_strbuf_printf(b, "</td><td>%.1f</td><td>%d</td><td>%d</td><td>%d</td><td>%s</td>"
                             "<td>%s</td></tr>\n", s->points, s->wins, s->ties, s->losses,
                          h2h, tow_report_mm(s->total_margin_m, mm, sizeof mm));
    }
    tow_strbuf_puts(b, "</table>\n<p class=\"note\">Head-to-head is shown only for entries level "
                       "on points (\"-\": not needed); it is their points against each other.</p>\n"
                       "<h2 id=\"margins\">Margins</h2>\n");
    if (lg->n > PAGE_MAX_HEATMAP_ENTRIES) {
        tow_strbuf_printf(b, "<p>%d entries: the heat map is left out (more than %d); the matrix "
                             "is in results.json.</p></section>\n", lg->n, PAGE_MAX_HEATMAP_ENTRIES);
        return;
    }
    char sc[32], c0[48], c1[48];
    tow_report_mm(scale, sc, sizeof sc);
    heat_colour(c0, sizeof c0, -scale, scale);
    heat_colour(c1, sizeof c1, scale, scale);
    tow_strbuf_puts(b, "<p>Cell (row, column): how far the row entry pulled the block toward its "
                       "own side at t = 1 s against the column entry, in mm (green: row won). Rows "
                       "and columns in the order of the standings (rank 1 first). Click a cell to "
                       "watch the match.</p>\n");
    tow_strbuf_printf(b, "<p class=\"heat-scale\" id=\"heat-scale\">Colour scale: "
                         "<span class=\"ramp\" style=\"background:linear-gradient(to right,%s,#fff,%s)"
                         "\"></span> from &minus;%s mm (red, the row lost) through 0 (white) to "
                         "%s mm (green, the row won), the 95th percentile of |pull|; %d of %d "
                         "cells are beyond it and shown at full colour.</p>\n",
                      c0, c1, sc[0] == '+' ? sc + 1 : sc, sc, beyond, lg->n * (lg->n - 1));
    if (lg->n > PAGE_COMPACT_HEATMAP_ENTRIES) {
        /* A compact map: one block per match on a canvas (page.js draws it from
         * the page data), the pair and margin on hover. */
        tow_strbuf_printf(b, "<div class=\"heat-canvas-wrap\"><canvas id=\"heatmap-canvas\" "
                             "data-n=\"%d\" aria-label=\"margin heat map, %d entries in rank "
                             "order\"></canvas><p id=\"heat-info\" class=\"note\">Point at a block "
                             "for the pair and the margin; click it to watch the match.</p></div>"
                             "</section>\n", lg->n, lg->n);
        return;
    }
    tow_strbuf_puts(b, "<div class=\"bracket-wrap\"><table id=\"heatmap\" class=\"heat\"><tr><th></th>");
    for (int jj = 0; jj < lg->n; jj++) {
        int j = lg->standings[jj].entry;
        tow_strbuf_printf(b, "<th title=\"rank %d\">", lg->standings[jj].rank);
        html_esc(b, rep->entries[j].id);
        tow_strbuf_puts(b, "</th>");
    }
    tow_strbuf_puts(b, "</tr>\n");
    for (int ii = 0; ii < lg->n; ii++) {
        int i = lg->standings[ii].entry;
        tow_strbuf_printf(b, "<tr><th class=\"l\">%d. ", lg->standings[ii].rank);
        html_esc(b, rep->entries[i].id);
        tow_strbuf_puts(b, "</th>");
        for (int jj = 0; jj < lg->n; jj++) {
            int j = lg->standings[jj].entry;
            if (i == j) {
                tow_strbuf_puts(b, "<td></td>");
                continue;
            }
            double pull = lg->pull_m[(size_t)i * lg->n + j];
            char colour[48];
            heat_colour(colour, sizeof colour, pull, scale);
            tow_strbuf_printf(b, "<td data-match=\"%ld\" style=\"background:%s\">%.1f</td>",
                              pair_match(lg, i, j), colour, 1000.0 * pull);
        }
        tow_strbuf_puts(b, "</tr>\n");
    }
    tow_strbuf_puts(b, "</table></div></section>\n");
}

/* The entrants in the order of the page: by seed in a tournament, by rank
 * in a league. Returns a malloc'd array of entry indices (NULL: no memory). */
static int *page_order(const tow_report *rep)
{
    int *order = malloc(((size_t)rep->entry_count + 1) * sizeof *order);
    if (!order)
        return NULL;
    int k = 0;
    if (rep->league) {
        for (int i = 0; i < rep->league->n && k < rep->entry_count; i++)
            order[k++] = rep->league->standings[i].entry;
        return order;
    }
    for (int s = 1; s <= rep->entry_count; s++)
        for (int i = 0; i < rep->entry_count; i++)
            if (rep->entries[i].seed == s && k < rep->entry_count)
                order[k++] = i;
    for (; k < rep->entry_count; k++)   /* never: seeds are 1..n */
        order[k] = k;
    return order;
}

static void entrants_html(tow_strbuf *b, const tow_report *rep, char **paths)
{
    int links = rep->entry_link_dir != NULL;
    tow_strbuf_puts(b, "<section id=\"entrants-section\"><h2>Entrants</h2>\n<table id=\"entrants\">"
                       "<tr><th>seed</th><th class=\"l\">entry</th><th class=\"l\">file</th>"
                       "<th class=\"l\">muscle</th><th>qualifying pull (mm)</th>"
                       "<th class=\"l\">result</th><th class=\"l\">SHA-256 of the file</th></tr>\n");
    int *order = page_order(rep);
    if (!order) {
        b->failed = 1;
        return;
    }
    for (int k = 0; k < rep->entry_count; k++) {
        int i = order[k];
        {
            const tow_bracket_entry *e = &rep->entries[i];
            char mm[32];
            tow_strbuf_printf(b, "<tr data-entry=\"%s\"><td>%d</td><td class=\"l\">", e->id, e->seed);
            if (rep->field && rep->entry_count <= TOW_REPORT_MAX_ENTRY_REPORTS)
                tow_strbuf_printf(b, "<a href=\"#entry-%s\">%s</a>", e->id, e->id);
            else
                html_esc(b, e->id);
            tow_strbuf_puts(b, "</td><td class=\"l\">");
            if (links)
                tow_strbuf_printf(b, "<a href=\"%s/%s.msl\">", rep->entry_link_dir, e->id);
            html_esc(b, e->file);
            tow_strbuf_puts(b, links ? "</a>" : "");
            tow_strbuf_puts(b, "</td><td class=\"l\">");
            html_esc(b, e->muscle_name);
            tow_strbuf_printf(b, "</td><td>%s",
                              isfinite(e->qualifying_pull_m)
                                  ? tow_report_mm(e->qualifying_pull_m, mm, sizeof mm) : "-");
            if (rep->have_draw && e->lot_group > 0)
                tow_strbuf_printf(b, "<br><small>seed %d by lot among %d equal pulls</small>",
                                  e->seed, e->lot_among);
            tow_strbuf_puts(b, "</td><td class=\"l\">");
            result_text(b, rep, i);
            tow_strbuf_printf(b, "</td><td class=\"l mono\" title=\"%s\">%.12s</td></tr>\n",
                              e->sha256, e->sha256[0] ? e->sha256 : "-");
        }
    }
    free(order);
    tow_strbuf_puts(b, "</table>\n</section>\n");
    (void)paths;
}

/* The matches of entrant e, as a table with links to the viewer and the .mot. */
static void entry_matches_html(tow_strbuf *b, const tow_report *rep, int e)
{
    match_list l = page_matches(rep);
    tow_strbuf_puts(b, "<table class=\"matches\"><tr><th class=\"l\">match</th><th class=\"l\">"
                       "side</th><th class=\"l\">opponent</th><th>x(1) (mm)</th><th>pull toward "
                       "it (mm)</th><th class=\"l\">result</th><th class=\"l\">files</th></tr>\n");
    for (int i = 0; i < l.count; i++) {
        const tow_bracket_match *m = &l.m[i];
        if (m->left != e && m->right != e)
            continue;
        int side = m->left == e ? 0 : 1, other = side ? m->left : m->right;
        char label[64], mm[32], pull[32];
        tow_strbuf_printf(b, "<tr><td class=\"l\"><a href=\"#viewer\" data-match=\"%d\">%s</a></td>"
                             "<td class=\"l\">%s</td><td class=\"l\">", i,
                          label_of(rep, m, label, sizeof label), side ? "right" : "left");
        html_esc(b, rep->entries[other].id);
        tow_strbuf_printf(b, "</td><td>%s</td><td>%s</td><td class=\"l\">%s%s%s</td><td class=\"l\">",
                          tow_report_mm(m->result.x1_m, mm, sizeof mm),
                          tow_report_mm(tow_match_pull_m(&m->result, side), pull, sizeof pull),
                          m->winner == e ? "won" : "lost",
                          m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE ? " on tie-break " : "",
                          m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE
                              ? tow_report_tiebreak_text(m, rep->entries) : "");
        if (m->mot_file) {
            tow_strbuf_puts(b, "<a href=\"");
            html_esc(b, m->mot_file);
            tow_strbuf_puts(b, "\">.mot</a>");
        }
        tow_strbuf_puts(b, "</td></tr>\n");
    }
    tow_strbuf_puts(b, "</table>\n");
}

static void entry_reports_html(tow_strbuf *b, const tow_report *rep, char **paths)
{
    tow_strbuf_puts(b, "<section id=\"entry-reports\"><h2>Entry reports</h2>\n"
                       "<p class=\"note\">Open an entrant for its parameters and how close each "
                       "is to its limit, its matches, its own muscle in the lab's isometric and "
                       "isokinetic experiments (full excitation, passive force off as in a match) "
                       "and how its margin against the house muscle would change with its fiber "
                       "length (volume kept) or its tendon slack length.</p>\n");
    int *order = page_order(rep);
    if (!order) {
        b->failed = 1;
        return;
    }
    for (int k = 0; k < rep->entry_count; k++) {
        int i = order[k];
        {
            const tow_bracket_entry *e = &rep->entries[i];
            /* A tournament lists by seed, a league by rank. */
            tow_strbuf_printf(b, "<details class=\"entry\" id=\"entry-%s\" data-index=\"%d\">"
                                 "<summary>%s%d%s %s <span class=\"res\">- ", e->id, i,
                              rep->league ? "" : "(",
                              rep->league ? rep->league->standings[k].rank : e->seed,
                              rep->league ? "." : ")", e->id);
            result_text(b, rep, i);
            tow_strbuf_puts(b, "</span></summary>\n<p>");
            if (rep->entry_link_dir)
                tow_strbuf_printf(b, "File <a href=\"%s/%s.msl\">%s.msl</a> (a copy of ",
                                  rep->entry_link_dir, e->id, e->id);
            html_esc(b, e->file);
            tow_strbuf_puts(b, rep->entry_link_dir ? ")" : "");
            tow_strbuf_puts(b, ", muscle ");
            html_esc(b, e->muscle_name);
            tow_strbuf_printf(b, ", SHA-256 <span class=\"mono\">%s</span></p>\n<p>Path: ",
                              e->sha256[0] ? e->sha256 : "-");
            html_esc(b, paths[i] ? paths[i] : "");
            tow_strbuf_puts(b, "</p>\n");
            const tow_check_report *check = rep->field && i < rep->field->entrant_count
                                                ? &rep->field->entrants[i].entry.report : NULL;
            report_entry_tables(b, e->muscle, check);
            tow_strbuf_puts(b, "<h3>Matches</h3>\n");
            entry_matches_html(b, rep, i);
            tow_strbuf_puts(b, "<div class=\"charts\"></div>\n</details>\n");
        }
    }
    free(order);
    tow_strbuf_puts(b, "</section>\n");
}

static void disqualified_html(tow_strbuf *b, const tow_report *rep)
{
    tow_strbuf_printf(b, "<section id=\"disq-section\"><h2>Disqualified (%d)</h2>\n"
                         "<ul id=\"disqualified\">\n", rep->disq_count);
    if (rep->disq_count == 0)
        tow_strbuf_puts(b, "<li>none</li>\n");
    for (int i = 0; i < rep->disq_count; i++) {
        const tow_excluded *d = &rep->disq[i];
        tow_strbuf_puts(b, "<li class=\"disq\"><b>");
        html_esc(b, d->file);
        tow_strbuf_puts(b, "</b><ul>");
        for (int k = 0; k < d->reason_count; k++) {
            tow_strbuf_puts(b, "<li>");
            html_esc(b, d->reasons[k]);
            tow_strbuf_puts(b, "</li>");
        }
        tow_strbuf_puts(b, "</ul></li>\n");
    }
    tow_strbuf_puts(b, "</ul></section>\n");
}

static void provenance_html(tow_strbuf *b, const tow_report *rep)
{
    tow_strbuf_puts(b, "<section id=\"provenance\"><h2>Provenance</h2>\n<table>"
                       "<tr><th class=\"l\">tool</th><td class=\"l\">tow " TOW_VERSION "</td></tr>\n"
                       "<tr><th class=\"l\">command</th><td class=\"l mono\">");
    html_esc(b, rep->command_line ? rep->command_line : "-");
    tow_strbuf_puts(b, "</td></tr>\n<tr><th class=\"l\">rules</th><td class=\"l\">");
    html_esc(b, rep->rules ? rep->rules : "-");
    tow_strbuf_printf(b, " <span class=\"mono\">SHA-256 %s</span></td></tr>\n",
                      rep->rules_sha256 ? rep->rules_sha256 : "-");
    tow_strbuf_puts(b, "<tr><th class=\"l\">house muscle</th><td class=\"l\">");
    html_esc(b, rep->house ? rep->house : "not used");
    tow_strbuf_printf(b, " <span class=\"mono\">SHA-256 %s</span></td></tr>\n",
                      rep->house_sha256 ? rep->house_sha256 : "-");
    /* The date on a line of its own: the one thing two runs differ in. */
    tow_strbuf_printf(b, "<tr><th class=\"l\">date (UTC)</th><td class=\"l\" id=\"date\">\n"
                         "%s\n</td></tr>\n", rep->date_utc ? rep->date_utc : "-");
    tow_strbuf_puts(b, "</table>\n<p class=\"note\">Each entrant's SHA-256 is in the entrants "
                       "table; results.json holds the same record.</p></section>\n");
}

/* ---- Page data ---- */

static json_t *page_data(const tow_report *rep, char **paths, double heat_scale_m)
{
    tow_json j = {0};
    json_t *root = tow_json_object(&j);
    tow_json_set(&j, root, "kind", json_string(rep->kind));
    const int rounds = rounds_of(rep);
    tow_json_set(&j, root, "rounds", json_integer(rounds));
    /* Each round's name as every other output names it (the slides too). */
    json_t *names = tow_json_set(&j, root, "round_names", tow_json_array(&j));
    for (int r = 1; r <= rounds; r++) {
        char name[32];
        tow_json_append(&j, names, json_string(tow_report_round_name(r, rounds, name,
                                                                     sizeof name)));
    }
    json_t *ents = tow_json_set(&j, root, "entries", tow_json_array(&j));
    json_t *ms = tow_json_set(&j, root, "matches", tow_json_array(&j));
    int reports = rep->field && rep->entry_count <= TOW_REPORT_MAX_ENTRY_REPORTS;
    for (int i = 0; i < rep->entry_count; i++) {
        const tow_bracket_entry *e = &rep->entries[i];
        const tow_study *st = rep->studies ? &rep->studies[i] : NULL;
        tow_json_append(&j, ents, report_entry_json(&j, e->id, e->muscle, e->seed, paths[i],
                                                    st ? &st->shape : NULL,
                                                    reports && st && st->has_body ? &st->body
                                                                                  : NULL,
                                                    "the house muscle"));
    }
    /* The compact heat map's numbers (page.js draws it): the entries in rank
     * order and the pulls in mm, row-major in that order. */
    const tow_league *lg = rep->league;
    if (lg && lg->n > PAGE_COMPACT_HEATMAP_ENTRIES && lg->n <= PAGE_MAX_HEATMAP_ENTRIES) {
        json_t *h = tow_json_set(&j, root, "heat", tow_json_object(&j));
        tow_json_set(&j, h, "scale_mm", tow_json_num(1000.0 * heat_scale_m));
        json_t *order = tow_json_set(&j, h, "order", tow_json_array(&j));
        json_t *rank = tow_json_set(&j, h, "rank", tow_json_array(&j));
        json_t *pull = tow_json_set(&j, h, "pull_mm", tow_json_array(&j));
        for (int a = 0; a < lg->n; a++) {
            tow_json_append(&j, order, json_integer(lg->standings[a].entry));
            tow_json_append(&j, rank, json_integer(lg->standings[a].rank));
            for (int c = 0; c < lg->n; c++) {
                int ra = lg->standings[a].entry, rc = lg->standings[c].entry;
                tow_json_append(&j, pull, ra == rc ? json_null()
                                          : tow_json_num(1000.0 * lg->pull_m[(size_t)ra * lg->n + rc]));
            }
        }
    }
    match_list l = page_matches(rep);
    for (int i = 0; i < l.count; i++) {
        const tow_bracket_match *m = &l.m[i];
        char label[64], mm[32];
        json_t *o = tow_json_append(&j, ms, tow_json_object(&j));
        tow_json_set(&j, o, "label", json_string(label_of(rep, m, label, sizeof label)));
        tow_json_set(&j, o, "round", json_integer(m->round));
        tow_json_set(&j, o, "left", json_integer(m->left));
        tow_json_set(&j, o, "right", json_integer(m->right));
        tow_json_set(&j, o, "winner", json_integer(m->winner));
        tow_json_set(&j, o, "x1_mm", json_string(tow_report_mm(m->result.x1_m, mm, sizeof mm)));
        tow_json_set(&j, o, "tiebreak",
                     json_string(tow_match_tiebreak_name(m->result.tiebreak)));
        tow_json_set(&j, o, "ok", json_boolean(m->result.ok));
        tow_json_set(&j, o, "seed_drawn", json_boolean(tow_report_seed_drawn(m, rep->entries)));
        if (i < PAGE_MAX_CURVE_MATCHES && o)
            report_trajectory_json(&j, o, &m->result.trajectory);
    }
    return tow_json_finish(&j, root);
}

char *tow_report_html(const tow_report *rep)
{
    tow_strbuf b = {0};
    int league = rep->league != NULL;
    char **paths = calloc((size_t)rep->entry_count + 1, sizeof *paths);
    if (!paths)
        return NULL;
    for (int i = 0; i < rep->entry_count; i++)
        paths[i] = path_text(rep, i);
    html_head(&b, league ? "Tug of war league" : "Tug of war tournament");
    tow_strbuf_printf(&b, "<h1>Virtual muscle tug of war: %s</h1>\n", league ? "league" : "tournament");
    tow_strbuf_printf(&b, "<p class=\"summary\">%d entrant%s, %d disqualified", rep->entry_count,
                      rep->entry_count == 1 ? "" : "s", rep->disq_count);
    if (rep->bracket)
        tow_strbuf_printf(&b, ", bracket of %d (%d round%s)", rep->bracket->size,
                          rep->bracket->rounds, rep->bracket->rounds == 1 ? "" : "s");
    tow_strbuf_printf(&b, ", seeding: %s.</p>\n", rep->seeding ? rep->seeding : "name");
    placements_html(&b, rep);
    tow_strbuf_puts(&b, "<nav class=\"toc\">");
    tow_strbuf_puts(&b, league ? "<a href=\"#standings-section\">Standings</a>"
                               : "<a href=\"#bracket-section\">Bracket</a>"
                                 "<a href=\"#champion-box\">Final and champion</a>"
                                 "<a href=\"#present\" class=\"noprint\" title=\"for a projector: "
                                 "round by round, match by match (space, b, r, f; Esc leaves)\">"
                                 "Class mode</a>");
    tow_strbuf_puts(&b, "<a href=\"#viewer\">Match viewer</a><a href=\"#entrants-section\">Entrants"
                        "</a>");
    if (rep->field && rep->entry_count <= TOW_REPORT_MAX_ENTRY_REPORTS)
        tow_strbuf_puts(&b, "<a href=\"#entry-reports\">Entry reports</a>");
    tow_strbuf_puts(&b, "<a href=\"#disq-section\">Disqualified</a><a href=\"#legend\">How to read "
                        "this page</a><a href=\"#provenance\">Provenance</a></nav>\n");
    legend_html(&b, rep);
    if (rep->bracket)
        report_bracket_html(&b, rep);
    /* The heat map's colour scale, for the table and the canvas's data alike. */
    int beyond = 0;
    double scale = rep->league && rep->league->n <= PAGE_MAX_HEATMAP_ENTRIES
                       ? heat_scale(rep->league, &beyond) : 0.0;
    if (league)
        league_html(&b, rep, scale, beyond);
    viewer_html(&b, rep);
    entrants_html(&b, rep, paths);
    if (rep->field && rep->entry_count <= TOW_REPORT_MAX_ENTRY_REPORTS)
        entry_reports_html(&b, rep, paths);
    disqualified_html(&b, rep);
    provenance_html(&b, rep);
    html_tail(&b, page_data(rep, paths, scale));
    for (int i = 0; i < rep->entry_count; i++)
        free(paths[i]);
    free(paths);
    return tow_strbuf_finish(&b);
}
