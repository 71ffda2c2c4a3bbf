/* scan.c - which files of a folder are entrants (tow_entry.h).
 *
 * One scanner for check, tournament, league and design, so every command
 * sees the same field; and every file that looks like an entry but does not
 * play is listed with its reason, never silently dropped. */
#include "tow_entry.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* A name ending in .msl in any letter case, with something before it. */
static int looks_like_entry(const char *name)
{
    size_t n = strlen(name);
    return n > 4 && !strcasecmp(name + n - 4, ".msl");
}

/* Is resolved path p inside folder root (both from realpath)? */
static int inside(const char *root, const char *p)
{
    size_t n = strlen(root);
    if (strncmp(root, p, n))
        return 0;
    return p[n] == '/' || (n == 1 && root[0] == '/');
}

/* Why the file at dir/name is not an entrant, or NULL when it is one. */
static const char *skip_reason(int dfd, const char *root, const char *path, const char *name,
                               char *buf, size_t size)
{
    if (name[0] == '.')
        return "hidden file (its name starts with '.'): rename it without the dot to enter it";
    struct stat st;
    if (fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) != 0) {
        snprintf(buf, size, "cannot be read: %s", strerror(errno));
        return buf;
    }
    if (S_ISLNK(st.st_mode)) {
        char *real = realpath(path, NULL);
        if (!real)
            return "broken symbolic link";
        int in = root && inside(root, real);
        free(real);
        if (!in)
            return "symbolic link to a file outside the folder: an entry must be in the folder "
                   "itself (copy the file in)";
        if (stat(path, &st) != 0)
            return "broken symbolic link";
    }
    if (S_ISDIR(st.st_mode))
        return "a folder, not a file (folders are not searched)";
    if (S_ISFIFO(st.st_mode))
        return "a FIFO (named pipe), not a file";
    if (!S_ISREG(st.st_mode))
        return "not a regular file";
    return NULL;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(((const tow_scan_item *)a)->name, ((const tow_scan_item *)b)->name);
}

int tow_entry_scan(const char *dir, tow_scan *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    DIR *d = dfd >= 0 ? fdopendir(dfd) : NULL;
    if (!d) {
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "cannot open the entries folder: %s",
                     errno == ENOTDIR ? "not a folder" : strerror(errno));
        if (dfd >= 0)
            close(dfd);
        return -1;
    }
    char *root = realpath(dir, NULL);
    int cap = 0, rc = 0;
    size_t dlen = strlen(dir);
    int slash = dlen > 0 && dir[dlen - 1] == '/';
    struct dirent *e;
    errno = 0;
    while (rc == 0 && (e = readdir(d))) {
        if (!looks_like_entry(e->d_name))
            continue;
        if (out->count == cap) {
            cap = cap ? 2 * cap : 32;
            tow_scan_item *p = realloc(out->items, (size_t)cap * sizeof *p);
            if (!p) {
                rc = -1;
                break;
            }
            out->items = p;
        }
        tow_scan_item *it = &out->items[out->count];
        memset(it, 0, sizeof *it);
        size_t plen = dlen + strlen(e->d_name) + 2;
        it->name = strdup(e->d_name);
        it->path = malloc(plen);
        if (!it->name || !it->path) {
            free(it->name);
            free(it->path);
            rc = -1;
            break;
        }
        snprintf(it->path, plen, "%s%s%s", dir, slash ? "" : "/", e->d_name);
        char buf[512];
        const char *why = skip_reason(dfd, root, it->path, e->d_name, buf, sizeof buf);
        if (why && !(it->skip_reason = strdup(why))) {
            free(it->name);
            free(it->path);
            rc = -1;
            break;
        }
        out->count++;
        out->entrant_count += why == NULL;
    }
    if (rc != 0)
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "out of memory listing the folder");
    closedir(d);
    free(root);
    if (out->count > 1)
        qsort(out->items, (size_t)out->count, sizeof *out->items, by_name);
    if (rc != 0)
        tow_scan_free(out);
    return rc;
}

void tow_scan_free(tow_scan *s)
{
    for (int i = 0; s && i < s->count; i++) {
        free(s->items[i].name);
        free(s->items[i].path);
        free(s->items[i].skip_reason);
    }
    if (s) {
        free(s->items);
        memset(s, 0, sizeof *s);
    }
}
