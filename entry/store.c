/* store.c - keeping a submission (tow_entry.h).
 *
 * `tow submit` and `tow serve` store through here, so a submission is kept
 * the same way whichever door it came through: atomically (util's writer),
 * never losing an earlier version (numbered backups, NAME.msl.~N~).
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

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/file.h>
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
    size_t dlen = strlen(dir);
    while (dlen > 1 && dir[dlen - 1] == '/')   /* "subs/" + "/" reads badly */
        dlen--;
    if ((size_t)snprintf(out->path, sizeof out->path, "%.*s/%s.msl", (int)dlen, dir, name) >=
        sizeof out->path) {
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
