/* strbuf.c - a growing string (tow_util.h). */
#include "tow_util.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void tow_strbuf_add(tow_strbuf *b, const char *s, size_t n)
{
    if (b->failed)
        return;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (b->len + n + 1 > cap) {
            if (cap > ((size_t)-1) / 2) {
                b->failed = 1;
                return;
            }
            cap *= 2;
        }
        char *p = realloc(b->data, cap);
        if (!p) {
            b->failed = 1;
            return;
        }
        b->data = p;
        b->cap = cap;
    }
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
}

void tow_strbuf_puts(tow_strbuf *b, const char *s)
{
    tow_strbuf_add(b, s, strlen(s));
}

void tow_strbuf_printf(tow_strbuf *b, const char *fmt, ...)
{
    char small[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->failed = 1;
        return;
    }
    if ((size_t)n < sizeof small) {
        tow_strbuf_add(b, small, (size_t)n);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (!big) {
        b->failed = 1;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(big, (size_t)n + 1, fmt, ap);
    va_end(ap);
    tow_strbuf_add(b, big, (size_t)n);
    free(big);
}

char *tow_strbuf_finish(tow_strbuf *b)
{
    char *text = b->data;
    int failed = b->failed;
    memset(b, 0, sizeof *b);
    if (failed) {
        free(text);
        return NULL;
    }
    if (!text) {
        text = malloc(1);
        if (text)
            text[0] = '\0';
    }
    return text;
}

void tow_strbuf_free(tow_strbuf *b)
{
    free(b->data);
    memset(b, 0, sizeof *b);
}
