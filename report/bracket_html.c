/* bracket_html.c - the bracket of the page, laid out here so it shows
 * without scripts and reads at any size (10 to 512 entrants).
 *
 * A tidy tree on its side. Up to 63 entrants: round 1 at the left, the
 * champion at the right. From 64 entrants: two-sided, as Challonge and
 * brackets-viewer draw it; the top half of the draw runs left to right,
 * the bottom half right to left, and the halves meet at the Final in the
 * middle column with the champion under it (half the height of one side).
 * Played round-1 matches and compact bye chips (an entrant who starts in
 * round 2 takes one line, not a box with a "bye" in it) are stacked top to
 * bottom; every later match sits halfway between the two it is fed by.
 * Connectors are SVG elbows, each tagged with the entrant who travelled
 * along it, so the page can light up one entrant's path. Boxes are as wide
 * as the longest name of the field needs (up to 24 characters; longer
 * names are cut by page.js, the same way for winners and losers); the page
 * pans and zooms the bracket when it is wider or taller than the window. */
#include "report_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PAGE_W 1230        /* what the bracket may take at a 1280 px window, px */
#define COL_W_MAX 220      /* widest box when the columns share 1280 px, px */
#define NAME_CHARS_MAX 24  /* names up to this many characters get a box that holds them */
#define CHAR_W 7.2         /* a generous width of one character of a 12 px name, px */
#define SLOT_FIXED_W 65    /* seed column, arrow or "bye", padding and borders of a slot, px */
#define TWO_SIDED_MIN 64   /* entrants from which the bracket is two-sided */
#define GAP_X 18           /* room for the connectors between columns, px */
#define HEAD_H 24          /* round headings, px */
#define SLOT_H 18          /* one entrant line, px */
#define X1_H 13            /* the x(1) line of a match box, px */
#define MATCH_H (2 * SLOT_H + X1_H + 3) /* a match box with its borders, px */
#define LEAF_H (SLOT_H + 2)             /* a bye chip, px */
#define V_GAP 8            /* between boxes of round 1, px */
#define CHAMP_H 40         /* the champion box, px */
#define CHAMP_GAP 28       /* two-sided: from the Final's box down to the champion's, px */

typedef struct {
    int kind;              /* 0 none, 1 a played match, 2 a bye chip (round 1 only) */
    double center;         /* vertical centre, px */
    int col;               /* 0-based column the box is drawn in */
    int match;             /* index into bracket->matches (kind 1) */
    int entrant;           /* who leaves this node: winner (1), the entrant (2) */
} node;

typedef struct {
    const tow_report *rep;
    const tow_bracket *br;
    node *nodes;           /* per round r (1-based) and pair k: nodes[offset[r] + k] */
    int *offset;
    int two_sided;         /* 1: the halves meet at the Final in the middle column */
    double cursor[2];      /* next free y in round 1, per side (0: left, 1: right), px */
} layout;

/* Column of round r (1-based), pair k: one-sided round r is column r - 1;
 * two-sided the top half of the draw is columns 0 .. R-2, the Final column
 * R-1, the bottom half columns R .. 2R-2 (round 1 at the far right). */
static int column_of(const layout *L, int r, int k)
{
    int R = L->br->rounds;
    if (!L->two_sided)
        return r - 1;
    if (r == R)
        return R - 1;
    return k < (L->br->size >> r) / 2 ? r - 1 : 2 * (R - 1) - (r - 1);
}

static int side_of(const layout *L, int r, int k)
{
    return L->two_sided && column_of(L, r, k) > L->br->rounds - 1;
}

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
    n->col = column_of(L, r, k);
    if (r == 1) {
        double *cursor = &L->cursor[side_of(L, r, k)];
        if (a >= 0 && c >= 0) {
            n->kind = 1;
            n->match = find_match(L->br, 1, a, c);
            n->entrant = n->match >= 0 ? L->br->matches[n->match].winner : -1;
            n->center = *cursor + MATCH_H / 2.0;
            *cursor += MATCH_H + V_GAP;
        } else {
            n->kind = 2;
            n->entrant = a >= 0 ? a : c;
            n->center = *cursor + LEAF_H / 2.0;
            *cursor += LEAF_H + V_GAP;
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

/* Characters of a UTF-8 name (continuation bytes not counted). */
static int name_chars(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += ((unsigned char)*s & 0xC0) != 0x80;
    return n;
}

/* Box width: wide enough for the longest name of the field (up to
 * NAME_CHARS_MAX characters); a one-sided bracket of few rounds may be
 * wider still, sharing a 1280 px window (up to COL_W_MAX). */
static int col_w_for(const tow_report *rep, int columns)
{
    int longest = 0;
    for (int i = 0; i < rep->entry_count; i++) {
        int n = name_chars(rep->entries[i].id);
        longest = n > longest ? n : longest;
    }
    longest = longest > NAME_CHARS_MAX ? NAME_CHARS_MAX : longest;
    int need = (int)ceil(longest * CHAR_W) + SLOT_FIXED_W;
    int share = (PAGE_W - (columns - 1) * GAP_X) / columns;
    share = share > COL_W_MAX ? COL_W_MAX : share;
    return need > share ? need : share;
}

static double col_x_w(int col_w, int col) { return col * (col_w + GAP_X); } /* left of a column */

/* One entrant's line; the winner's arrow or the word "bye" sits in a
 * room every slot keeps (page.css), so a name has the same width in every
 * box and is cut the same way everywhere. */
static void slot_html(tow_strbuf *b, const tow_report *rep, int e, int round, int win, int bye)
{
    const tow_bracket_entry *en = &rep->entries[e];
    tow_strbuf_printf(b, "<div class=\"slot%s%s\" data-entry=\"", win ? " win" : "",
                      bye ? " bye" : "");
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
    tow_strbuf_puts(b, "</span></div>");
}

/* An elbow from a box's side at (x1, y1) to the next box's side at (x2, y2),
 * turning halfway across the gap (x2 < x1: the right half of a two-sided
 * bracket, drawn right to left). */
static void connector(tow_strbuf *b, const tow_report *rep, double x1, double y1, double x2,
                      double y2, int entrant)
{
    double xm = x1 + (x2 > x1 ? GAP_X : -GAP_X) / 2.0;
    tow_strbuf_printf(b, "<path d=\"M%.1f,%.1fH%.1fV%.1fH%.1f\"", x1, y1, xm, y2, x2);
    if (entrant >= 0) {
        tow_strbuf_puts(b, " data-entry=\"");
        html_esc(b, rep->entries[entrant].id);
        tow_strbuf_puts(b, "\"");
    }
    tow_strbuf_puts(b, "/>");
}

/* The tools over the bracket: find an entrant, zoom and pan (page.js). */
static void tools_html(tow_strbuf *b, const tow_report *rep)
{
    tow_strbuf_puts(b, "<div class=\"bracket-tools noprint\"><label>Find an entrant "
                       "<input id=\"find-entrant\" type=\"search\" list=\"entrant-names\" "
                       "autocomplete=\"off\" placeholder=\"name\"></label>"
                       "<datalist id=\"entrant-names\">");
    for (int i = 0; i < rep->entry_count; i++) {
        tow_strbuf_puts(b, "<option value=\"");
        html_esc(b, rep->entries[i].id);
        tow_strbuf_puts(b, "\">");
    }
    tow_strbuf_puts(b, "</datalist> <span id=\"find-info\"></span>"
                       "<span class=\"zoom-tools\">zoom <button type=\"button\" id=\"bz-out\" "
                       "title=\"zoom out (-)\">&minus;</button><span id=\"bz-level\">100%</span>"
                       "<button type=\"button\" id=\"bz-in\" title=\"zoom in (+)\">+</button> "
                       "<button type=\"button\" id=\"bz-fit\" title=\"the whole bracket (0)\">"
                       "whole bracket</button> <button type=\"button\" id=\"bz-one\" "
                       "title=\"full size (1)\">full size</button> <button type=\"button\" "
                       "id=\"bz-final\" title=\"the Final and the champion\">Final</button>"
                       "</span></div>\n");
}

void report_bracket_html(tow_strbuf *b, const tow_report *rep)
{
    const tow_bracket *br = rep->bracket;
    int R = br->rounds;
    tow_strbuf_puts(b, "<section id=\"bracket-section\"><h2>Bracket</h2>\n");
    tow_strbuf_puts(b, "<p class=\"note noprint\">Point at or click an entrant to follow its path, "
                       "or type a name in the box; click a match to watch it in the viewer below. "
                       "Drag to pan, Ctrl + wheel or the buttons to zoom (keys + - 0 1 and the "
                       "arrows when the bracket has the focus). In each box the upper entrant is "
                       "muscle 1 (left), the lower muscle 2 (right); the winner is shaded green "
                       "with an arrow.");
    if (br->entrant_count >= TWO_SIDED_MIN)
        tow_strbuf_puts(b, " Two-sided: the top half of the draw plays left to right, the bottom "
                           "half right to left, and they meet in the Final in the middle.");
    tow_strbuf_puts(b, "</p>\n<p id=\"path-info\"></p>\n");
    if (br->entrant_count == 0) {
        tow_strbuf_puts(b, "<p>No qualified entrants.</p></section>\n");
        return;
    }
    layout L = {rep, br, NULL, NULL, R >= 2 && br->entrant_count >= TWO_SIDED_MIN,
                {HEAD_H + 8, HEAD_H + 8}};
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
    double bottom = L.cursor[0] > L.cursor[1] ? L.cursor[0] : L.cursor[1];
    /* One-sided: the champion right of the Final; two-sided: under it. */
    int columns = L.two_sided ? 2 * R - 1 : R + 1;
    int champ_col = L.two_sided ? R - 1 : R;
    double champ_top = L.two_sided ? final_center + MATCH_H / 2.0 + CHAMP_GAP
                                   : final_center - CHAMP_H / 2.0;
    double height = (R > 0 ? bottom : HEAD_H + 8 + CHAMP_H) + 6;
    if (champ_top + CHAMP_H + 6 > height)
        height = champ_top + CHAMP_H + 6;
    const int col_w = col_w_for(rep, columns);
    double width = col_x_w(col_w, columns - 1) + col_w + 4;
    tools_html(b, rep);
    tow_strbuf_printf(b, "<div class=\"bracket-wrap\" id=\"bracket-wrap\" tabindex=\"0\" "
                         "aria-label=\"bracket: arrows pan, + and - zoom\"><div id=\"bracket-sizer\">"
                         "<div id=\"bracket\" data-rounds=\"%d\" data-two-sided=\"%d\" "
                         "style=\"width:%.0fpx;height:%.0fpx\">\n", R, L.two_sided, width, height);
    /* Connectors first, under the boxes. */
    tow_strbuf_printf(b, "<svg class=\"links\" width=\"%.0f\" height=\"%.0f\">", width, height);
    for (int r = 2; r <= R; r++)
        for (int k = 0; k < (br->size >> r); k++) {
            const node *n = &L.nodes[L.offset[r] + k];
            for (int j = 0; j < 2; j++) {
                const node *c = &L.nodes[L.offset[r - 1] + 2 * k + j];
                if (!c->kind)
                    continue;
                if (c->col < n->col)
                    connector(b, rep, col_x_w(col_w, c->col) + col_w, c->center,
                              col_x_w(col_w, n->col), n->center, c->entrant);
                else
                    connector(b, rep, col_x_w(col_w, c->col), c->center,
                              col_x_w(col_w, n->col) + col_w, n->center, c->entrant);
            }
        }
    if (R > 0 && br->champion >= 0) {
        if (L.two_sided) {
            double xc = col_x_w(col_w, champ_col) + col_w / 2.0;
            tow_strbuf_printf(b, "<path d=\"M%.1f,%.1fV%.1f\" data-entry=\"", xc,
                              final_center + MATCH_H / 2.0, champ_top);
            html_esc(b, rep->entries[br->champion].id);
            tow_strbuf_puts(b, "\"/>");
        } else {
            connector(b, rep, col_x_w(col_w, R - 1) + col_w, final_center,
                      col_x_w(col_w, champ_col), final_center, br->champion);
        }
    }
    tow_strbuf_puts(b, "</svg>\n");
    for (int c = 0; c < columns; c++) {
        char name[32];
        int r = !L.two_sided ? c + 1 : c <= R - 1 ? c + 1 : 2 * (R - 1) - c + 1;
        tow_strbuf_printf(b, "<div class=\"rhead\" style=\"left:%.0fpx;width:%dpx\">%s</div>",
                          col_x_w(col_w, c) + 2, col_w - 4,
                          r <= R ? tow_report_round_name(r, R, name, sizeof name) : "Champion");
    }
    tow_strbuf_puts(b, "\n");
    for (int r = 1; r <= R; r++)
        for (int k = 0; k < (br->size >> r); k++) {
            const node *n = &L.nodes[L.offset[r] + k];
            if (n->kind == 2) {
                tow_strbuf_printf(b, "<div class=\"leaf\" style=\"left:%.0fpx;top:%.1fpx;"
                                     "width:%dpx\">", col_x_w(col_w, n->col), n->center - LEAF_H / 2.0,
                                  col_w);
                slot_html(b, rep, n->entrant, 1, 0, 1);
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
                              n->match, n->match, col_x_w(col_w, n->col), n->center - MATCH_H / 2.0,
                              col_w, label);
            html_esc(b, rep->entries[m->left].id);
            tow_strbuf_puts(b, " (left) vs ");
            html_esc(b, rep->entries[m->right].id);
            tow_strbuf_printf(b, " (right), x(1) = %s mm%s%s\">",
                              tow_report_mm(m->result.x1_m, mm, sizeof mm),
                              m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE ? ", tie-break " : "",
                              m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE
                                  ? tow_report_tiebreak_text(m, rep->entries) : "");
            slot_html(b, rep, m->left, r, m->winner == m->left, 0);
            slot_html(b, rep, m->right, r, m->winner == m->right, 0);
            tow_strbuf_printf(b, "<div class=\"x1\">x(1) = %s mm", mm);
            if (m->result.tiebreak != TOW_MATCH_TIEBREAK_NONE)
                tow_strbuf_printf(b, ", tie-break: %s", tow_report_tiebreak_text(m, rep->entries));
            if (!m->result.ok)
                tow_strbuf_puts(b, ", simulation failed");
            tow_strbuf_puts(b, "</div></div>\n");
        }
    tow_strbuf_printf(b, "<div class=\"champ\" id=\"champion-box\" style=\"left:%.0fpx;"
                         "top:%.1fpx;width:%dpx\"><span class=\"label\">Champion</span>",
                      col_x_w(col_w, champ_col), champ_top,
                      L.two_sided ? col_w : col_w - 10);
    if (br->champion >= 0) {
        tow_strbuf_puts(b, "<span data-entry=\"");
        html_esc(b, rep->entries[br->champion].id);
        tow_strbuf_puts(b, "\" data-round=\"champion\">");
        html_esc(b, rep->entries[br->champion].id);
        tow_strbuf_puts(b, "</span>");
    } else {
        tow_strbuf_puts(b, "none");
    }
    tow_strbuf_puts(b, "</div>\n</div></div></div>\n</section>\n");
    free(L.offset);
    free(L.nodes);
}
