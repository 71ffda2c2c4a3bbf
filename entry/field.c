/* field.c - the entrants of a folder, loaded (tow_entry.h).
 *
 * The scanner decides which files are entrants; each goes through the
 * entry pipeline; what does not play is excluded with every reason. The
 * tournament, the league and the design search's opponents are all fields. */
#include "tow_entry.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void tow_entry_make_id(const char *file_name, char *id, size_t id_size)
{
    size_t len = strlen(file_name);
    if (len >= 4 && !strcasecmp(file_name + len - 4, ".msl"))
        len -= 4;
    /* Leave room for a "-NNNNNN" uniqueness suffix. */
    size_t cap = id_size > 8 ? id_size - 8 : 1;
    size_t k = 0;
    for (size_t i = 0; i < len && k + 1 < cap; i++) {
        unsigned char c = (unsigned char)file_name[i];
        int safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                   (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
        /* A leading dot would make a hidden file or "..": never. */
        if (c == '.' && k == 0)
            safe = 0;
        id[k++] = safe ? (char)c : '_';
    }
    id[k] = '\0';
    if (k == 0)
        snprintf(id, id_size, "entry");
}

/* ---- Unique ids in linear time ---------------------------------------------------- */

/* An open-addressing set of ids (FNV-1a), each slot an index into a pool of
 * copies, with a number per slot: for a base, the next suffix to try. */
typedef struct {
    char (*pool)[TOW_ENTRY_ID_MAX];     /* the ids held (owned) */
    int count;                          /* pool entries used */
    int *slot;                          /* pool index + 1 per slot, 0 when empty (owned) */
    int *next;                          /* per slot: the next suffix for this base */
    size_t mask;                        /* slots - 1 (a power of two) */
} id_set;

static size_t id_hash(const char *s)
{
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return (size_t)h;
}

/* The slot of s: where it is, or the empty slot where it would go. */
static size_t id_find(const id_set *t, const char *s)
{
    size_t i = id_hash(s) & t->mask;
    while (t->slot[i] && strcmp(t->pool[t->slot[i] - 1], s))
        i = (i + 1) & t->mask;
    return i;
}

/* Add s (not there yet) at its slot i. */
static void id_add(id_set *t, size_t i, const char *s)
{
    memcpy(t->pool[t->count], s, TOW_ENTRY_ID_MAX);
    t->slot[i] = ++t->count;
    t->next[i] = 2;
}

int tow_entry_unique_ids(char (*ids)[TOW_ENTRY_ID_MAX], int n)
{
    if (n <= 1)
        return 0;
    /* At most n originals, n renamed ids and n bases: 3n ids, slots at
     * least twice that, so probes stay short. */
    size_t slots = 16;
    while (slots < 6 * (size_t)n)
        slots *= 2;
    id_set t = {0};
    t.pool = malloc(3 * (size_t)n * sizeof *t.pool);
    t.slot = calloc(slots, sizeof *t.slot);
    t.next = calloc(slots, sizeof *t.next);
    t.mask = slots - 1;
    int rc = t.pool && t.slot && t.next ? 0 : -1;
    /* Every original id is taken, by its first holder: a renamed id never
     * takes a name that a file of the folder gives. */
    for (int i = 0; rc == 0 && i < n; i++) {
        size_t s = id_find(&t, ids[i]);
        if (!t.slot[s])
            id_add(&t, s, ids[i]);
    }
    /* A later holder of a taken id gets BASE-K, the smallest K >= 2 that is
     * neither an original id nor given already. The next K per base is
     * remembered (kept under the base's own key), so every candidate is
     * tried once: linear in n. */
    char *first = calloc((size_t)n, 1);
    if (!first)
        rc = -1;
    for (int i = 0; rc == 0 && i < n; i++) {
        size_t s = id_find(&t, ids[i]);
        /* the first holder of each original keeps it */
        if (!first[t.slot[s] - 1]) {
            first[t.slot[s] - 1] = 1;
            continue;
        }
        /* At most ID_MAX - 13 bytes of the base: room for "-" and any int. */
        char base[TOW_ENTRY_ID_MAX - 12], key[TOW_ENTRY_ID_MAX], cand[TOW_ENTRY_ID_MAX];
        snprintf(base, sizeof base, "%.*s", TOW_ENTRY_ID_MAX - 13, ids[i]);
        /* the counter's key cannot be an id: ids never hold a '/' */
        snprintf(key, sizeof key, "/%s", base);
        size_t ks = id_find(&t, key);
        if (!t.slot[ks])
            id_add(&t, ks, key);
        for (;;) {
            snprintf(cand, sizeof cand, "%s-%d", base, t.next[ks]++);
            size_t c = id_find(&t, cand);
            if (!t.slot[c]) {
                id_add(&t, c, cand);
                memcpy(ids[i], cand, sizeof cand);
                break;
            }
        }
    }
    free(first);
    free(t.pool);
    free(t.slot);
    free(t.next);
    return rc;
}

/* file as the folder's reasons name it: relative to the folder dir when
 * inside it (results.json and the page are published: the folder's own
 * path, often in someone's home, is nobody's business). */
static const char *in_folder(const char *dir, const char *file)
{
    size_t n = dir ? strlen(dir) : 0;
    while (n > 1 && dir[n - 1] == '/')
        n--;
    return n > 0 && !strncmp(file, dir, n) && file[n] == '/' ? file + n + 1 : file;
}

/* Exclude file k with the reasons of its verdict (or one reason). */
static int exclude(tow_field *f, const char *id, const char *file, const tow_entry *e,
                   const char *reason)
{
    tow_excluded *x = &f->excluded[f->excluded_count];
    memset(x, 0, sizeof *x);
    snprintf(x->id, sizeof x->id, "%s", id);
    if (!(x->file = strdup(file)))
        return -1;
    tow_diag_list d = {0};
    if (e)
        tow_entry_errors(e, &d);
    else
        tow_diag_add(&d, TOW_DIAG_ERROR, NULL, 0, "%s", reason);
    x->reasons = calloc((size_t)d.count + 1, sizeof *x->reasons);
    for (int i = 0; x->reasons && i < d.count; i++) {
        const tow_diag *g = &d.items[i];
        char line[1600];
        if (g->file && g->line > 0)
            snprintf(line, sizeof line, "%s:%d: %s", in_folder(f->dir, g->file), g->line,
                     g->message);
        else if (g->file)
            snprintf(line, sizeof line, "%s: %s", in_folder(f->dir, g->file), g->message);
        else
            snprintf(line, sizeof line, "%s", g->message);
        if ((x->reasons[x->reason_count] = strdup(line)))
            x->reason_count++;
    }
    tow_diag_free(&d);
    f->excluded_count++;
    return x->reasons ? 0 : -1;
}

int tow_field_load(const char *dir, const tow_entry_options *opt, tow_field_progress progress,
                   void *ctx, tow_field *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    tow_scan scan;
    if (tow_entry_scan(dir, &scan, diag) != 0)
        return -1;
    int n = scan.count;
    char (*ids)[TOW_ENTRY_ID_MAX] = calloc((size_t)n + 1, sizeof *ids);
    out->dir = strdup(dir);
    out->file_count = n;
    out->entrants = calloc((size_t)n + 1, sizeof *out->entrants);
    out->excluded = calloc((size_t)n + 1, sizeof *out->excluded);
    int rc = ids && out->dir && out->entrants && out->excluded ? 0 : -1;
    for (int k = 0; rc == 0 && k < n; k++)
        tow_entry_make_id(scan.items[k].name, ids[k], sizeof ids[k]);
    if (rc == 0)
        rc = tow_entry_unique_ids(ids, n);
    for (int k = 0; rc == 0 && k < n; k++) {
        const tow_scan_item *it = &scan.items[k];
        int plays = 0;
        if (it->skip_reason) {
            rc = exclude(out, ids[k], it->name, NULL, it->skip_reason);
        } else {
            tow_field_entrant *en = &out->entrants[out->entrant_count];
            if (tow_entry_load(it->path, opt, &en->entry) != 0) {
                tow_entry_free(&en->entry);
                rc = -1;
            } else if (!en->entry.report.valid) {
                rc = exclude(out, ids[k], it->name, &en->entry, NULL);
                tow_entry_free(&en->entry);
            } else {
                snprintf(en->id, sizeof en->id, "%s", ids[k]);
                out->entrant_count++;
                plays = 1;
            }
        }
        if (progress && rc == 0)
            progress(it->name, k, n, plays, ctx);
    }
    if (rc != 0)
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "out of memory loading the entries");
    free(ids);
    tow_scan_free(&scan);
    return rc;
}

void tow_field_free(tow_field *f)
{
    if (!f)
        return;
    for (int i = 0; i < f->entrant_count; i++)
        tow_entry_free(&f->entrants[i].entry);
    free(f->entrants);
    for (int i = 0; i < f->excluded_count; i++) {
        for (int k = 0; k < f->excluded[i].reason_count; k++)
            free(f->excluded[i].reasons[k]);
        free(f->excluded[i].reasons);
        free(f->excluded[i].file);
    }
    free(f->excluded);
    free(f->dir);
    memset(f, 0, sizeof *f);
}
