/* bracket_html.c - the bracket of the page, laid out here so it shows
 * without scripts and scales to a class of 128.
 *
 * A tidy tree on its side: round 1 at the left, the champion at the right.
 * Played round-1 matches and compact bye chips (an entrant who starts in
 * round 2 takes one line, not a box with a "bye" in it) are stacked top to
 * bottom; every later match sits halfway between the two it is fed by.
 * Connectors are SVG elbows, each tagged with the entrant who travelled
 * along it, so the page can light up one entrant's path. Column widths are
 * chosen so the rounds and the champion fit 1280 px (7 rounds: 128). */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PAGE_W 1230        /* what the bracket may take at a 1280 px window, px */
#define COL_W_MAX 220      /* widest match box, px (few rounds) */
#define GAP_X 18           /* room for the connectors between columns, px */
#define HEAD_H 24          /* round headings, px */
#define SLOT_H 18          /* one entrant line, px */
#define X1_H 13            /* the x(1) line of a match box, px */
#define MATCH_H (2 * SLOT_H + X1_H + 3) /* a match box with its borders, px */
#define LEAF_H (SLOT_H + 2)             /* a bye chip, px */
#define V_GAP 8            /* between boxes of round 1, px */
#define CHAMP_H 40         /* the champion box, px */

typedef struct {
    int kind;              /* 0 none, 1 a played match, 2 a bye chip (round 1 only) */
    double center;         /* vertical centre, px */
    int match;             /* index into bracket->matches (kind 1) */
    int entrant;           /* who leaves this node: winner (1), the entrant (2) */
} node;

typedef struct {
    const tow_report *rep;
    const tow_bracket *br;
    node *nodes;           /* per round r (1-based) and pair k: nodes[offset[r] + k] */
    int *offset;
    double cursor;         /* next free y in round 1 */
} layout;

static int find_match(const tow_bracket *br, int round, int l, int r)
{
    for (int q = 0; q < br->match_count; q++)
        if (br->matches[q].round == round && br->matches[q].left == l && br->matches[q].right == r)
            return q;
    return -1;
}

static double place(layout *L, int r, int k)
{
    node *n = &L->nodes[L->offset[r] + k];
    int *lv = tow_bracket_level(L->br, r - 1);
    int a = lv[2 * k], c = lv[2 * k + 1];
    if (r == 1) {
        if (a >= 0 && c >= 0) {
            n->kind = 1;
            n->match = find_match(L->br, 1, a, c);
            n->entrant = n->match >= 0 ? L->br->matches[n->match].winner : -1;
            n->center = L->cursor + MATCH_H / 2.0;
            L->cursor += MATCH_H + V_GAP;
        } else {
            n->kind = 2;
            n->entrant = a >= 0 ? a : c;
            n->center = L->cursor + LEAF_H / 2.0;
            L->cursor += LEAF_H + V_GAP;
        }
        return n->center;
    }
    double c1 = place(L, r - 1, 2 * k), c2 = place(L, r - 1, 2 * k + 1);
    n->center = (c1 + c2) / 2.0;
    n->kind = a >= 0 && c >= 0 ? 1 : 0;
    n->match = n->kind ? find_match(L->br, r, a, c) : -1;
    if (n->match < 0)
        n->kind = 0;
    n->entrant = n->kind ? L->br->matches[n->match].winner : -1;
    return n->center;
}

/* Box width: the rounds and the champion share the width of a 1280 px
 * window, so 7 rounds (128 entrants) get 138 px boxes and fewer rounds
 * wider ones, for longer names. */
static int col_w_for(int rounds)
{
    int w = (PAGE_W - rounds * GAP_X) / (rounds + 1);
    return w > COL_W_MAX ? COL_W_MAX : w;
}

static double col_x_w(int col_w, int r) { return (r - 1) * (col_w + GAP_X); } /* left of round r */

static void slot_html(tow_strbuf *b, const tow_report *rep, int e, int round, int win,
                      const char *extra)
{
    const tow_bracket_entry *en = &rep->entries[e];
    tow_strbuf_printf(b, "<div class=\"slot%s\" data-entry=\"", win ? " win" : "");
    html_esc(b, en->id);
    tow_strbuf_printf(b, "\" data-round=\"%d\" title=\"", round);
    html_esc(b, en->id);
    tow_strbuf_puts(b, " (seed ");
    tow_strbuf_printf(b, "%d", en->seed);
    if (rep->have_draw && en->lot_group > 0)
        tow_strbuf_printf(b, " by lot among %d equal pulls", en->lot_among);
    tow_strbuf_puts(b, "; muscle ");
    html_esc(b, en->muscle_name);
    tow_strbuf_printf(b, ")\"><span class=\"seed\">(%d)</span><span class=\"nm\">", en->seed);
    html_esc(b, en->id);
    tow_strbuf_puts(b, "</span>");
    if (extra)
        tow_strbuf_puts(b, extra);
    tow_strbuf_puts(b, "</div>");
}

static void connector(tow_strbuf *b, const tow_report *rep, double x1, double y1, double x2,
                      double y2, int entrant)
{
    double xm = x1 + GAP_X / 2.0;
    tow_strbuf_printf(b, "<path d=\"M%.1f,%.1fH%.1fV%.1fH%.1f\"", x1, y1, xm, y2, x2);
    if (entrant >= 0) {
        tow_strbuf_puts(b, " data-entry=\"");
        html_esc(b, rep->entries[entrant].id);
        tow_strbuf_puts(b, "\"");
    }
    tow_strbuf_puts(b, "/>");
}

void report_bracket_html(tow_strbuf *b, const tow_report *rep)
{
    const tow_bracket *br = rep->bracket;
    int R = br->rounds;
    tow_strbuf_puts(b, "<section id=\"bracket-section\"><h2>Bracket</h2>\n");
    tow_strbuf_puts(b, "<p class=\"note noprint\">Point at or click an entrant to follow its path; "
                       "click a match to watch it in the viewer below. In each box the upper "
                       "entrant is muscle 1 (left), the lower muscle 2 (right); the winner is "
                       "bold with a green arrow.</p>\n<p id=\"path-info\"></p>\n");
    if (br->entrant_count == 0) {
        tow_strbuf_puts(b, "<p>No qualified entrants.</p></section>\n");
        return;
    }
    layout L = {rep, br, NULL, NULL, HEAD_H + 8};
    int total = 0;
    L.offset = calloc((size_t)R + 2, sizeof *L.offset);
    for (int r = 1; r <= R; r++) {
        L.offset[r] = total;
        total += br->size >> r;
    }
    L.nodes = calloc((size_t)total + 1, sizeof *L.nodes);
    if (!L.offset || !L.nodes) {
        b->failed = 1;
        free(L.offset);
        free(L.nodes);
        return;
    }
    double final_center = R > 0 ? place(&L, R, 0) : HEAD_H + 8 + CHAMP_H / 2.0;
    double height = (R > 0 ? L.cursor : HEAD_H + 8 + CHAMP_H) + 6;
    const int col_w = col_w_for(R);
    double width = col_x_w(col_w, R + 1) + col_w + 4;
    tow_strbuf_printf(b, "<div class=\"bracket-wrap\"><div id=\"bracket\" data-rounds=\"%d\" "
                         "style=\"width:%.0fpx;height:%.0fpx\">\n", R, width, height);
    /* Connectors first, under the boxes. */
    tow_strbuf_printf(b, "<svg class=\"links\" width=\"%.0f\" height=\"%.0f\">", width, height);
    for (int r = 2; r <= R; r++)
        for (int k = 0; k < (br->size >> r); k++) {
            const node *n = &L.nodes[L.offset[r] + k];
            for (int j = 0; j < 2; j++) {
                const node *c = &L.nodes[L.offset[r - 1] + 2 * k + j];
                if (c->kind)
                    connector(b, rep, col_x_w(col_w, r - 1) + col_w, c->center,
                              col_x_w(col_w, r), n->center, c->entrant);
            }
        }
    if (R > 0 && br->champion >= 0)
        connector(b, rep, col_x_w(col_w, R) + col_w, final_center, col_x_w(col_w, R + 1),
                  final_center, br->champion);
    tow_strbuf_puts(b, "</svg>\n");
    for (int r = 1; r <= R + 1; r++) {
        char name[32];
        tow_strbuf_printf(b, "<div class=\"rhead\" style=\"left:%.0fpx\">%s</div>", col_x_w(col_w, r) + 2,
                          r <= R ? tow_report_round_name(r, R, name, sizeof name) : "Champion");
    }
    tow_strbuf_puts(b, "\n");
    for (int r = 1; r <= R; r++)
        for (int k = 0; k < (br->size >> r); k++) {
            const node *n = &L.nodes[L.offset[r] + k];
            if (n->kind == 2) {
                tow_strbuf_printf(b, "<div class=\"leaf\" style=\"left:%.0fpx;top:%.1fpx;"
                                     "width:%dpx\">", col_x_w(col_w, r), n->center - LEAF_H / 2.0, col_w);
                slot_html(b, rep, n->entrant, 1, 0, "<span class=\"bye\">bye</span>");
                tow_strbuf_puts(b, "</div>\n");
                continue;
            }
            if (n->kind != 1)
                continue;
            const tow_bracket_match *m = &br->matches[n->match];
            char label[64], mm[32];
            tow_report_match_label(m->round, m->index, R, label, sizeof label);
            tow_strbuf_printf(b, "<div class=\"match\" id=\"match-%d\" data-match=\"%d\" "
                                 "style=\"left:%.0fpx;top:%.1fpx;width:%dpx\" title=\"%s: ",
                              n->match, n->match, col_x_w(col_w, r), n->center - MATCH_H / 2.0, col_w,
                              label);
            html_esc(b, rep->entries[m->left].id);
            tow_strbuf_puts(b, " (left) vs ");
            html_esc(b, rep->entries[m->right].id);
            tow_strbuf_printf(b, " (right), x(1) = %s mm%s%s\">",
                              tow_report_mm(m->result.x1_m, mm, sizeof mm),
                              m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE ? ", tie-break " : "",
                              m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE
                                  ? tow_report_tiebreak_text(m, rep->entries) : "");
            slot_html(b, rep, m->left, r, m->winner == m->left, NULL);
            slot_html(b, rep, m->right, r, m->winner == m->right, NULL);
            tow_strbuf_printf(b, "<div class=\"x1\">x(1) = %s mm", mm);
            if (m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE)
                tow_strbuf_printf(b, ", tie-break: %s", tow_report_tiebreak_text(m, rep->entries));
            if (!m->result.ok)
                tow_strbuf_puts(b, ", simulation failed");
            tow_strbuf_puts(b, "</div></div>\n");
        }
    tow_strbuf_printf(b, "<div class=\"champ\" id=\"champion-box\"%s style=\"left:%.0fpx;"
                         "top:%.1fpx;width:%dpx\"><span class=\"label\">Champion</span>",
                      "", col_x_w(col_w, R + 1), final_center - CHAMP_H / 2.0, col_w - 10);
    if (br->champion >= 0) {
        tow_strbuf_puts(b, "<span data-entry=\"");
        html_esc(b, rep->entries[br->champion].id);
        tow_strbuf_puts(b, "\" data-round=\"champion\">");
        html_esc(b, rep->entries[br->champion].id);
        tow_strbuf_puts(b, "</span>");
    } else {
        tow_strbuf_puts(b, "none");
    }
    tow_strbuf_puts(b, "</div>\n</div></div>\n</section>\n");
    free(L.offset);
    free(L.nodes);
}
