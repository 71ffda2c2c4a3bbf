/* notes.c - the student's own text for `tow report --notes NOTES.md`: the
 * Markdown split into the lab report's sections, and a section shown in
 * the HTML draft.
 *
 * Headings map to sections by their words, numbering and case aside
 * ("# 1. Introduction", "## Methods", "# Results and analysis",
 * "# Discussion" or "# Conclusion"); any other heading is kept, with its
 * text, in the section it follows (text before the first heading is the
 * Introduction's). The HTML draft shows paragraphs, lists, headings and
 * **bold**, *italic* and `code`; every character goes through util's one
 * escaper, so a student's "<" is text, never markup. The Markdown and
 * DOCX drafts keep the text as written (pandoc reads it, raw HTML off). */
#include "report_internal.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

static const char *const section_words[TOW_NOTES_SECTIONS] = {"introduction", "method",
                                                              "result", "discussion"};

/* A heading line's level (1 to 6) and its text, or 0. */
static int heading(const char *line, size_t len, const char **text, size_t *text_len)
{
    size_t k = 0;
    while (k < len && line[k] == '#')
        k++;
    size_t level = k;
    if (k == 0 || k > 6 || k >= len || line[k] != ' ')
        return 0;
    while (k < len && line[k] == ' ')
        k++;
    *text = line + k;
    *text_len = len - k;
    while (*text_len && ((*text)[*text_len - 1] == ' ' || (*text)[*text_len - 1] == '#'))
        (*text_len)--;
    return (int)level;
}

/* The section a heading names (its first word past any numbering), or -1. */
static int section_of(const char *text, size_t len)
{
    size_t k = 0;
    while (k < len && (isdigit((unsigned char)text[k]) || text[k] == '.' || text[k] == ' ' ||
                       text[k] == ')'))
        k++;
    char word[32];
    size_t n = 0;
    while (k < len && n + 1 < sizeof word && isalpha((unsigned char)text[k]))
        word[n++] = (char)tolower((unsigned char)text[k++]);
    word[n] = '\0';
    for (int s = 0; s < TOW_NOTES_SECTIONS; s++)
        if (n >= 6 && !strncmp(word, section_words[s], strlen(section_words[s])))
            return s;
    if (!strcmp(word, "conclusion") || !strcmp(word, "conclusions"))
        return 3;
    return -1;
}

int tow_report_notes_read(const char *path, tow_report_notes *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    char *text, err[256];
    long len;
    if (tow_read_file(path, TOW_NOTES_MAX_BYTES, &text, &len, err, sizeof err) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot read the notes: %s (give a "
                     "Markdown file with # Introduction, # Methods, # Results, # Discussion)",
                     err);
        return -1;
    }
    out->path = path;
    tow_strbuf buf[TOW_NOTES_SECTIONS];
    memset(buf, 0, sizeof buf);
    int cur = 0, lineno = 0;
    for (const char *p = text; p < text + len;) {
        const char *eol = memchr(p, '\n', (size_t)(text + len - p));
        size_t n = eol ? (size_t)(eol - p) : (size_t)(text + len - p);
        size_t keep = n && p[n - 1] == '\r' ? n - 1 : n;
        lineno++;
        const char *h;
        size_t hl;
        int level = heading(p, keep, &h, &hl);
        int s = level && level <= 2 ? section_of(h, hl) : -1;
        if (s >= 0) {
            cur = s;
            out->line[s] = lineno;
        } else {
            tow_strbuf_add(&buf[cur], p, keep);
            tow_strbuf_puts(&buf[cur], "\n");
            if (level && level <= 2)
                out->kept_headings++;
        }
        p += n + (eol ? 1 : 0);
    }
    free(text);
    int bad = 0;
    for (int s = 0; s < TOW_NOTES_SECTIONS; s++) {
        out->section[s] = tow_strbuf_finish(&buf[s]);
        bad |= !out->section[s];
        /* Nothing but blank lines: no text for this section. */
        if (out->section[s] && strspn(out->section[s], " \t\r\n") == strlen(out->section[s])) {
            free(out->section[s]);
            out->section[s] = NULL;
        }
    }
    if (bad) {
        tow_report_notes_free(out);
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "out of memory reading the notes");
        return -1;
    }
    return 0;
}

void tow_report_notes_free(tow_report_notes *n)
{
    for (int s = 0; s < TOW_NOTES_SECTIONS; s++)
        free(n->section[s]);
    memset(n, 0, sizeof *n);
}

int tow_report_notes_words(const tow_report_notes *n)
{
    int words = 0;
    for (int s = 0; n && s < TOW_NOTES_SECTIONS; s++)
        for (const char *p = n->section[s]; p && *p;) {
            while (*p && isspace((unsigned char)*p))
                p++;
            if (*p)
                words++;
            while (*p && !isspace((unsigned char)*p))
                p++;
        }
    return words;
}

/* ---- The HTML draft's rendering of a section ---- */

/* One line's inline text: **bold**, *italic*, `code`, the rest escaped. */
static void inline_html(tow_strbuf *b, const char *s, size_t n)
{
    char *text = malloc(n + 1);
    if (!text) {
        b->failed = 1;
        return;
    }
    memcpy(text, s, n);
    text[n] = '\0';
    int bold = 0, em = 0, code = 0;
    size_t start = 0;
    for (size_t i = 0; i <= n; i++) {
        const char *tag = NULL;
        size_t skip = 0;
        if (i < n && text[i] == '`') {
            tag = code ? "</code>" : "<code>";
            code = !code;
            skip = 1;
        } else if (i + 1 < n && !code && text[i] == '*' && text[i + 1] == '*' &&
                   (bold || strstr(text + i + 2, "**"))) {
            tag = bold ? "</b>" : "<b>";
            bold = !bold;
            skip = 2;
        } else if (i < n && !code && text[i] == '*' && (em || strchr(text + i + 1, '*'))) {
            tag = em ? "</i>" : "<i>";
            em = !em;
            skip = 1;
        } else if (i < n) {
            continue;
        }
        char save = text[i];
        text[i] = '\0';
        html_esc(b, text + start);
        text[i] = save;
        if (tag)
            tow_strbuf_puts(b, tag);
        start = i + skip;
        i += skip ? skip - 1 : 0;
    }
    tow_strbuf_puts(b, code ? "</code>" : "");
    tow_strbuf_puts(b, em ? "</i>" : "");
    tow_strbuf_puts(b, bold ? "</b>" : "");
    free(text);
}

/* A list item's text, or NULL: "- a", "* a", "+ a", "1. a". */
static const char *list_item(const char *p, size_t n, int *ordered)
{
    size_t k = 0;
    while (k < n && p[k] == ' ')
        k++;
    if (k + 1 < n && strchr("-*+", p[k]) && p[k + 1] == ' ') {
        *ordered = 0;
        return p + k + 2;
    }
    size_t d = k;
    while (d < n && isdigit((unsigned char)p[d]))
        d++;
    if (d > k && d + 1 < n && (p[d] == '.' || p[d] == ')') && p[d + 1] == ' ') {
        *ordered = 1;
        return p + d + 2;
    }
    return NULL;
}

void report_notes_html(tow_strbuf *b, const char *md)
{
    tow_strbuf_puts(b, "<div class=\"notes\">\n");
    int in_p = 0, in_list = 0;  /* in_list: 1 ul, 2 ol */
    for (const char *p = md; p && *p;) {
        const char *eol = strchr(p, '\n');
        size_t n = eol ? (size_t)(eol - p) : strlen(p);
        size_t keep = n && p[n - 1] == '\r' ? n - 1 : n;
        int blank = strspn(p, " \t\r") >= keep;
        const char *h;
        size_t hl;
        int level = blank ? 0 : heading(p, keep, &h, &hl), ordered = 0;
        const char *item = blank || level ? NULL : list_item(p, keep, &ordered);
        if (in_p && (blank || level || item)) {
            tow_strbuf_puts(b, "</p>\n");
            in_p = 0;
        }
        if (in_list && (blank || level || (!item && !in_p))) {
            tow_strbuf_puts(b, in_list == 2 ? "</ol>\n" : "</ul>\n");
            in_list = 0;
        }
        if (level) {
            int shown = level < 3 ? 3 : level > 6 ? 6 : level;
            tow_strbuf_printf(b, "<h%d>", shown);
            inline_html(b, h, hl);
            tow_strbuf_printf(b, "</h%d>\n", shown);
        } else if (item) {
            if (!in_list) {
                tow_strbuf_puts(b, ordered ? "<ol>\n" : "<ul>\n");
                in_list = ordered ? 2 : 1;
            }
            tow_strbuf_puts(b, "<li>");
            inline_html(b, item, keep - (size_t)(item - p));
            tow_strbuf_puts(b, "</li>\n");
        } else if (!blank) {
            tow_strbuf_puts(b, in_p ? "\n" : "<p>");
            in_p = 1;
            inline_html(b, p, keep);
        }
        p += n + (eol ? 1 : 0);
    }
    tow_strbuf_puts(b, in_p ? "</p>\n" : "");
    tow_strbuf_puts(b, in_list == 2 ? "</ol>\n" : in_list ? "</ul>\n" : "");
    tow_strbuf_puts(b, "</div>\n");
}
