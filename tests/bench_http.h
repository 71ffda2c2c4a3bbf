/* bench_http.h - what the server's load drivers (bench_serve.c,
 * bench_serve_attack.c) share: the monotonic clock, an answer kept to read
 * it, sorting latencies, reading the entry file. Header-only: each driver
 * is one program. */
#ifndef TOW_BENCH_HTTP_H
#define TOW_BENCH_HTTP_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static inline double bench_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The answer, kept to check what it says. */
typedef struct {
    char data[65536];               /* the first bytes of the answer */
    size_t len;                     /* bytes kept */
} bench_answer;

/* libcurl's write callback: keep the first bytes in a bench_answer. */
static inline size_t bench_keep(char *p, size_t size, size_t n, void *ctx)
{
    bench_answer *a = ctx;
    size_t k = size * n, room = sizeof a->data - 1 - a->len;
    memcpy(a->data + a->len, p, k < room ? k : room);
    a->len += k < room ? k : room;
    a->data[a->len] = '\0';
    return size * n;
}

/* qsort order of doubles, smallest first. */
static inline int bench_by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* A text file's first MiB, NUL-terminated (free it); NULL if unreadable. */
static inline char *bench_slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = calloc(1, 1 << 20);
    size_t n = buf ? fread(buf, 1, (1 << 20) - 1, f) : 0;
    fclose(f);
    if (buf)
        buf[n] = '\0';
    return buf;
}

#endif
