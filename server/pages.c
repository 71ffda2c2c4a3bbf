/* pages.c - HTML from the templates in server/pages/ (server_internal.h).
 *
 * The templates are files of their own, embedded at build time (the
 * Makefile turns server/pages/ into server_pages.c), so the HTML can be read
 * and changed as HTML. A value goes in escaped ({{key}}) unless it is a
 * fragment built here from escaped parts ({{{key}}}); the names, muscle names
 * and checker messages a page shows are untrusted bytes from uploads. */
#include "server_internal.h"

#include <stdlib.h>
#include <string.h>

const tow_page_file *tow_page_find(const char *name)
{
    for (const tow_page_file *f = tow_server_page_files; f->name; f++)
        if (!strcmp(f->name, name))
            return f;
    return NULL;
}

static const tow_page_value *find_value(const tow_page_value *values, int n, const char *key,
                                        size_t len)
{
    for (int i = 0; i < n; i++)
        if (strlen(values[i].key) == len && !strncmp(values[i].key, key, len))
            return &values[i];
    return NULL;
}

static int key_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

int tow_page_render(tow_strbuf *b, const char *name, const tow_page_value *values, int n)
{
    const tow_page_file *f = tow_page_find(name);
    if (!f)
        return -1;
    /* Render into a scratch buffer first, so a bug leaves b untouched. */
    tow_strbuf out = {0};
    const char *p = (const char *)f->data, *end = p + f->size;
    while (p < end) {
        const char *open = p;
        while (open + 1 < end && !(open[0] == '{' && open[1] == '{'))
            open++;
        if (open + 1 >= end) {
            tow_strbuf_add(&out, p, (size_t)(end - p));
            break;
        }
        tow_strbuf_add(&out, p, (size_t)(open - p));
        int raw = open + 2 < end && open[2] == '{';
        const char *key = open + 2 + raw, *k = key;
        while (k < end && key_char(*k))
            k++;
        size_t close = raw ? 3 : 2;
        if (k == key || (size_t)(end - k) < close || strncmp(k, raw ? "}}}" : "}}", close)) {
            tow_strbuf_free(&out);
            return -1;          /* not a placeholder: a typo in a template */
        }
        const tow_page_value *v = find_value(values, n, key, (size_t)(k - key));
        if (!v || (raw && !v->html) || (!raw && !v->text)) {
            tow_strbuf_free(&out);
            return -1;
        }
        if (raw)
            tow_strbuf_puts(&out, v->html);
        else
            tow_html_escape(&out, v->text);
        p = k + close;
    }
    char *s = tow_strbuf_finish(&out);
    if (!s)
        return -1;
    tow_strbuf_puts(b, s);
    free(s);
    return 0;
}

char *tow_page_wrap(const char *title, const char *body_html)
{
    tow_strbuf b = {0};
    tow_page_value v[] = {{"title", title, NULL}, {"body", NULL, body_html}};
    if (tow_page_render(&b, "layout.html", v, 2) != 0) {
        tow_strbuf_free(&b);
        return NULL;
    }
    return tow_strbuf_finish(&b);
}
