/* bench_serve.c - load on `tow serve`: CLIENTS concurrent students, each
 * uploading UPLOADS distinct legal versions of an entry one after another
 * (a keep-alive connection each, through libcurl), every upload judged and
 * stored by the server. Prints `name: value` figures for `make bench`
 * (scripts/bench starts the server): uploads per second over the whole
 * run, and the latency of one upload, median and 95th percentile.
 *
 * usage: bench_serve URL ROSTER CLIENTS UPLOADS ENTRY.msl
 *   URL     the server, e.g. http://127.0.0.1:8080 (no trailing slash)
 *   ROSTER  its roster; the first CLIENTS students upload
 *
 * or:    bench_serve --me URL TOKEN COUNT
 *   COUNT GET /api/me one after another with TOKEN (issue 25: a student with
 *   thousands of stored versions): the first answer's time (nothing cached
 *   yet), then the median and 95th percentile of the rest.
 */
#include <curl/curl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_http.h"

typedef struct {
    const char *url;                /* the upload endpoint */
    char token[300];                /* this client's roster token */
    const char *entry;              /* the entry's text */
    int index;                      /* client number */
    int uploads;                    /* how many to send */
    double *latency_s;              /* per upload, s (owned by main) */
    int errors;                     /* answers other than 200 with "stored": true */
} client;

static pthread_barrier_t start;

static void *run(void *arg)
{
    client *c = arg;
    CURL *h = curl_easy_init();
    char auth[340];
    snprintf(auth, sizeof auth, "Authorization: Bearer %s", c->token);
    struct curl_slist *headers = curl_slist_append(NULL, auth);
    size_t elen = strlen(c->entry);
    char *body = malloc(elen + 128);
    pthread_barrier_wait(&start);
    for (int k = 0; h && body && k < c->uploads; k++) {
        /* A distinct version each time, so each upload is stored (not "unchanged"). */
        int n = snprintf(body, elen + 128, "%s\n/* bench client %d upload %d */\n", c->entry,
                         c->index, k);
        curl_mime *mime = curl_mime_init(h);
        curl_mimepart *part = curl_mime_addpart(mime);
        curl_mime_name(part, "file");
        curl_mime_filename(part, "entry.msl");
        curl_mime_data(part, body, (size_t)n);
        bench_answer a = {.len = 0};
        curl_easy_setopt(h, CURLOPT_URL, c->url);
        curl_easy_setopt(h, CURLOPT_HTTPHEADER, headers);
        curl_easy_setopt(h, CURLOPT_MIMEPOST, mime);
        curl_easy_setopt(h, CURLOPT_WRITEFUNCTION, bench_keep);
        curl_easy_setopt(h, CURLOPT_WRITEDATA, &a);
        curl_easy_setopt(h, CURLOPT_TIMEOUT, 120L);
        double t0 = bench_now_s();
        CURLcode rc = curl_easy_perform(h);
        c->latency_s[k] = bench_now_s() - t0;
        long status = 0;
        curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &status);
        if (rc != CURLE_OK || status != 200 || !strstr(a.data, "\"stored\": true"))
            c->errors++;
        curl_mime_free(mime);
    }
    free(body);
    curl_slist_free_all(headers);
    if (h)
        curl_easy_cleanup(h);
    return NULL;
}

/* --me URL TOKEN COUNT: the cost of /api/me. 0, or 1 after an error. */
static int bench_me(const char *base, const char *token, int count)
{
    char url[1024], auth[400];
    snprintf(url, sizeof url, "%s/api/me", base);
    snprintf(auth, sizeof auth, "Authorization: Bearer %s", token);
    curl_global_init(CURL_GLOBAL_DEFAULT);
    CURL *h = curl_easy_init();
    struct curl_slist *headers = curl_slist_append(NULL, auth);
    double *lat = calloc((size_t)count, sizeof *lat);
    int errors = 0;
    long total = -1;
    for (int k = 0; h && lat && k < count; k++) {
        bench_answer a = {.len = 0};
        curl_easy_setopt(h, CURLOPT_URL, url);
        curl_easy_setopt(h, CURLOPT_HTTPHEADER, headers);
        curl_easy_setopt(h, CURLOPT_WRITEFUNCTION, bench_keep);
        curl_easy_setopt(h, CURLOPT_WRITEDATA, &a);
        curl_easy_setopt(h, CURLOPT_TIMEOUT, 120L);
        double t0 = bench_now_s();
        CURLcode rc = curl_easy_perform(h);
        lat[k] = bench_now_s() - t0;
        long status = 0;
        curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &status);
        const char *t = strstr(a.data, "\"total\": ");
        if (k == 0 && t)
            total = strtol(t + 9, NULL, 10);
        if (rc != CURLE_OK || status != 200)
            errors++;
    }
    if (!lat || count < 2) {
        free(lat);
        return 1;
    }
    printf("serve_me_versions: %ld\n", total);
    printf("serve_me_ms_first: %.1f\n", 1000.0 * lat[0]);
    qsort(lat + 1, (size_t)count - 1, sizeof *lat, bench_by_value);
    printf("serve_me_ms_median: %.1f\n", 1000.0 * lat[1 + (count - 1) / 2]);
    printf("serve_me_ms_p95: %.1f\n", 1000.0 * lat[1 + (size_t)(0.95 * (double)(count - 2))]);
    printf("serve_me_errors: %d\n", errors);
    free(lat);
    curl_slist_free_all(headers);
    curl_easy_cleanup(h);
    curl_global_cleanup();
    return errors ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc == 5 && !strcmp(argv[1], "--me"))
        return bench_me(argv[2], argv[3], atoi(argv[4]));
    if (argc != 6) {
        fprintf(stderr, "usage: bench_serve URL ROSTER CLIENTS UPLOADS ENTRY.msl\n");
        return 2;
    }
    int clients = atoi(argv[3]), uploads = atoi(argv[4]);
    char *entry = bench_slurp(argv[5]);
    FILE *roster = fopen(argv[2], "r");
    if (clients < 1 || uploads < 1 || !entry || !roster) {
        fprintf(stderr, "bench_serve: bad arguments (CLIENTS, UPLOADS >= 1; readable files)\n");
        return 2;
    }
    char url[1024];
    snprintf(url, sizeof url, "%s/api/submit", argv[1]);
    client *c = calloc((size_t)clients, sizeof *c);
    double *lat = calloc((size_t)clients * (size_t)uploads, sizeof *lat);
    char line[512];
    int got = 0;
    while (got < clients && fgets(line, sizeof line, roster)) {
        char name[200], tok[300];
        if (line[0] == '#' || sscanf(line, "%199s %299s", name, tok) != 2)
            continue;
        snprintf(c[got].token, sizeof c[got].token, "%s", tok);
        c[got].url = url;
        c[got].entry = entry;
        c[got].index = got;
        c[got].uploads = uploads;
        c[got].latency_s = lat + (size_t)got * (size_t)uploads;
        got++;
    }
    fclose(roster);
    if (got < clients) {
        fprintf(stderr, "bench_serve: the roster has %d students, %d wanted\n", got, clients);
        return 2;
    }
    curl_global_init(CURL_GLOBAL_DEFAULT);
    pthread_barrier_init(&start, NULL, (unsigned)clients + 1);
    pthread_t *th = calloc((size_t)clients, sizeof *th);
    for (int i = 0; i < clients; i++)
        pthread_create(&th[i], NULL, run, &c[i]);
    pthread_barrier_wait(&start);
    double t0 = bench_now_s();
    int errors = 0;
    for (int i = 0; i < clients; i++) {
        pthread_join(th[i], NULL);
        errors += c[i].errors;
    }
    double wall = bench_now_s() - t0;
    size_t n = (size_t)clients * (size_t)uploads;
    qsort(lat, n, sizeof *lat, bench_by_value);
    printf("serve_clients: %d\n", clients);
    printf("serve_uploads: %zu\n", n);
    printf("serve_uploads_per_s: %.1f\n", (double)n / wall);
    printf("serve_latency_ms_median: %.1f\n", 1000.0 * lat[n / 2]);
    printf("serve_latency_ms_p95: %.1f\n", 1000.0 * lat[(size_t)(0.95 * (double)(n - 1))]);
    printf("serve_errors: %d\n", errors);
    curl_global_cleanup();
    free(th);
    free(c);
    free(lat);
    free(entry);
    return errors ? 1 : 0;
}
