/* html.c - the pieces every page of report/ shares: escaping, the head with
 * its Content Security Policy, and the tail with the data and the modules.
 *
 * Safety: every untrusted string (file and muscle names, reasons) is made
 * valid UTF-8 and HTML-escaped; the embedded data is JSON with '<', '>' and
 * '&' written as \u escapes, so no entry name can close the script element
 * or open a comment; the CSP forbids every fetch, so the page loads nothing. */
#include "page_assets.h"
#include "report_internal.h"

#include <stdlib.h>
#include <string.h>

const tow_report_asset *tow_report_asset_find(const char *name)
{
    static const tow_report_asset none = {"", (const unsigned char *)"", 0};
    for (const tow_report_asset *a = tow_report_assets; a->name; a++)
        if (!strcmp(a->name, name))
            return a;
    return &none;
}

static void add_asset(tow_strbuf *b, const char *name)
{
    const tow_report_asset *a = tow_report_asset_find(name);
    tow_strbuf_add(b, (const char *)a->data, a->size);
}

/* The one HTML escaper is util's (server/ uses it too). */
void html_esc(tow_strbuf *b, const char *s)
{
    tow_html_escape(b, s);
}

void html_head(tow_strbuf *b, const char *title)
{
    tow_strbuf_puts(b, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                       "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
                       "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n<title>");
    html_esc(b, title);
    tow_strbuf_puts(b, "</title>\n<style>\n");
    add_asset(b, "page.css");
    tow_strbuf_puts(b, "</style></head>\n<body>\n");
}

void html_tail(tow_strbuf *b, json_t *root)
{
    tow_strbuf_puts(b, "<script type=\"application/json\" id=\"tow-data\">");
    char *text = root ? json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(6) | JSON_ENSURE_ASCII)
                      : NULL;
    json_decref(root);
    if (!text)
        b->failed = 1;
    for (const char *p = text ? text : ""; *p; p++) {
        if (*p == '<')
            tow_strbuf_puts(b, "\\u003c");
        else if (*p == '>')
            tow_strbuf_puts(b, "\\u003e");
        else if (*p == '&')
            tow_strbuf_puts(b, "\\u0026");
        else
            tow_strbuf_add(b, p, 1);
    }
    free(text);
    /* One script element: the modules in dependency order. */
    tow_strbuf_puts(b, "</script>\n<script>\n");
    static const char *const modules[] = {"chart.js", "viewer.js", "entry.js", "present.js",
                                          "page.js"};
    for (size_t i = 0; i < sizeof modules / sizeof modules[0]; i++)
        add_asset(b, modules[i]);
    tow_strbuf_puts(b, "</script>\n</body></html>\n");
}

void html_viewer(tow_strbuf *b, const char *const *labels, int count)
{
    tow_strbuf_puts(b, "<section id=\"viewer\"><h2>Match viewer</h2>\n");
    if (count == 0) {
        tow_strbuf_puts(b, "<p>No match was played.</p></section>\n");
        return;
    }
    tow_strbuf_puts(b, "<select id=\"match-select\">\n");
    for (int i = 0; i < count; i++) {
        tow_strbuf_printf(b, "<option value=\"%d\">", i);
        html_esc(b, labels[i] ? labels[i] : "?");
        tow_strbuf_puts(b, "</option>\n");
    }
    tow_strbuf_puts(b, "</select>\n<p id=\"match-info\"></p>\n<div id=\"charts\" class=\"charts\">"
                       "</div>\n<div id=\"anim-wrap\"><svg id=\"anim\" width=\"720\" height=\"250\" "
                       "viewBox=\"0 0 720 250\"></svg></div>\n"
                       "<div id=\"controls\"><button id=\"play\" type=\"button\">play</button> "
                       "<input id=\"time\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" "
                       "aria-label=\"time\"> <label>zoom <select id=\"zoom\">"
                       "<option value=\"auto\">automatic</option>"
                       "<option value=\"track\">whole track</option>"
                       "<option value=\"fit\">fit this match</option>"
                       "<option value=\"10\">10x</option><option value=\"100\">100x</option>"
                       "<option value=\"1000\">1000x</option></select></label></div>\n"
                       "<p class=\"note\">The block is 0.1 m wide between supports 0.7 m apart; "
                       "the red line is its centre, the dashed line the track's centre (x = 0). "
                       "Muscles are coloured by activation, blue at 0 to red at 1, as SIMM shows "
                       "them.</p></section>\n");
}
