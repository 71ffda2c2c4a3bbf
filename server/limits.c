/* limits.c - the per-token upload rate and the deadline (server_internal.h,
 * tow_server.h).
 *
 * The rate is a token bucket: a student may upload rate_per_minute times
 * at once (a class's last minute before the deadline), then one more each
 * 60/rate seconds. It bounds what one token can make the server judge and
 * store; the connection limits and the timeouts bound everyone else.
 *
 * Client addresses: each has a share of the connections (--per-ip) and a
 * backoff after failed logins (TOW_LOGIN_*), kept in one fixed table. */
#include "server_internal.h"

#include <ctype.h>
#include <math.h>
#include <netinet/in.h>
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

/* ---- Client addresses: connections and failed logins ---- */

static int addr_key(const struct sockaddr *sa, unsigned char key[TOW_ADDR_KEY])
{
    memset(key, 0, TOW_ADDR_KEY);
    if (sa && sa->sa_family == AF_INET) {
        key[0] = 4;
        memcpy(key + 1, &((const struct sockaddr_in *)sa)->sin_addr, 4);
        return 0;
    }
    if (sa && sa->sa_family == AF_INET6) {
        const unsigned char *b = ((const struct sockaddr_in6 *)sa)->sin6_addr.s6_addr;
        static const unsigned char mapped[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xff, 0xff};
        if (!memcmp(b, mapped, 12)) {       /* ::ffff:a.b.c.d is a.b.c.d */
            key[0] = 4;
            memcpy(key + 1, b + 12, 4);
        } else {                            /* a /64 is one host's (or one network's) */
            key[0] = 6;
            memcpy(key + 1, b, 8);
        }
        return 0;
    }
    return -1;
}

/* A slot that holds nothing worth keeping. */
static int addr_idle(const tow_addr *a, double now_s)
{
    return a->conns == 0 && now_s >= a->blocked_until_s &&
           (a->fails == 0 || now_s - a->last_fail_s > TOW_LOGIN_FORGET_S);
}

tow_addr *tow_addr_find(tow_addr *table, const struct sockaddr *sa, double now_s, int create)
{
    unsigned char key[TOW_ADDR_KEY];
    if (!table || addr_key(sa, key) != 0)
        return NULL;
    unsigned h = 2166136261u;               /* FNV-1a */
    for (int i = 0; i < TOW_ADDR_KEY; i++)
        h = (h ^ key[i]) * 16777619u;
    tow_addr *reuse = NULL;
    for (int k = 0; k < TOW_ADDR_SLOTS; k++) {
        tow_addr *a = &table[(h + (unsigned)k) % TOW_ADDR_SLOTS];
        if (!memcmp(a->key, key, TOW_ADDR_KEY))
            return a;
        if (a->key[0] == 0) {               /* never used: the address is not further on */
            if (!reuse)
                reuse = a;
            break;
        }
        if (!reuse && addr_idle(a, now_s))
            reuse = a;
    }
    if (!create || !reuse)
        return NULL;
    memset(reuse, 0, sizeof *reuse);
    memcpy(reuse->key, key, TOW_ADDR_KEY);
    return reuse;
}

double tow_login_wait_s(int fails)
{
    if (fails <= TOW_LOGIN_FREE_FAILS)
        return 0.0;
    int k = fails - TOW_LOGIN_FREE_FAILS - 1;
    return k >= 6 ? TOW_LOGIN_MAX_WAIT_S : fmin(TOW_LOGIN_MAX_WAIT_S, (double)(1 << k));
}

int tow_login_allowed(const tow_addr *a, double now_s, double *retry_s)
{
    if (!a || now_s >= a->blocked_until_s)
        return 1;
    *retry_s = a->blocked_until_s - now_s;
    return 0;
}

void tow_login_failed(tow_addr *a, double now_s)
{
    if (!a)
        return;
    if (a->fails > 0 && now_s - a->last_fail_s > TOW_LOGIN_FORGET_S)
        a->fails = 0;
    if (a->fails < 1000000)
        a->fails++;
    a->last_fail_s = now_s;
    a->blocked_until_s = now_s + tow_login_wait_s(a->fails);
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
