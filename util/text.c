/* text.c - bytes made safe to show, numbers written exactly (tow_util.h).
 *
 * The one cleaner: every name, message or file text that reaches a
 * terminal, a log, a text file, JSON or HTML goes through tow_strbuf_clean,
 * so no byte a user wrote can move the cursor, clear a screen, set a
 * window title or reorder what the reader sees. */
#include "tow_util.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Length of the valid UTF-8 sequence at s (1..4), or 0 if invalid
 * (overlong forms, surrogates and code points past U+10FFFF included). */
static int utf8_seq(const unsigned char *s)
{
    unsigned c = s[0];
    if (c < 0x80)
        return 1;
    int n;
    unsigned min;
    if (c >= 0xc2 && c <= 0xdf) { n = 2; min = 0x80; }
    else if (c >= 0xe0 && c <= 0xef) { n = 3; min = 0x800; }
    else if (c >= 0xf0 && c <= 0xf4) { n = 4; min = 0x10000; }
    else return 0;
    unsigned cp = c & (0x3f >> (n - 1));
    for (int i = 1; i < n; i++) {
        if ((s[i] & 0xc0) != 0x80)
            return 0;
        cp = (cp << 6) | (s[i] & 0x3f);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
        return 0;
    return n;
}

/* The code point of the valid sequence of n bytes at s. */
static unsigned utf8_cp(const unsigned char *s, int n)
{
    if (n == 1)
        return s[0];
    unsigned cp = s[0] & (0x3f >> (n - 1));
    for (int i = 1; i < n; i++)
        cp = (cp << 6) | (s[i] & 0x3f);
    return cp;
}

/* Is cp a control a terminal or a renderer acts on: C0, DEL, C1 (an 8-bit
 * CSI U+009B starts an escape sequence on many terminals), or a bidi
 * control that reorders what follows it (U+202E shows "gnp.exe" as
 * "exe.png")? '\n', '\t' and the '\r' of "\r\n" (a Windows line end,
 * which moves no cursor anywhere) count as controls only when keep_lines
 * is 0. */
static int is_control(const unsigned char *p, unsigned cp, int keep_lines)
{
    if (keep_lines && (cp == '\n' || cp == '\t' || (cp == '\r' && p[1] == '\n')))
        return 0;
    return cp < 0x20 || (cp >= 0x7f && cp <= 0x9f) || cp == 0x200e || cp == 0x200f ||
           (cp >= 0x202a && cp <= 0x202e) || (cp >= 0x2066 && cp <= 0x2069);
}

int tow_text_has_control(const char *s, size_t n)
{
    const unsigned char *p = (const unsigned char *)s, *end = p + n;
    while (p < end && *p) {
        int k = utf8_seq(p);
        if (k == 0 || p + k > end) {
            if (*p >= 0x80 && *p <= 0x9f)
                return 1;       /* a raw C1 byte (an 8-bit terminal's CSI is 0x9B) */
            p++;
        } else if (is_control(p, utf8_cp(p, k), 0)) {
            return 1;
        } else {
            p += k;
        }
    }
    return 0;
}

void tow_strbuf_clean(tow_strbuf *b, const char *s, int keep_lines)
{
    const unsigned char *p = (const unsigned char *)(s ? s : "");
    while (*p) {
        int n = utf8_seq(p);
        if (n == 0) {
            /* invalid, raw C1 bytes 0x80-0x9F included */
            tow_strbuf_puts(b, "\xef\xbf\xbd");    /* U+FFFD replacement character */
            p++;
        } else if (is_control(p, utf8_cp(p, n), keep_lines)) {
            tow_strbuf_puts(b, "?");                /* shown, not acted on */
            p += n;
        } else {
            tow_strbuf_add(b, (const char *)p, (size_t)n);
            p += n;
        }
    }
}

char *tow_utf8_clean(const char *s)
{
    tow_strbuf b = {0};
    tow_strbuf_clean(&b, s, 0);
    return tow_strbuf_finish(&b);
}

char *tow_utf8_clean_lines(const char *s)
{
    tow_strbuf b = {0};
    tow_strbuf_clean(&b, s, 1);
    return tow_strbuf_finish(&b);
}

void tow_html_escape(tow_strbuf *b, const char *s)
{
    /* Newlines and tabs are harmless in HTML text and keep a file's lines
     * (the lab report's appendix); every other control goes. */
    char *clean = tow_utf8_clean_lines(s);
    if (!clean) {
        b->failed = 1;          /* out of memory: the whole page fails */
        return;
    }
    for (const char *p = clean; *p; p++) {
        switch (*p) {
        case '&': tow_strbuf_puts(b, "&amp;"); break;
        case '<': tow_strbuf_puts(b, "&lt;"); break;
        case '>': tow_strbuf_puts(b, "&gt;"); break;
        case '"': tow_strbuf_puts(b, "&quot;"); break;
        case '\'': tow_strbuf_puts(b, "&#39;"); break;
        default: tow_strbuf_add(b, p, 1); break;
        }
    }
    free(clean);
}

void tow_print_line(FILE *out, const char *fmt, ...)
{
    tow_strbuf line = {0};
    va_list ap;
    va_start(ap, fmt);
    char small[1024];
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    if ((size_t)n < sizeof small) {
        tow_strbuf_clean(&line, small, 0);
    } else {
        char *big = malloc((size_t)n + 1);
        if (big) {
            va_start(ap, fmt);
            vsnprintf(big, (size_t)n + 1, fmt, ap);
            va_end(ap);
        }
        tow_strbuf_clean(&line, big ? big : "(out of memory)", 0);
        free(big);
    }
    char *text = tow_strbuf_finish(&line);
    /* one write per line: lines of other threads on the same stream (a
     * server's log) never cut into it */
    fprintf(out, "%s\n", text ? text : "(out of memory)");
    free(text);
}

char *tow_format_exact(char *buf, size_t size, double v)
{
    if (isnan(v)) {
        snprintf(buf, size, "nan");
        return buf;
    }
    if (isinf(v)) {
        snprintf(buf, size, v < 0 ? "-inf" : "inf");
        return buf;
    }
    if (v == 0.0)
        v = 0.0;        /* -0 is printed as 0 */
    int digits = 1;
    for (; digits < 17; digits++) {
        snprintf(buf, size, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            break;
    }
    /* %g switches to an exponent when the integer part has more digits than
     * the precision: 360 is "360", not "3.6e+02". */
    double mag = fabs(v);
    int int_digits = mag >= 1.0 ? (int)floor(log10(mag)) + 1 : 0;
    if (int_digits > digits && int_digits <= 17)
        digits = int_digits;
    snprintf(buf, size, "%.*g", digits, v);
    return buf;
}

void tow_format_pair(char *sa, char *sb, size_t size, double a, double b, int min_digits)
{
    if (a == 0.0) a = 0.0;
    if (b == 0.0) b = 0.0;
    for (int digits = min_digits; digits <= 17; digits++) {
        snprintf(sa, size, "%.*g", digits, a);
        snprintf(sb, size, "%.*g", digits, b);
        if (a == b || strcmp(sa, sb))
            return;
    }
}
