/* lookalike.c - names that look alike (tow_entry.h).
 *
 * "аlice.msl" with a Cyrillic а looks exactly like "alice.msl": a student
 * can pass for another on the page and in the log. Unicode TR39 defines
 * when two strings are confusable: their skeletons (each character mapped
 * to the prototype it is confused with, after normalization) are equal.
 * ICU's uspoof computes the skeleton; this file only groups by it. The
 * cleaner (util/text.c) has already made the names safe to show; this says
 * which ones a reader cannot tell apart. */
#include "tow_entry.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unicode/uspoof.h>

/* The TR39 skeleton of s (made valid UTF-8 and free of controls first,
 * as it is shown), or NULL when ICU or memory fails. */
static char *skeleton(const USpoofChecker *sc, const char *s)
{
    char *clean = tow_utf8_clean(s);
    if (!clean)
        return NULL;
    int32_t cap = (int32_t)strlen(clean) * 4 + 16;
    for (int attempt = 0; attempt < 2; attempt++) {
        char *out = malloc((size_t)cap);
        if (!out)
            break;
        UErrorCode st = U_ZERO_ERROR;
        int32_t len = uspoof_getSkeletonUTF8(sc, 0, clean, -1, out, cap, &st);
        if (U_SUCCESS(st) && len < cap) {
            free(clean);
            return out;
        }
        free(out);
        if (st != U_BUFFER_OVERFLOW_ERROR && !(U_SUCCESS(st) && len >= cap))
            break;
        cap = len + 1;
    }
    free(clean);
    return NULL;
}

typedef struct {
    const char *skel;               /* the skeleton (owned by the caller's array) */
    const char *name;               /* the name as given */
    int index;                      /* its place in the input */
} skel_item;

static int by_skeleton(const void *pa, const void *pb)
{
    const skel_item *a = pa, *b = pb;
    int c = strcmp(a->skel, b->skel);
    if (c == 0)
        c = strcmp(a->name, b->name);
    return c ? c : (a->index > b->index) - (a->index < b->index);
}

int tow_entry_lookalikes(const char *const *names, int n, int *group)
{
    for (int i = 0; i < n; i++)
        group[i] = -1;
    if (n < 2)
        return 0;
    UErrorCode st = U_ZERO_ERROR;
    USpoofChecker *sc = uspoof_open(&st);
    if (U_FAILURE(st))
        return -1;
    uspoof_setChecks(sc, USPOOF_CONFUSABLE, &st);
    char **skel = calloc((size_t)n, sizeof *skel);
    skel_item *items = calloc((size_t)n, sizeof *items);
    int rc = U_SUCCESS(st) && skel && items ? 0 : -1;
    for (int i = 0; rc == 0 && i < n; i++) {
        if (!(skel[i] = skeleton(sc, names[i] ? names[i] : "")))
            rc = -1;
        else
            items[i] = (skel_item){skel[i], names[i] ? names[i] : "", i};
    }
    int groups = 0;
    if (rc == 0) {
        /* Sorted by skeleton, a group is a run that holds two different
         * names (equal names are the same name, not a deception). */
        qsort(items, (size_t)n, sizeof *items, by_skeleton);
        for (int a = 0; a < n;) {
            int b = a + 1, distinct = 0, first = items[a].index;
            for (; b < n && !strcmp(items[b].skel, items[a].skel); b++) {
                distinct |= strcmp(items[b].name, items[a].name) != 0;
                first = items[b].index < first ? items[b].index : first;
            }
            if (distinct) {
                for (int k = a; k < b; k++)
                    group[items[k].index] = first;
                groups++;
            }
            a = b;
        }
    }
    for (int i = 0; skel && i < n; i++)
        free(skel[i]);
    free(skel);
    free(items);
    uspoof_close(sc);
    return rc == 0 ? groups : -1;
}

int tow_entry_lookalike_notes(const char *what, const char *const *names,
                              const char *const *who, int n, tow_diag_list *notes)
{
    int *group = calloc((size_t)n + 1, sizeof *group);
    if (!group)
        return -1;
    int groups = tow_entry_lookalikes(names, n, group);
    for (int g = 0; groups > 0 && g < n; g++) {
        if (group[g] != g)
            continue;
        tow_strbuf b = {0};
        int listed = 0;
        for (int i = g; i < n; i++) {
            if (group[i] != g)
                continue;
            /* each different name once */
            int seen = 0;
            for (int k = g; k < i && !seen; k++)
                seen = group[k] == g && !strcmp(names[k], names[i]);
            if (seen)
                continue;
            tow_strbuf_puts(&b, listed++ ? ", '" : "'");
            tow_strbuf_clean(&b, names[i], 0);
            tow_strbuf_puts(&b, "'");
            if (who && who[i]) {
                tow_strbuf_puts(&b, " (");
                tow_strbuf_clean(&b, who[i], 0);
                tow_strbuf_puts(&b, ")");
            }
        }
        char *list = tow_strbuf_finish(&b);
        tow_diag_add(notes, TOW_DIAG_WARNING, NULL, 0, "%s %s look alike (the same Unicode TR39 "
                     "skeleton): make sure each is the entrant it seems to be", what,
                     list ? list : "?");
        free(list);
    }
    free(group);
    return groups;
}

int tow_field_lookalikes(const tow_field *f, tow_diag_list *notes)
{
    int files = f->entrant_count + f->excluded_count;
    const char **name = calloc((size_t)files + 1, sizeof *name);
    const char **who = calloc((size_t)files + 1, sizeof *who);
    int rc = name && who ? 0 : -1;
    /* The file names of every file that looked like an entry (a look-alike
     * of a disqualified file deceives as well), then the muscles that play. */
    int k = 0;
    for (int i = 0; rc == 0 && i < f->entrant_count; i++, k++) {
        const char *path = f->entrants[i].entry.path;
        const char *slash = strrchr(path, '/');
        name[k] = slash ? slash + 1 : path;
        who[k] = f->entrants[i].id;
    }
    for (int i = 0; rc == 0 && i < f->excluded_count; i++, k++) {
        name[k] = f->excluded[i].file;
        who[k] = f->excluded[i].id;
    }
    int a = rc == 0 ? tow_entry_lookalike_notes("files", name, who, files, notes) : -1;
    for (int i = 0; a >= 0 && i < f->entrant_count; i++) {
        name[i] = f->entrants[i].entry.model.name;
        who[i] = f->entrants[i].id;
    }
    int b = a >= 0 ? tow_entry_lookalike_notes("muscles", name, who, f->entrant_count, notes) : -1;
    free(name);
    free(who);
    return a < 0 || b < 0 ? -1 : a + b;
}
