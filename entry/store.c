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

/* One name found by the listing, before it is looked at. */
typedef struct {
    long number;                /* its version number */
    char file[TOW_STORE_NAME_MAX + 32]; /* its file name */
} found_name;

static int by_found_number(const void *pa, const void *pb)
{
    const found_name *a = pa, *b = pb;
    if ((a->number == TOW_STORE_CURRENT) != (b->number == TOW_STORE_CURRENT))
        return a->number == TOW_STORE_CURRENT ? 1 : -1;    /* the current entry last */
    return a->number < b->number ? -1 : a->number > b->number;
}

/* What a stat says of a listed version; 0, or -1 when it is gone meanwhile
 * (archived, or replaced) or no longer a regular file. */
static int stat_version(int dfd, const found_name *x, tow_store_version *y)
{
    struct stat st;
    if (fstatat(dfd, x->file, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
        return -1;
    memcpy(y->file, x->file, sizeof y->file);
    y->number = x->number;
    y->stored = st.st_mtim.tv_sec;
    y->stored_ns = st.st_mtim.tv_nsec;
    y->inode = (unsigned long)st.st_ino;
    y->bytes = (long)st.st_size;
    return 0;
}

/* The listing: every name of name's versions read from the folder (the
 * kind of file from readdir where the file system says it, so a name is
 * counted without a stat), in the store's order; then only the versions
 * from offset (counted from the newest) to offset + limit are looked at
 * (stat: time, size, inode), and the page is in the store's order too.
 * current (may be NULL) gets the current entry, on the page or not, from
 * the same read of the folder; its number is -1 when there is none. */
static int list_versions(const char *dir, const char *name, int offset, int limit,
                         tow_store_version **out, int *total, tow_store_version *current,
                         tow_diag_list *diag)
{
    *out = NULL;
    if (total)
        *total = 0;
    if (current) {
        memset(current, 0, sizeof *current);
        current->number = -1;
    }
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    int lfd = dfd >= 0 ? dup(dfd) : -1;
    DIR *d = lfd >= 0 ? fdopendir(lfd) : NULL;
    if (!d) {
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "cannot read the submissions folder: %s",
                     strerror(errno));
        if (lfd >= 0)
            close(lfd);
        if (dfd >= 0)
            close(dfd);
        return -1;
    }
    int count = 0, cap = 0, rc = 0;
    found_name *f = NULL;
    struct dirent *e;
    while ((e = readdir(d))) {
        long k = tow_store_version_of(e->d_name, name);
        if (k < 0 || strlen(e->d_name) >= sizeof f->file)
            continue;
        if (e->d_type != DT_REG && e->d_type != DT_UNKNOWN)
            continue;           /* a symbolic link or folder of such a name is no version */
        struct stat st;
        if (e->d_type == DT_UNKNOWN &&
            (fstatat(dfd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode)))
            continue;
        if (count == cap) {
            int ncap = cap ? 2 * cap : 8;
            found_name *p = realloc(f, (size_t)ncap * sizeof *p);
            if (!p) {
                rc = -1;
                break;
            }
            f = p;
            cap = ncap;
        }
        f[count].number = k;
        memcpy(f[count].file, e->d_name, strlen(e->d_name) + 1);    /* fits: checked above */
        count++;
    }
    closedir(d);
    if (rc == 0 && count > 1)
        qsort(f, (size_t)count, sizeof *f, by_found_number);
    /* The page: newest first from offset, so in the store's order the
     * items [count - offset - n, count - offset). */
    if (offset < 0 || offset > count)
        offset = offset < 0 ? 0 : count;
    int n = count - offset;
    if (limit >= 0 && n > limit)
        n = limit;
    int first = count - offset - n;
    tow_store_version *v = rc == 0 ? calloc((size_t)n + 1, sizeof *v) : NULL;
    int got = 0;
    for (int i = 0; v && i < n; i++)
        if (stat_version(dfd, &f[first + i], &v[got]) == 0)
            got++;              /* else gone meanwhile: not on the page */
    /* The current entry sorts last: the page's newest when the page starts
     * at the newest (looked at above), else one stat more. */
    if (v && current && count > 0 && f[count - 1].number == TOW_STORE_CURRENT) {
        if (offset > 0 || n == 0)
            (void)stat_version(dfd, &f[count - 1], current); /* gone: stays -1 */
        else if (got > 0 && v[got - 1].number == TOW_STORE_CURRENT)
            *current = v[got - 1];
    }
    close(dfd);
    free(f);
    if (!v) {
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "out of memory listing %s's versions", name);
        return -1;
    }
    if (total)
        *total = count;
    *out = v;
    return got;
}

int tow_store_versions(const char *dir, const char *name, tow_store_version **out,
                       tow_diag_list *diag)
{
    return list_versions(dir, name, 0, -1, out, NULL, NULL, diag);
}

int tow_store_versions_page(const char *dir, const char *name, int offset, int limit,
                            tow_store_version **out, int *total, tow_store_version *current,
                            tow_diag_list *diag)
{
    return list_versions(dir, name, offset, limit < 0 ? 0 : limit, out, total, current, diag);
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

static int full_errno(int e)
{
    return e == ENOSPC || e == EDQUOT;
}

/* The name's lock, taken (DIR/.NAME.msl.lock, made once and kept): its
 * descriptor (close it to release), or -1 with the reason in diag. */
static int lock_name(const char *dir, const char *name, int *disk_full, tow_diag_list *diag)
{
    char folder[4200], lockname[TOW_STORE_NAME_MAX + 16];
    snprintf(folder, sizeof folder, "%.*s", (int)folder_length(dir), dir);
    snprintf(lockname, sizeof lockname, ".%s.msl.lock", name);
    int dfd = open(folder, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    int lock = dfd < 0 ? -1
                       : openat(dfd, lockname, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (lock < 0) {
        if (disk_full)
            *disk_full = full_errno(errno);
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
    return lock;
}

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
    if (version_path(dir, name, TOW_STORE_CURRENT, out->path, sizeof out->path) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "path too long");
        return -1;
    }
    int lock = lock_name(dir, name, &out->disk_full, diag);
    if (lock < 0)
        return -1;
    errno = 0;
    int rc = tow_write_file(out->path, text, (size_t)(length > 0 ? length : 0), TOW_REPLACE_BACKUP,
                            out->backup, sizeof out->backup, &out->unchanged, diag);
    if (rc != 0)
        out->disk_full = full_errno(errno);     /* tow_write_file keeps the failure's errno */
    close(lock);        /* releases the lock */
    return rc;
}

/* ---- The quota: old versions moved to the archive ---- */

/* Move file from the folder dfd into the archive afd under its own name,
 * or NAME.~K~ after it when the archive has one already: link then unlink,
 * so nothing is ever replaced and the bytes always have a name. 0, or -1
 * (errno). */
static int move_to_archive(int dfd, int afd, const char *file)
{
    char target[TOW_STORE_NAME_MAX + 64];
    for (int k = 0; k < 1000; k++) {
        if (k == 0)
            snprintf(target, sizeof target, "%s", file);
        else
            snprintf(target, sizeof target, "%s.~%d~", file, k);
        if (linkat(dfd, file, afd, target, 0) == 0)
            return unlinkat(dfd, file, 0);
        if (errno != EEXIST)
            return -1;
    }
    errno = EEXIST;
    return -1;
}

int tow_store_archive(const char *dir, const char *name, int keep, int *disk_full,
                      tow_diag_list *diag)
{
    if (disk_full)
        *disk_full = 0;
    if (keep <= 0)
        return 0;
    if (keep < 2) {
        tow_diag_add(diag, TOW_DIAG_ERROR, dir, 0, "a quota keeps at least 2 versions (the "
                     "current entry and the newest kept one), not %d", keep);
        return -1;
    }
    int lock = lock_name(dir, name, disk_full, diag);
    if (lock < 0)
        return -1;
    /* The versions past the keep newest, oldest first (the current entry is
     * the newest, so never one of them). */
    tow_store_version *v;
    int n = list_versions(dir, name, keep, -1, &v, NULL, NULL, diag);
    int moved = 0;
    if (n > 0) {
        char folder[4200];
        snprintf(folder, sizeof folder, "%.*s", (int)folder_length(dir), dir);
        int dfd = open(folder, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dfd >= 0 && mkdirat(dfd, TOW_STORE_ARCHIVE, 0777) != 0 && errno != EEXIST)
            moved = -1;
        int afd = dfd < 0 || moved < 0
                      ? -1
                      : openat(dfd, TOW_STORE_ARCHIVE, O_RDONLY | O_DIRECTORY | O_NOFOLLOW |
                                                           O_CLOEXEC);
        if (afd < 0) {
            if (disk_full)
                *disk_full = full_errno(errno);
            tow_diag_add(diag, TOW_DIAG_ERROR, folder, 0, "cannot make the archive folder "
                         "%s/%s: %s", folder, TOW_STORE_ARCHIVE, strerror(errno));
            moved = -1;
        }
        for (int i = 0; afd >= 0 && i < n; i++) {
            if (v[i].number == TOW_STORE_CURRENT)
                break;
            if (move_to_archive(dfd, afd, v[i].file) != 0) {
                if (disk_full)
                    *disk_full = full_errno(errno);
                tow_diag_add(diag, TOW_DIAG_ERROR, folder, 0, "cannot move %s into %s/: %s",
                             v[i].file, TOW_STORE_ARCHIVE, strerror(errno));
                moved = -1;
                break;
            }
            moved++;
        }
        if (afd >= 0) {
            if (moved > 0) {
                fsync(afd);
                fsync(dfd);
            }
            close(afd);
        }
        if (dfd >= 0)
            close(dfd);
    } else if (n < 0) {
        moved = -1;
    }
    free(v);
    close(lock);
    return moved;
}
