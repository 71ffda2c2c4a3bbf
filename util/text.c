/* text.c - bytes made safe to show, numbers written exactly (tow_util.h). */
#include "tow_util.h"

#include <math.h>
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

char *tow_utf8_clean(const char *s)
{
    tow_strbuf b = {0};
    const unsigned char *p = (const unsigned char *)(s ? s : "");
    while (*p) {
        int n = utf8_seq(p);
        if (n == 0) {
            tow_strbuf_puts(&b, "\xef\xbf\xbd");    /* U+FFFD replacement character */
            p++;
        } else if (n == 1 && (*p < 0x20 || *p == 0x7f)) {
            tow_strbuf_puts(&b, "?");               /* no terminal escapes, tabs or newlines */
            p++;
        } else {
            tow_strbuf_add(&b, (const char *)p, (size_t)n);
            p += n;
        }
    }
    return tow_strbuf_finish(&b);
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
