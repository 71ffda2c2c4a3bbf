/* seeding.c - who is seed 1 (SPEC section 5, issue 4).
 *
 * Default: a qualifying pull, each entry against the house muscle, ranked by
 * how far it pulls the block toward its own side at t = 1 s. Alternatives:
 * random:SEED (reproducible from SEED alone), list:FILE (the instructor's
 * order) and name. Every method yields a total order, so seeding never
 * depends on anything but the entries and the option. */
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

/* qsort context (qsort has none): the entries being ranked. */
static const tow_bracket_entry *rank_entries;

static int by_id(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    return strcmp(rank_entries[a].id, rank_entries[b].id);
}

static int by_pull(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    double x = rank_entries[a].qualifying_pull_m, y = rank_entries[b].qualifying_pull_m;
    if (x > y)
        return -1;
    if (x < y)
        return 1;
    return strcmp(rank_entries[a].id, rank_entries[b].id);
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

int tow_bracket_seed(tow_bracket_entry *entries, int n, const tow_bracket_seeding *how,
                     const tow_bracket_entry *house, const tow_bracket_run_options *run,
                     int *seed_order, tow_diag_list *diag)
{
    for (int i = 0; i < n; i++) {
        seed_order[i] = i;
        entries[i].qualifying_pull_m = NAN;
    }
    rank_entries = entries;
    qsort(seed_order, (size_t)n, sizeof *seed_order, by_id);

    switch (how->kind) {
    case TOW_BRACKET_SEEDING_NAME:
        break;
    case TOW_BRACKET_SEEDING_RANDOM: {
        /* Fisher-Yates from the name order; the multiply-shift maps the
         * 64-bit draw to [0, i] with negligible bias for class sizes. */
        uint64_t state = how->random_seed;
        for (int i = n - 1; i > 0; i--) {
            uint64_t r = tow_bracket_splitmix64(&state);
            int j = (int)(((r >> 32) * (uint64_t)(i + 1)) >> 32);
            int t = seed_order[i];
            seed_order[i] = seed_order[j];
            seed_order[j] = t;
        }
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
    case TOW_BRACKET_SEEDING_PULL: {
        if (n == 0)
            break;                          /* nobody to pull: no house needed */
        if (!house || !house->muscle) {
            tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                         "qualifying pull needs the house muscle (--house FILE), "
                         "or choose --seeding name|random:SEED|list:FILE");
            return -1;
        }
        tow_match_job *jobs = malloc((size_t)(n > 0 ? n : 1) * sizeof *jobs);
        tow_match_result *res = calloc((size_t)(n > 0 ? n : 1), sizeof *res);
        if (!jobs || !res) {
            free(jobs);
            free(res);
            return -1;
        }
        /* The entry is muscle 1 (left); match.c's canonical orientation makes
         * that choice irrelevant. */
        for (int i = 0; i < n; i++) {
            jobs[i].left = &entries[i];
            jobs[i].right = house;
        }
        if (run->progress)
            run->progress("qualifying pull against the house muscle", run->hook_ctx);
        tow_match_run_all(jobs, n, run->threads, 0, run->play, run->play_ctx, res);
        for (int i = 0; i < n; i++) {
            entries[i].qualifying_pull_m = tow_match_pull_m(&res[i], 0);
            /* A pull that cannot be simulated ranks last: counted as 0 m it
             * ranked above every entry that loses to the house (issue 17). */
            if (!res[i].ok) {
                entries[i].qualifying_pull_m = -INFINITY;
                tow_diag_add(diag, TOW_DIAG_WARNING, entries[i].file, 0,
                             "qualifying pull failed to simulate (%s); ranked last",
                             res[i].failure ? res[i].failure : "unknown");
            }
            tow_match_result_free(&res[i]);
        }
        free(jobs);
        free(res);
        rank_entries = entries;
        qsort(seed_order, (size_t)n, sizeof *seed_order, by_pull);
        break;
    }
    }
    for (int s = 0; s < n; s++)
        entries[seed_order[s]].seed = s + 1;
    return 0;
}
