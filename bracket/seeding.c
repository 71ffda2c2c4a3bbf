/* seeding.c - who is seed 1 (SPEC section 5, issue 4).
 *
 * Default: a qualifying pull, each entry against the house muscle, ranked by
 * how far it pulls the block toward its own side at t = 1 s; pulls are
 * certified against each other like a match's x(1), and equal pulls (within
 * TOW_BRACKET_PULL_EQUAL_M) are ordered by lot (issue 22; tow_bracket.h says
 * how). Alternatives: random:SEED (reproducible from SEED alone), list:FILE
 * (the instructor's order) and name. Every method yields a total order, so
 * seeding never depends on anything but the entries and the option. */
#include "tow_bracket.h"
#include "tow_util.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *tow_bracket_seeding_name(tow_bracket_seeding_kind k)
{
    switch (k) {
    case TOW_BRACKET_SEEDING_PULL:   return "pull";
    case TOW_BRACKET_SEEDING_RANDOM: return "random";
    case TOW_BRACKET_SEEDING_LIST:   return "list";
    case TOW_BRACKET_SEEDING_NAME:   return "name";
    }
    return "pull";
}

int tow_bracket_draw_seed_parse(const char *text, uint64_t *out)
{
    char *end = NULL;
    errno = 0;
    unsigned long long d = strtoull(text, &end, 0);
    if (!*text || *end || errno || *text == '-' || *text == '+' || *text == ' ')
        return -1;
    *out = (uint64_t)d;
    return 0;
}

int tow_bracket_seeding_parse(const char *arg, tow_bracket_seeding *out, char *err, size_t err_size)
{
    memset(out, 0, sizeof *out);
    if (!strcmp(arg, "pull")) {
        out->kind = TOW_BRACKET_SEEDING_PULL;
    } else if (!strcmp(arg, "name")) {
        out->kind = TOW_BRACKET_SEEDING_NAME;
    } else if (!strncmp(arg, "random:", 7)) {
        const char *num = arg + 7;
        char *end = NULL;
        errno = 0;
        unsigned long long v = strtoull(num, &end, 0);
        if (!*num || *end || errno || *num == '-') {
            snprintf(err, err_size, "--seeding random:SEED wants a non-negative integer, got '%s'", num);
            return -1;
        }
        out->kind = TOW_BRACKET_SEEDING_RANDOM;
        out->random_seed = (uint64_t)v;
    } else if (!strncmp(arg, "list:", 5)) {
        if (!arg[5] || strlen(arg + 5) >= sizeof out->list_path) {
            snprintf(err, err_size, "--seeding list:FILE wants a file name");
            return -1;
        }
        out->kind = TOW_BRACKET_SEEDING_LIST;
        snprintf(out->list_path, sizeof out->list_path, "%s", arg + 5);
    } else {
        snprintf(err, err_size,
                 "unknown seeding '%s' (expected pull, random:SEED, list:FILE or name)", arg);
        return -1;
    }
    return 0;
}

/* splitmix64, the public-domain generator of Vigna's reference code. */
uint64_t tow_bracket_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* Fisher-Yates over a[0..n) driven by splitmix64 from *state; the
 * multiply-shift maps the 64-bit draw to [0, i] with negligible bias for
 * class sizes. random:SEED and the lots among equal pulls both draw so. */
static void shuffle(int *a, int n, uint64_t *state)
{
    for (int i = n - 1; i > 0; i--) {
        uint64_t r = tow_bracket_splitmix64(state);
        int j = (int)(((r >> 32) * (uint64_t)(i + 1)) >> 32);
        int t = a[i];
        a[i] = a[j];
        a[j] = t;
    }
}

/* qsort context (qsort has none): the entries being ranked. */
static const tow_bracket_entry *rank_entries;

static int by_id(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    return strcmp(rank_entries[a].id, rank_entries[b].id);
}

/* The order a group of equal pulls is drawn from: by the files' bytes (their
 * SHA-256), the id only between byte-identical files. */
static int by_content(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    int c = strcmp(rank_entries[a].sha256, rank_entries[b].sha256);
    return c ? c : strcmp(rank_entries[a].id, rank_entries[b].id);
}

/* Best pull first (a failed pull is -INFINITY, last); equal values by
 * content, so that the sort is a total order (the lot reorders them). */
static int by_pull(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    double x = rank_entries[a].qualifying_pull_m, y = rank_entries[b].qualifying_pull_m;
    if (x > y)
        return -1;
    if (x < y)
        return 1;
    return by_content(pa, pb);
}

uint64_t tow_bracket_draw_seed(const tow_bracket_entry *entries, int n, const char *rules_sha256,
                               const char *house_sha256)
{
    int *idx = malloc((size_t)(n > 0 ? n : 1) * sizeof *idx);
    tow_strbuf b = {0};
    tow_strbuf_printf(&b, "tow draw seed 1\nrules %s\nhouse %s\n",
                      rules_sha256 && *rules_sha256 ? rules_sha256 : "none",
                      house_sha256 && *house_sha256 ? house_sha256 : "none");
    for (int i = 0; idx && i < n; i++)
        idx[i] = i;
    rank_entries = entries;
    if (idx)
        qsort(idx, (size_t)n, sizeof *idx, by_content);
    for (int i = 0; idx && i < n; i++)
        tow_strbuf_printf(&b, "entry %s\n", entries[idx[i]].sha256);
    free(idx);
    char *text = tow_strbuf_finish(&b);
    char hex[TOW_SHA256_HEX_SIZE];
    tow_sha256_hex(text ? text : "", text ? strlen(text) : 0, hex);
    free(text);
    uint64_t seed = 0;
    for (int i = 0; i < 16; i++) {
        char c = hex[i];
        seed = seed << 4 | (uint64_t)(c <= '9' ? c - '0' : c - 'a' + 10);
    }
    return seed;
}

/* Trim a list line: strip a '#' comment and surrounding white space. */
static char *trim(char *s)
{
    char *hash = strchr(s, '#');
    if (hash)
        *hash = '\0';
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\n' || s[n - 1] == '\r'))
        s[--n] = '\0';
    return s;
}

/* list:FILE: lines name entries by id or by file name, best first. Entries
 * the list leaves out follow in name order, each with a warning. */
static int seed_from_list(const tow_bracket_entry *entries, int n, const char *path,
                          int *order, tow_diag_list *diag)
{
    /* Bounded and never blocking (a FIFO is refused), like every file read. */
    char *text, err[256];
    long len;
    if (tow_read_file(path, 16L * 1024 * 1024, &text, &len, err, sizeof err) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot read the seeding list: %s", err);
        return -1;
    }
    FILE *f = fmemopen(text, (size_t)len, "r");
    char *placed = f ? calloc((size_t)n + 1, 1) : NULL;
    if (!placed) {
        if (f)
            fclose(f);
        free(text);
        return -1;
    }
    int count = 0, line_no = 0;
    char line[1024];
    while (fgets(line, sizeof line, f)) {
        line_no++;
        char *name = trim(line);
        if (!*name)
            continue;
        int found = -1;
        for (int i = 0; i < n && found < 0; i++)
            if (!strcmp(entries[i].id, name) || !strcmp(entries[i].file, name))
                found = i;
        if (found < 0) {
            tow_diag_add(diag, TOW_DIAG_WARNING, path, line_no,
                         "'%s' is not a qualified entry; line ignored", name);
        } else if (placed[found]) {
            tow_diag_add(diag, TOW_DIAG_WARNING, path, line_no,
                         "'%s' is listed twice; the first place counts", name);
        } else {
            placed[found] = 1;
            order[count++] = found;
        }
    }
    fclose(f);
    free(text);
    for (int i = 0; i < n; i++) {          /* entries[] are in name order already */
        if (!placed[i]) {
            tow_diag_add(diag, TOW_DIAG_WARNING, path, 0,
                         "entry '%s' is not in the seeding list; seeded after the listed ones",
                         entries[i].id);
            order[count++] = i;
        }
    }
    free(placed);
    return 0;
}

/* ---- Pull seeding ---- */

/* Is the relation of two pulls (equal within the band, or farther apart)
 * the same for every value within their bounds? Entries that build to the
 * same physics pull exactly the same (the same simulation bit for bit). */
static int pulls_certain(const tow_bracket_entry *a, const tow_bracket_entry *b)
{
    double p = a->qualifying_pull_m, q = b->qualifying_pull_m;
    if (!isfinite(p) || !isfinite(q))
        return 1;                           /* failed pulls rank last, unreplayed */
    double d = fabs(p - q), bound = a->qualifying_pull_bound_m + b->qualifying_pull_bound_m;
    if (d + bound <= TOW_BRACKET_PULL_EQUAL_M || d - bound > TOW_BRACKET_PULL_EQUAL_M)
        return 1;
    return a->muscle && b->muscle && tow_entry_same_physics(a->muscle, b->muscle);
}

/* Take over the pull of res (entry on the left) into e. */
static void take_pull(tow_bracket_entry *e, const tow_match_result *res, tow_diag_list *diag)
{
    e->qualifying_pull_m = tow_match_pull_m(res, 0);
    e->qualifying_pull_bound_m = res->ok ? res->x1_bound_m : 0.0;
    /* A pull that cannot be simulated ranks last: counted as 0 m it ranked
     * above every entry that loses to the house (issue 17). */
    if (!res->ok) {
        e->qualifying_pull_m = -INFINITY;
        tow_diag_add(diag, TOW_DIAG_WARNING, e->file, 0,
                     "qualifying pull failed to simulate (%s); ranked last",
                     res->failure ? res->failure : "unknown");
    }
}

/* Play the pulls of the entries pick[0..k) against the house (replays 0:
 * as a match, else with that many certification replays); returns the runs. */
static long play_pulls(tow_bracket_entry *entries, const int *pick, int k, int replays,
                       const tow_bracket_entry *house, const tow_bracket_run_options *run,
                       tow_diag_list *diag)
{
    tow_match_job *jobs = malloc((size_t)(k > 0 ? k : 1) * sizeof *jobs);
    tow_match_result *res = calloc((size_t)(k > 0 ? k : 1), sizeof *res);
    if (!jobs || !res) {
        free(jobs);
        free(res);
        return -1;
    }
    /* The entry is muscle 1 (left); the engine's canonical orientation makes
     * that choice irrelevant. */
    for (int i = 0; i < k; i++) {
        jobs[i].left = &entries[pick[i]];
        jobs[i].right = house;
    }
    if (replays == 0)
        tow_match_run_all(jobs, k, run->threads, 0, run->play, run->play_ctx, res);
    else
        tow_match_run_all(jobs, k, run->threads, 0, tow_match_play_replayed_fn, &replays, res);
    long runs = 0;
    for (int i = 0; i < k; i++) {
        take_pull(&entries[pick[i]], &res[i], replays == 0 ? diag : NULL);
        runs += res[i].runs;
        tow_match_result_free(&res[i]);
    }
    free(jobs);
    free(res);
    return runs;
}

static int seed_by_pull(tow_bracket_entry *entries, int n, const tow_bracket_seeding *how,
                        const tow_bracket_entry *house, const tow_bracket_run_options *run,
                        int *order, tow_diag_list *diag)
{
    int *pick = malloc((size_t)n * sizeof *pick);
    char *unsure = calloc((size_t)n, 1);
    if (!pick || !unsure) {
        free(pick);
        free(unsure);
        return -1;
    }
    for (int i = 0; i < n; i++)
        pick[i] = i;
    if (run->progress)
        run->progress("qualifying pull against the house muscle", run->hook_ctx);
    long runs = play_pulls(entries, pick, n, 0, house, run, diag);
    /* Certification: replay, one tolerance tighter each time, every pull
     * whose relation to another is not yet certain; the last tolerance
     * ranks them in any case (as it decides a match). */
    int replayed = 0;
    for (int replays = 1; runs >= 0 && replays <= 2; replays++) {
        memset(unsure, 0, (size_t)n);
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++)
                if ((!unsure[i] || !unsure[j]) && !pulls_certain(&entries[i], &entries[j]))
                    unsure[i] = unsure[j] = 1;
        int k = 0;
        for (int i = 0; i < n; i++)
            if (unsure[i])
                pick[k++] = i;
        if (k == 0)
            break;
        long more = play_pulls(entries, pick, k, replays, house, run, NULL);
        runs = more < 0 ? -1 : runs + more;
        replayed += replays == 1 ? k : 0;
    }
    if (runs < 0) {
        free(pick);
        free(unsure);
        return -1;
    }
    /* Best first, then groups of equal pulls, each ordered by lot. */
    rank_entries = entries;
    qsort(order, (size_t)n, sizeof *order, by_pull);
    uint64_t state = how->draw_seed;
    int groups = 0;
    for (int first = 0; first < n;) {
        int end = first + 1;
        while (end < n) {
            double a = entries[order[end - 1]].qualifying_pull_m;
            double b = entries[order[end]].qualifying_pull_m;
            if (isfinite(b) ? a - b > TOW_BRACKET_PULL_EQUAL_M : isfinite(a))
                break;
            end++;
        }
        int among = end - first;
        for (int s = first; s < end; s++) {
            entries[order[s]].lot_group = among > 1 ? groups + 1 : 0;
            entries[order[s]].lot_among = among > 1 ? among : 0;
        }
        if (among > 1) {
            groups++;
            qsort(order + first, (size_t)among, sizeof *order, by_content);
            shuffle(order + first, among, &state);
        }
        first = end;
    }
    if (run->progress) {
        char msg[200];
        snprintf(msg, sizeof msg,
                 "qualifying pull: %ld runs for %d entries (%d replayed to rank close pulls), "
                 "%d group%s of equal pulls ordered by lot",
                 runs, n, replayed, groups, groups == 1 ? "" : "s");
        run->progress(msg, run->hook_ctx);
    }
    free(pick);
    free(unsure);
    return 0;
}

int tow_bracket_seed(tow_bracket_entry *entries, int n, const tow_bracket_seeding *how,
                     const tow_bracket_entry *house, const tow_bracket_run_options *run,
                     int *seed_order, tow_diag_list *diag)
{
    for (int i = 0; i < n; i++) {
        seed_order[i] = i;
        entries[i].qualifying_pull_m = NAN;
        entries[i].qualifying_pull_bound_m = 0.0;
        entries[i].lot_group = entries[i].lot_among = 0;
    }
    rank_entries = entries;
    qsort(seed_order, (size_t)n, sizeof *seed_order, by_id);

    switch (how->kind) {
    case TOW_BRACKET_SEEDING_NAME:
        break;
    case TOW_BRACKET_SEEDING_RANDOM: {
        uint64_t state = how->random_seed;  /* from the name order */
        shuffle(seed_order, n, &state);
        break;
    }
    case TOW_BRACKET_SEEDING_LIST: {
        int *sorted = malloc((size_t)(n > 0 ? n : 1) * sizeof *sorted);
        tow_bracket_entry *byname = malloc((size_t)(n > 0 ? n : 1) * sizeof *byname);
        if (!sorted || !byname) {
            free(sorted);
            free(byname);
            return -1;
        }
        for (int i = 0; i < n; i++)
            byname[i] = entries[seed_order[i]];
        int rc = seed_from_list(byname, n, how->list_path, sorted, diag);
        for (int i = 0; rc == 0 && i < n; i++)
            sorted[i] = seed_order[sorted[i]];
        if (rc == 0)
            memcpy(seed_order, sorted, (size_t)n * sizeof *sorted);
        free(sorted);
        free(byname);
        if (rc != 0)
            return -1;
        break;
    }
    case TOW_BRACKET_SEEDING_PULL:
        if (n == 0)
            break;                          /* nobody to pull: no house needed */
        if (!house || !house->muscle) {
            tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                         "qualifying pull needs the house muscle (--house FILE), "
                         "or choose --seeding name|random:SEED|list:FILE");
            return -1;
        }
        if (seed_by_pull(entries, n, how, house, run, seed_order, diag) != 0)
            return -1;
        break;
    }
    for (int s = 0; s < n; s++)
        entries[seed_order[s]].seed = s + 1;
    return 0;
}
