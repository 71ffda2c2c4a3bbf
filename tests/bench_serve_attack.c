/* bench_serve_attack.c - one hostile client beside a legitimate one
 * (issue 25): while an attacker holds connections to `tow serve`, a student
 * uploads distinct legal versions one after another, each on a fresh
 * connection (as a browser at the deadline does), and we count how many
 * succeed and how long they take. Prints `name: value` figures for
 * `make bench` (scripts/bench starts the server).
 *
 * usage: bench_serve_attack URL ROSTER ENTRY.msl MODE SECONDS [CONNS]
 *   URL      the server: http://127.0.0.1:PORT only (loopback, never a network)
 *   ROSTER   its roster; the first student uploads
 *   MODE     none       no attacker (the baseline)
 *            silent     CONNS connections that never send a byte, each reopened as
 *                       soon as the server closes it (default 256)
 *            slowloris  CONNS connections sending one header byte every 5 s, each
 *                       reopened when closed (default 300)
 *   SECONDS  how long the student uploads (at most 60); the attacker starts 2 s
 *            before and stops with it
 *
 * The attacker's connections come from 127.0.0.2 (all of 127/8 is this
 * machine), the student's from 127.0.0.1: two addresses, as on a network.
 * Bounded: at most 1000 attacking connections and 1000 reopens a second
 * (the machine is shared), and the whole run stops after SECONDS + 2 s. */
#define _GNU_SOURCE
#include <arpa/inet.h>
#include <curl/curl.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#include "bench_http.h"
#include <unistd.h>

#define MAX_CONNS 1000
#define MAX_REOPENS_PER_S 1000
#define DRIBBLE_S 5.0               /* slowloris: a byte this often */
#define WARMUP_S 2.0                /* the attack starts this long before the student */

/* ---- The attacker ---- */

typedef struct {
    int port;                       /* the server's */
    int slowloris;                  /* 0: silent */
    int conns;                      /* connections to hold */
    atomic_int stop;                /* set by main */
    long opened, closed_by_server;  /* counts */
    long answered_503;              /* connections answered 503 */
    double held_sum;                /* open connections, summed over samples */
    long held_samples;
} attack;

typedef struct {
    int fd;                         /* -1: closed */
    double next_byte_s;             /* slowloris: when to send the next byte */
    int sent_line;                  /* slowloris: the request line was sent */
} slot;

static int open_one(int port)
{
    int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0)
        return -1;
    struct sockaddr_in src = {.sin_family = AF_INET};
    inet_pton(AF_INET, "127.0.0.2", &src.sin_addr);
    struct sockaddr_in dst = {.sin_family = AF_INET, .sin_port = htons((uint16_t)port)};
    inet_pton(AF_INET, "127.0.0.1", &dst.sin_addr);
    if (bind(fd, (struct sockaddr *)&src, sizeof src) != 0 ||
        (connect(fd, (struct sockaddr *)&dst, sizeof dst) != 0 && errno != EINPROGRESS)) {
        close(fd);
        return -1;
    }
    return fd;
}

static void *run_attack(void *arg)
{
    attack *a = arg;
    slot *s = calloc((size_t)a->conns, sizeof *s);
    struct pollfd *p = calloc((size_t)a->conns, sizeof *p);
    if (!s || !p) {
        free(s);
        free(p);
        return NULL;
    }
    for (int i = 0; i < a->conns; i++)
        s[i].fd = -1;
    double budget = 0, budget_t = bench_now_s(), sample_t = 0;
    while (!atomic_load(&a->stop)) {
        double t = bench_now_s();
        budget += (t - budget_t) * MAX_REOPENS_PER_S;
        if (budget > MAX_REOPENS_PER_S / 10.0)
            budget = MAX_REOPENS_PER_S / 10.0;
        budget_t = t;
        int held = 0;
        for (int i = 0; i < a->conns; i++) {
            if (s[i].fd < 0 && budget >= 1.0) {
                budget -= 1.0;
                s[i].fd = open_one(a->port);
                s[i].next_byte_s = t + 0.2;
                s[i].sent_line = 0;
                if (s[i].fd >= 0)
                    a->opened++;
            }
            if (s[i].fd >= 0 && a->slowloris && t >= s[i].next_byte_s) {
                static const char line[] = "POST /api/submit HTTP/1.1\r\nHost: x\r\nX-a: ";
                const char *what = s[i].sent_line ? "a" : line;
                if (send(s[i].fd, what, strlen(what), MSG_NOSIGNAL | MSG_DONTWAIT) > 0)
                    s[i].sent_line = 1;
                s[i].next_byte_s = t + (s[i].sent_line ? DRIBBLE_S : 0.2);
            }
            p[i].fd = s[i].fd;
            p[i].events = POLLIN;
            p[i].revents = 0;
            held += s[i].fd >= 0;
        }
        if (t - sample_t >= 0.1) {
            a->held_sum += held;
            a->held_samples++;
            sample_t = t;
        }
        poll(p, (nfds_t)a->conns, 20);
        for (int i = 0; i < a->conns; i++) {
            if (s[i].fd < 0 || !(p[i].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            char buf[4096];
            ssize_t n = recv(s[i].fd, buf, sizeof buf - 1, MSG_DONTWAIT);
            if (n > 0) {
                buf[n] = '\0';
                if (!strncmp(buf, "HTTP/1.1 503", 12))
                    a->answered_503++;
                continue;       /* read on until the server closes */
            }
            if (n < 0 && (errno == EAGAIN || errno == EINTR))
                continue;
            close(s[i].fd);     /* closed or reset by the server: reopen */
            s[i].fd = -1;
            a->closed_by_server++;
        }
    }
    for (int i = 0; i < a->conns; i++)
        if (s[i].fd >= 0)
            close(s[i].fd);
    free(s);
    free(p);
    return NULL;
}

/* ---- The student ---- */

int main(int argc, char **argv)
{
    if (argc != 6 && argc != 7) {
        fprintf(stderr, "usage: bench_serve_attack URL ROSTER ENTRY.msl none|silent|slowloris "
                        "SECONDS [CONNS]\n");
        return 2;
    }
    int port = 0;
    if (sscanf(argv[1], "http://127.0.0.1:%d", &port) != 1 || port <= 0 || port > 65535) {
        fprintf(stderr, "bench_serve_attack: the URL must be http://127.0.0.1:PORT "
                        "(loopback only)\n");
        return 2;
    }
    const char *mode = argv[4];
    int slowloris = !strcmp(mode, "slowloris"), silent = !strcmp(mode, "silent");
    double seconds = atof(argv[5]);
    int conns = argc == 7 ? atoi(argv[6]) : slowloris ? 300 : 256;
    char *entry = bench_slurp(argv[3]);
    FILE *roster = fopen(argv[2], "r");
    if ((!slowloris && !silent && strcmp(mode, "none")) || seconds <= 0 || seconds > 60 ||
        conns < 1 || conns > MAX_CONNS || !entry || !roster) {
        fprintf(stderr, "bench_serve_attack: bad arguments (MODE none, silent or slowloris; "
                        "0 < SECONDS <= 60; 1 <= CONNS <= %d; readable files)\n", MAX_CONNS);
        return 2;
    }
    char line[512], token[300] = "";
    while (!token[0] && fgets(line, sizeof line, roster)) {
        char name[200];
        if (line[0] != '#' && sscanf(line, "%199s %299s", name, token) != 2)
            token[0] = '\0';
    }
    fclose(roster);
    if (!token[0]) {
        fprintf(stderr, "bench_serve_attack: no student in the roster\n");
        return 2;
    }

    attack a = {.port = port, .slowloris = slowloris, .conns = conns};
    atomic_init(&a.stop, 0);
    pthread_t th;
    int attacking = slowloris || silent;
    if (attacking) {
        pthread_create(&th, NULL, run_attack, &a);
        struct timespec w = {(time_t)WARMUP_S, 0};
        nanosleep(&w, NULL);
    }

    curl_global_init(CURL_GLOBAL_DEFAULT);
    CURL *h = curl_easy_init();
    char url[1100], auth[340];
    snprintf(url, sizeof url, "%s/api/submit", argv[1]);
    snprintf(auth, sizeof auth, "Authorization: Bearer %s", token);
    struct curl_slist *headers = curl_slist_append(NULL, auth);
    size_t elen = strlen(entry);
    char *body = malloc(elen + 128);
    int cap = 4096, n = 0, good = 0;
    double *lat = calloc((size_t)cap, sizeof *lat);
    double end = bench_now_s() + seconds;
    while (h && body && lat && n < cap && bench_now_s() < end) {
        int len = snprintf(body, elen + 128, "%s\n/* attack bench upload %d %ld */\n", entry, n,
                           (long)time(NULL));
        curl_mime *mime = curl_mime_init(h);
        curl_mimepart *part = curl_mime_addpart(mime);
        curl_mime_name(part, "file");
        curl_mime_filename(part, "entry.msl");
        curl_mime_data(part, body, (size_t)len);
        bench_answer ans = {.len = 0};
        curl_easy_setopt(h, CURLOPT_URL, url);
        curl_easy_setopt(h, CURLOPT_HTTPHEADER, headers);
        curl_easy_setopt(h, CURLOPT_MIMEPOST, mime);
        curl_easy_setopt(h, CURLOPT_WRITEFUNCTION, bench_keep);
        curl_easy_setopt(h, CURLOPT_WRITEDATA, &ans);
        curl_easy_setopt(h, CURLOPT_FORBID_REUSE, 1L);     /* a fresh connection each time */
        curl_easy_setopt(h, CURLOPT_TIMEOUT, 10L);
        double t0 = bench_now_s();
        CURLcode rc = curl_easy_perform(h);
        lat[n] = bench_now_s() - t0;
        long status = 0;
        curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &status);
        good += rc == CURLE_OK && status == 200 && strstr(ans.data, "\"stored\": true");
        n++;
        curl_mime_free(mime);
        struct timespec gap = {0, 50 * 1000 * 1000};       /* a student, not a flood */
        nanosleep(&gap, NULL);
    }
    atomic_store(&a.stop, 1);
    if (attacking)
        pthread_join(th, NULL);
    qsort(lat, (size_t)n, sizeof *lat, bench_by_value);
    printf("attack_%s_uploads: %d\n", mode, n);
    printf("attack_%s_succeeded: %d\n", mode, good);
    printf("attack_%s_success_percent: %.1f\n", mode, n ? 100.0 * good / n : 0.0);
    printf("attack_%s_latency_ms_median: %.1f\n", mode, n ? 1000.0 * lat[n / 2] : 0.0);
    printf("attack_%s_latency_ms_p95: %.1f\n", mode,
           n ? 1000.0 * lat[(size_t)(0.95 * (double)(n - 1))] : 0.0);
    if (attacking) {
        printf("attack_%s_connections_opened: %ld\n", mode, a.opened);
        printf("attack_%s_connections_held_mean: %.0f\n", mode,
               a.held_samples ? a.held_sum / (double)a.held_samples : 0.0);
        printf("attack_%s_answered_503: %ld\n", mode, a.answered_503);
    }
    curl_slist_free_all(headers);
    if (h)
        curl_easy_cleanup(h);
    curl_global_cleanup();
    free(body);
    free(lat);
    free(entry);
    return 0;
}
