/* limits.c - the per-token upload rate and the deadline (server_internal.h,
 * tow_server.h).
 *
 * The rate is a token bucket: a student may upload rate_per_minute times
 * at once (a class's last minute before the deadline), then one more each
 * 60/rate seconds. It bounds what one token can make the server judge and
 * store; the connection limit and the timeouts bound everyone else. */
#include "server_internal.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double tow_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int tow_rate_take(double *tokens, double *updated_s, int per_minute, double now_s,
                  double *retry_s)
{
    double cap = per_minute > 0 ? per_minute : 1;
    double per_s = cap / 60.0;
    if (*updated_s <= 0.0) {
        *tokens = cap;          /* a student's first upload finds a full bucket */
        *updated_s = now_s;
    }
    if (now_s > *updated_s) {
        *tokens += (now_s - *updated_s) * per_s;
        if (*tokens > cap)
            *tokens = cap;
        *updated_s = now_s;
    }
    if (*tokens >= 1.0) {
        *tokens -= 1.0;
        return 1;
    }
    *retry_s = (1.0 - *tokens) / per_s;
    return 0;
}

/* ---- The deadline ---- */

/* n digits at *p as a number; advances *p. -1 when they are not digits. */
static int digits(const char **p, int n)
{
    int v = 0;
    for (int i = 0; i < n; i++) {
        if (!isdigit((unsigned char)(*p)[i]))
            return -1;
        v = 10 * v + ((*p)[i] - '0');
    }
    *p += n;
    return v;
}

int tow_deadline_parse(const char *text, time_t *out, char *err, size_t err_size)
{
    static const char *example = "write it as 2025-05-01T17:00:00Z (UTC), "
                                 "2025-05-01T17:00+02:00, or 2025-05-01T17:00 (local time)";
    const char *p = text;
    int y = digits(&p, 4), mo = -1, d = -1, h = -1, mi = -1, s = 0;
    if (y >= 0 && *p == '-' && (p++, (mo = digits(&p, 2)) >= 0) && *p == '-' &&
        (p++, (d = digits(&p, 2)) >= 0) && (*p == 'T' || *p == 't' || *p == ' ') &&
        (p++, (h = digits(&p, 2)) >= 0) && *p == ':' && (p++, (mi = digits(&p, 2)) >= 0)) {
        if (*p == ':') {
            p++;
            s = digits(&p, 2);
            if (s >= 0 && *p == '.')        /* fractions of a second: ignored */
                for (p++; isdigit((unsigned char)*p); p++)
                    ;
        }
    } else {
        snprintf(err, err_size, "'%s' is not an ISO-8601 date and time; %s", text, example);
        return -1;
    }
    int local = 0;
    long offset_s = 0;
    if (*p == 'Z' || *p == 'z') {
        p++;
    } else if (*p == '+' || *p == '-') {
        int sign = *p == '-' ? -1 : 1;
        p++;
        int oh = digits(&p, 2), om = 0;
        if (oh >= 0 && *p == ':')
            p++;
        if (oh >= 0 && isdigit((unsigned char)*p))
            om = digits(&p, 2);
        if (oh < 0 || om < 0 || oh > 23 || om > 59) {
            snprintf(err, err_size, "'%s': the time zone offset is not +HH:MM; %s", text, example);
            return -1;
        }
        offset_s = sign * (oh * 3600L + om * 60L);
    } else if (*p == '\0') {
        local = 1;
    }
    if (*p != '\0' || s < 0) {
        snprintf(err, err_size, "'%s' is not an ISO-8601 date and time; %s", text, example);
        return -1;
    }
    if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || s > 60) {
        snprintf(err, err_size, "'%s' is not a real date and time; %s", text, example);
        return -1;
    }
    struct tm tm;
    memset(&tm, 0, sizeof tm);
    tm.tm_year = y - 1900;
    tm.tm_mon = mo - 1;
    tm.tm_mday = d;
    tm.tm_hour = h;
    tm.tm_min = mi;
    tm.tm_sec = s;
    tm.tm_isdst = -1;
    time_t t = local ? mktime(&tm) : timegm(&tm);
    /* mktime and timegm roll 31 April over into 1 May: refuse instead. */
    if (t == (time_t)-1 || tm.tm_mday != d || tm.tm_mon != mo - 1) {
        snprintf(err, err_size, "'%s' is not a real date and time; %s", text, example);
        return -1;
    }
    *out = t - (time_t)offset_s;
    return 0;
}

void tow_deadline_format(time_t t, char *buf, size_t size)
{
    struct tm tm;
    if (!gmtime_r(&t, &tm) || strftime(buf, size, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
        snprintf(buf, size, "@%lld", (long long)t);
}
