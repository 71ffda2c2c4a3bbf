/* store.c - keeping a submission, and reading it back (tow_entry.h).
 *
 * `tow submit` and `tow serve` store through here, so a submission is kept
 * the same way whichever door it came through: atomically (util's writer),
 * never losing an earlier version (numbered backups, NAME.msl.~N~). The
 * server lists and reads the versions through here too, so this is the one
 * file that knows the folder's file names.
 *
 * Two writers of one name at once (two uploads of a student in flight, or
 * `tow submit` beside `tow serve`) would each link the same old version as
 * a backup and then rename over each other, losing one version; so a store
 * holds an exclusive lock on that name: flock of DIR/.NAME.msl.lock, made
 * once and kept (removing a lock file races with its next taker). It is
 * hidden and does not end in .msl, so no scanner ever lists it; the kernel
 * releases the lock if the process dies. One lock per name, not one for
 * the folder: a class uploading at once stores in parallel (6 times the
 * uploads per second of a folder lock, measured with `make bench`). */
#include "tow_entry.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

static int name_char(char ch)
{
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
           ch == '_' || ch == '-' || ch == '.';
}

int tow_store_name_valid(const char *name)
{
    size_t n = name ? strlen(name) : 0;
    if (n == 0 || n > TOW_STORE_NAME_MAX || name[0] == '.')
        return 0;
    for (size_t i = 0; i < n; i++)
        if (!name_char(name[i]))
            return 0;
    return 1;
}

int tow_store_name_from_file(const char *file, char *name, size_t size)
{
    const char *src = strrchr(file, '/');
    src = src ? src + 1 : file;
    size_t n = strlen(src);
    if (n > 4 && !strcasecmp(src + n - 4, ".msl"))
        n -= 4;
    if (n == 0 || n > TOW_STORE_NAME_MAX || n + 1 > size)
        return -1;
    for (size_t i = 0; i < n; i++)
        name[i] = name_char(src[i]) && !(i == 0 && src[i] == '.') ? src[i] : '_';
    name[n] = '\0';
    return 0;
}

/* ---- The layout: DIR/NAME.msl is the current entry, DIR/NAME.msl.~N~ the
 * N-th version kept (util's numbered backups of NAME.msl), DIR/.NAME.msl.lock
 * the name's lock. Nothing outside this file builds or parses these names. */

int tow_store_label(const char *name, char *buf, size_t size)
{
    return (size_t)snprintf(buf, size, "%s.msl", name) < size ? 0 : -1;
}

/* The file name of version number of name. 0, or -1 when it does not fit. */
static int version_file(const char *name, long number, char *buf, size_t size)
{
    int n = number == TOW_STORE_CURRENT ? snprintf(buf, size, "%s.msl", name)
                                        : snprintf(buf, size, "%s.msl.~%ld~", name, number);
    return n >= 0 && (size_t)n < size ? 0 : -1;
}

/* dir without its trailing slashes ("subs/" + "/" reads badly). */
static size_t folder_length(const char *dir)
{
    size_t dlen = strlen(dir);
    while (dlen > 1 && dir[dlen - 1] == '/')
        dlen--;
    return dlen;
}

static int version_path(const char *dir, const char *name, long number, char *buf, size_t size)
{
    char file[TOW_STORE_NAME_MAX + 32];
    if (version_file(name, number, file, sizeof file) != 0)
        return -1;
    int n = snprintf(buf, size, "%.*s/%s", (int)folder_length(dir), dir, file);
    return n >= 0 && (size_t)n < size ? 0 : -1;
}

long tow_store_version_of(const char *file, const char *name)
{
    char current[TOW_STORE_NAME_MAX + 8];
    if (tow_store_label(name, current, sizeof current) != 0)
        return -1;
    return tow_backup_number(file, current);
}

static int by_number(const void *pa, const void *pb)
{
    const tow_store_version *a = pa, *b = pb;
    if ((a->number == TOW_STORE_CURRENT) != (b->number == TOW_STORE_CURRENT))
        return a->number == TOW_STORE_CURRENT ? 1 : -1;    /* the current entry last */
    return a->number < b->number ? -1 : a->number > b->number;
}

int tow_store_versions(const char *dir, const char *name, tow_store_version **out,
                       tow_diag_list *diag)
{
    *out = NULL;
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    DIR *d = dfd >= 0 ? fdopendir(dfd) : NULL;
    if (!d) {
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "cannot read the submissions folder: %s",
                     strerror(errno));
        if (dfd >= 0)
            close(dfd);
        return -1;
    }
    int count = 0, cap = 0, rc = 0;
    tow_store_version *v = NULL;
    struct dirent *e;
    while ((e = readdir(d))) {
        long k = tow_store_version_of(e->d_name, name);
        struct stat st;
        if (k < 0 || strlen(e->d_name) >= sizeof v->file ||
            fstatat(dfd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
            continue;
        if (count == cap) {
            int ncap = cap ? 2 * cap : 8;
            tow_store_version *p = realloc(v, (size_t)ncap * sizeof *p);
            if (!p) {
                rc = -1;
                break;
            }
            v = p;
            cap = ncap;
        }
        tow_store_version *x = &v[count++];
        memset(x, 0, sizeof *x);
        memcpy(x->file, e->d_name, strlen(e->d_name) + 1);    /* fits: checked above */
        x->number = k;
        x->stored = st.st_mtime;
        x->bytes = (long)st.st_size;
    }
    closedir(d);
    if (rc != 0) {
        free(v);
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "out of memory listing %s's versions", name);
        return -1;
    }
    if (count > 1)
        qsort(v, (size_t)count, sizeof *v, by_number);
    *out = v;
    return count;
}

int tow_store_read(const char *dir, const char *name, long number, char **text, long *length,
                   tow_diag_list *diag)
{
    *text = NULL;
    *length = 0;
    char path[4400], err[256];
    struct stat st;
    if (number < 0 || version_path(dir, name, number, path, sizeof path) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "%s has no version %ld", name, number);
        return -1;
    }
    if (lstat(path, &st) != 0 || !S_ISREG(st.st_mode)) {
        if (number == TOW_STORE_CURRENT)
            tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "%s has no current entry stored", name);
        else
            tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "%s has no version %ld stored", name,
                         number);
        return -1;
    }
    if (tow_read_file(path, TOW_MSL_MAX_FILE_BYTES, text, length, err, sizeof err) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot read: %s", err);
        *text = NULL;
        return -1;
    }
    return 0;
}

/* ---- Storing ---- */

int tow_store_submission(const char *dir, const char *name, const char *text, long length,
                         tow_store_result *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    if (!tow_store_name_valid(name)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "'%s' is not a submission name (1 to %d "
                     "letters, digits, '_', '-', '.', not starting with '.')", name ? name : "",
                     TOW_STORE_NAME_MAX);
        return -1;
    }
    size_t dlen = folder_length(dir);
    if (version_path(dir, name, TOW_STORE_CURRENT, out->path, sizeof out->path) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "path too long");
        return -1;
    }
    char folder[4200], lockname[TOW_STORE_NAME_MAX + 16];
    snprintf(folder, sizeof folder, "%.*s", (int)dlen, dir);
    snprintf(lockname, sizeof lockname, ".%s.msl.lock", name);
    int dfd = open(folder, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    int lock = dfd < 0 ? -1
                       : openat(dfd, lockname, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (lock < 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, folder, 0, "cannot %s: %s",
                     dfd < 0 ? "open the submissions folder" : "make its lock file",
                     errno == ENOENT ? "no such folder (create it first)" : strerror(errno));
        if (dfd >= 0)
            close(dfd);
        return -1;
    }
    close(dfd);
    int rc;
    while ((rc = flock(lock, LOCK_EX)) != 0 && errno == EINTR)
        ;
    if (rc != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, folder, 0, "cannot lock %s for %s: %s", lockname,
                     name, strerror(errno));
        close(lock);
        return -1;
    }
    rc = tow_write_file(out->path, text, (size_t)(length > 0 ? length : 0), TOW_REPLACE_BACKUP,
                        out->backup, sizeof out->backup, &out->unchanged, diag);
    close(lock);        /* releases the lock */
    return rc;
}
