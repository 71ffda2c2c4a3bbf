/* outdir.c - writes confined to a folder, and the one atomic writer (tow_util.h).
 *
 * Every file the project writes goes through write_at(): a temporary name
 * in the target's own folder (so rename is atomic), created O_EXCL and
 * O_NOFOLLOW (a planted symlink is never written through), renamed over
 * the target. Readers see the old file or the whole new one. A single file
 * (tow_write_file, a manifest) is flushed with fsync before the rename and
 * its folder after it, so it survives a crash; the many files of an output
 * folder are flushed together, once, by tow_outdir_finish (one syncfs
 * instead of an fsync per file: a 64-entry tournament spent 0.38 s of its
 * 1.2 s waiting on 136 of them), before the manifest that lists them.
 *
 * An output folder is opened once and every later name is resolved
 * relative to its descriptor, one component at a time, so nothing a run
 * writes can land outside it. The folder's manifest records what a run
 * wrote, so the next run removes only files an earlier run made. */
#define _GNU_SOURCE     /* syncfs */
#include "tow_util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define BACKUP_MAX 1000000L     /* numbered backups of one name */
#define MANIFEST_MAX_BYTES (64L * 1024 * 1024)

struct tow_outdir {
    int fd;                     /* the folder (O_DIRECTORY) */
    char *path;                 /* as opened, for messages (owned) */
    char *prefix;               /* "" for the top folder, "sub/" for a subfolder (owned) */
    tow_outdir *top;            /* the folder that keeps the manifest (itself for the top) */
    int dirty;                  /* 1: a rename happened since the last folder fsync */
    /* Manifest, kept by the top folder only. */
    int written_count, written_cap;
    char **written;             /* "name" or "sub/name", in the order written (owned) */
    int sub_count, sub_cap;
    tow_outdir **subs;          /* subfolders opened (owned by the top) */
    int old_count;
    char **old;                 /* the previous run's manifest, as read at open (top only) */
};

/* One path component we are willing to create: not empty, no '/', not "."
 * or "..". */
static int plain_name(const char *name)
{
    return name && *name && !strchr(name, '/') && strcmp(name, ".") && strcmp(name, "..");
}

static int write_all(int fd, const char *data, size_t len)
{
    while (len > 0) {
        ssize_t w = write(fd, data, len);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        data += w;
        len -= (size_t)w;
    }
    return 0;
}

/* The file name a temporary copy of name gets: ".NAME.tmp.PID.N". The
 * leading dot keeps a leftover of a killed run out of globs like *.mot;
 * the pid lets a later run tell whether its writer is still alive. */
static int temp_name(char *buf, size_t size, const char *name)
{
    static unsigned long counter;
    unsigned long k = __atomic_add_fetch(&counter, 1, __ATOMIC_RELAXED);
    return snprintf(buf, size, ".%s.tmp.%ld.%lu", name, (long)getpid(), k) < (int)size ? 0 : -1;
}

/* Is name one of our temporaries whose writer is gone? */
static int stale_temp(const char *name)
{
    const char *t = name[0] == '.' ? strstr(name, ".tmp.") : NULL;
    if (!t)
        return 0;
    char *end;
    long pid = strtol(t + 5, &end, 10);
    if (end == t + 5 || *end != '.' || pid <= 0)
        return 0;
    return pid != (long)getpid() && kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

static int keep_backup(int dfd, const char *name, char *kept, size_t size);

/* The atomic write itself, in folder dfd. show is the path for messages.
 * durable: 1 flushes the data before the rename and the folder after it;
 * 0 leaves both to the caller (tow_outdir_finish). */
static int write_at(int dfd, const char *name, const char *show, const void *data, size_t len,
                    int durable, tow_diag_list *diag)
{
    char tmp[512];
    if (!plain_name(name) || strlen(name) > 255 || temp_name(tmp, sizeof tmp, name) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "not a file name we can write");
        return -1;
    }
    struct stat st;
    if (fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISREG(st.st_mode)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "%s; nothing written (remove it, or write "
                     "elsewhere)", S_ISLNK(st.st_mode) ? "is a symbolic link, which is never "
                     "written through" : "exists and is not a regular file");
        return -1;
    }
    /* 0666: the permissions of a plain new file, after the user's umask. */
    int fd = openat(dfd, tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) {
        int saved = errno;
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "cannot create a file here: %s",
                     strerror(saved));
        errno = saved;      /* the caller may tell a full disk (ENOSPC) from the rest */
        return -1;
    }
    int bad = write_all(fd, data, len) != 0 || (durable && fsync(fd) != 0 && errno != EINVAL);
    int saved = errno;
    if (close(fd) != 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    if (bad || renameat(dfd, tmp, dfd, name) != 0) {
        if (!bad)
            saved = errno;
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "cannot write: %s", strerror(saved));
        unlinkat(dfd, tmp, 0);
        errno = saved;
        return -1;
    }
    if (durable)
        fsync(dfd);     /* make the rename durable; a folder that cannot be synced is not an error */
    return 0;
}

/* ---- Output folders ------------------------------------------------------- */

static tow_outdir *outdir_new(int fd, const char *path, const char *prefix, tow_outdir *top)
{
    tow_outdir *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    d->fd = fd;
    d->path = strdup(path);
    d->prefix = strdup(prefix);
    d->top = top ? top : d;
    if (!d->path || !d->prefix) {
        free(d->path);
        free(d->prefix);
        free(d);
        return NULL;
    }
    return d;
}

static int push_name(char ***list, int *count, int *cap, char *s)
{
    if (!s)
        return -1;
    if (*count == *cap) {
        int n = *cap ? 2 * *cap : 64;
        char **p = realloc(*list, (size_t)n * sizeof *p);
        if (!p) {
            free(s);
            return -1;
        }
        *list = p;
        *cap = n;
    }
    (*list)[(*count)++] = s;
    return 0;
}

/* The entries of the manifest in folder fd (none when there is none). */
static void read_manifest(int fd, char ***list, int *count)
{
    *list = NULL;
    *count = 0;
    int mfd = openat(fd, TOW_OUTDIR_MANIFEST, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (mfd < 0)
        return;
    struct stat st;
    char *text = NULL;
    size_t used = 0;
    if (fstat(mfd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size < MANIFEST_MAX_BYTES)
        text = malloc((size_t)st.st_size + 1);
    while (text && used < (size_t)st.st_size) {
        ssize_t r = read(mfd, text + used, (size_t)st.st_size - used);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        used += (size_t)r;
    }
    close(mfd);
    if (!text)
        return;
    text[used] = '\0';
    int cap = 0;
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save))
        if (line[0] != '#' && push_name(list, count, &cap, strdup(line)) != 0)
            break;
    free(text);
}

static int listed(char *const *list, int count, const char *entry)
{
    for (int i = 0; i < count; i++)
        if (!strcmp(list[i], entry))
            return 1;
    return 0;
}

int tow_make_dirs(const char *path, char *failed, size_t size)
{
    char buf[4096];
    if (size)
        failed[0] = '\0';
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
        errno = ENAMETOOLONG;
        return -1;
    }
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || !*p) {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) && errno != EEXIST) {
                int e = errno;
                snprintf(failed, size, "%s", buf);
                errno = e;
                return -1;
            }
            *p = c;
            if (!c)
                break;
        }
    }
    struct stat st;
    if (stat(path, &st) || !S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

tow_outdir *tow_outdir_open(const char *path, int create, tow_diag_list *diag)
{
    if (create && mkdir(path, 0777) != 0 && errno != EEXIST) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot create the output folder: %s",
                     strerror(errno));
        return NULL;
    }
    int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot open the output folder: %s",
                     errno == ENOTDIR ? "it is not a folder" : strerror(errno));
        return NULL;
    }
    tow_outdir *d = outdir_new(fd, path, "", NULL);
    if (!d) {
        close(fd);
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "out of memory");
        return NULL;
    }
    read_manifest(fd, &d->old, &d->old_count);
    return d;
}

tow_outdir *tow_outdir_sub(tow_outdir *parent, const char *name, tow_diag_list *diag)
{
    char show[4096];
    snprintf(show, sizeof show, "%s/%s", parent->path, name ? name : "");
    if (!plain_name(name)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "not a folder name");
        return NULL;
    }
    if (mkdirat(parent->fd, name, 0777) != 0 && errno != EEXIST) {
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "cannot create: %s", strerror(errno));
        return NULL;
    }
    int fd = openat(parent->fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        struct stat st;
        int link = fstatat(parent->fd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode);
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "%s; nothing is written outside the output "
                     "folder (remove it, or choose another output folder)",
                     link ? "is a symbolic link" : errno == ENOTDIR ? "is not a folder"
                                                                    : strerror(errno));
        return NULL;
    }
    char prefix[4096];
    snprintf(prefix, sizeof prefix, "%s%s/", parent->prefix, name);
    tow_outdir *top = parent->top;
    tow_outdir *d = outdir_new(fd, show, prefix, top);
    if (d && top->sub_count == top->sub_cap) {
        int n = top->sub_cap ? 2 * top->sub_cap : 4;
        tow_outdir **p = realloc(top->subs, (size_t)n * sizeof *p);
        if (p) {
            top->subs = p;
            top->sub_cap = n;
        }
    }
    if (d && top->sub_count < top->sub_cap) {
        top->subs[top->sub_count++] = d;
    } else {
        if (d) {
            free(d->path);
            free(d->prefix);
            free(d);
        }
        close(fd);
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "out of memory");
        return NULL;
    }
    return d;
}

const char *tow_outdir_path(const tow_outdir *d)
{
    return d->path;
}

int tow_outdir_write(tow_outdir *d, const char *name, const void *data, size_t len,
                     tow_diag_list *diag)
{
    char show[4096];
    snprintf(show, sizeof show, "%s/%s", d->path, name ? name : "");
    size_t n = strlen(d->prefix) + strlen(name) + 1;
    char *entry = malloc(n);
    if (!entry) {
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "out of memory");
        return -1;
    }
    snprintf(entry, n, "%s%s", d->prefix, name);
    /* A file this folder's earlier runs did not make is the user's: it is
     * kept as NAME.~N~ before ours takes its name. */
    struct stat st;
    char kept[600] = "";
    if (plain_name(name) && fstatat(d->fd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 &&
        S_ISREG(st.st_mode) && !listed(d->top->old, d->top->old_count, entry) &&
        !tow_outdir_wrote(d, name)) {
        if (keep_backup(d->fd, name, kept, sizeof kept) != 0) {
            tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "exists and was not made by tow; it "
                         "cannot be kept as a backup (%s), so nothing was written", strerror(errno));
            free(entry);
            return -1;
        }
        tow_diag_add(diag, TOW_DIAG_WARNING, show, 0, "was not made by an earlier run: kept "
                     "as %s/%s", d->path, kept);
    }
    /* The folder is synced once at the end (tow_outdir_finish), not per
     * file: a league writes thousands of motion files. */
    if (write_at(d->fd, name, show, data, len, 0, diag) != 0) {
        if (kept[0])
            unlinkat(d->fd, kept, 0);
        free(entry);
        return -1;
    }
    d->dirty = 1;
    if (tow_outdir_wrote(d, name)) {
        free(entry);
        return 0;
    }
    tow_outdir *top = d->top;
    if (push_name(&top->written, &top->written_count, &top->written_cap, entry) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, show, 0, "out of memory");
        return -1;
    }
    return 0;
}

int tow_outdir_wrote(const tow_outdir *d, const char *name)
{
    const tow_outdir *top = d->top;
    size_t lp = strlen(d->prefix);
    for (int i = 0; i < top->written_count; i++) {
        const char *w = top->written[i];
        if (!strncmp(w, d->prefix, lp) && !strcmp(w + lp, name))
            return 1;
    }
    return 0;
}

static int top_wrote(const tow_outdir *top, const char *entry)
{
    for (int i = 0; i < top->written_count; i++)
        if (!strcmp(top->written[i], entry))
            return 1;
    return 0;
}

/* Remove entry ("name" or "sub/name") of an earlier manifest: only a
 * regular file, reached one component at a time without following links. */
static void remove_entry(int topfd, const char *entry)
{
    const char *slash = strrchr(entry, '/');
    int dfd = topfd;
    if (slash) {
        char sub[4096];
        size_t n = (size_t)(slash - entry);
        if (n >= sizeof sub)
            return;
        memcpy(sub, entry, n);
        sub[n] = '\0';
        if (strchr(sub, '/') || !plain_name(sub))
            return;     /* we never write deeper than one subfolder */
        dfd = openat(topfd, sub, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (dfd < 0)
            return;
    }
    const char *name = slash ? slash + 1 : entry;
    struct stat st;
    if (plain_name(name) && strcmp(name, TOW_OUTDIR_MANIFEST) &&
        fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode))
        unlinkat(dfd, name, 0);
    if (dfd != topfd)
        close(dfd);
}

/* Temporaries of a killed run of ours in one folder: how many removed. */
static int remove_stale_temps(int dfd)
{
    int fd = dup(dfd);
    DIR *dir = fd >= 0 ? fdopendir(fd) : NULL;
    if (!dir) {
        if (fd >= 0)
            close(fd);
        return 0;
    }
    rewinddir(dir);
    struct dirent *e;
    int removed = 0;
    while ((e = readdir(dir))) {
        struct stat st;
        if (stale_temp(e->d_name) && fstatat(dfd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 &&
            S_ISREG(st.st_mode) && unlinkat(dfd, e->d_name, 0) == 0)
            removed++;
    }
    closedir(dir);
    return removed;
}

int tow_remove_stale_temps(const char *folder)
{
    int dfd = open(folder, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0)
        return 0;
    int removed = remove_stale_temps(dfd);
    close(dfd);
    return removed;
}

int tow_outdir_keep_earlier(tow_outdir *d)
{
    tow_outdir *top = d->top;
    for (int i = 0; i < top->old_count; i++) {
        struct stat st;
        if (top_wrote(top, top->old[i]) ||
            fstatat(top->fd, top->old[i], &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
            continue;
        if (push_name(&top->written, &top->written_count, &top->written_cap,
                      strdup(top->old[i])) != 0)
            return -1;
    }
    return 0;
}

int tow_outdir_finish(tow_outdir *d, tow_diag_list *diag)
{
    tow_outdir *top = d->top;
    /* What the previous run made and this one did not make again. */
    for (int i = 0; i < top->old_count; i++)
        if (!top_wrote(top, top->old[i]))
            remove_entry(top->fd, top->old[i]);
    remove_stale_temps(top->fd);
    for (int i = 0; i < top->sub_count; i++)
        remove_stale_temps(top->subs[i]->fd);
    /* Every file this run wrote, and the renames, reach the disk before
     * the manifest that lists them (write_at with durable = 0 did not
     * flush them one by one). */
    if (syncfs(top->fd) != 0)
        sync();
    for (int i = 0; i < top->sub_count; i++)
        if (top->subs[i]->dirty)
            fsync(top->subs[i]->fd);
    tow_strbuf b = {0};
    tow_strbuf_puts(&b, "# files written by the last tow run into this folder; the next run\n"
                        "# removes those it does not write again, and nothing else\n");
    for (int i = 0; i < top->written_count; i++) {
        tow_strbuf_puts(&b, top->written[i]);
        tow_strbuf_puts(&b, "\n");
    }
    char *text = tow_strbuf_finish(&b);
    if (!text) {
        tow_diag_add(diag, TOW_DIAG_ERROR, top->path, 0, "out of memory");
        return -1;
    }
    char show[4096];
    snprintf(show, sizeof show, "%s/%s", top->path, TOW_OUTDIR_MANIFEST);
    int rc = write_at(top->fd, TOW_OUTDIR_MANIFEST, show, text, strlen(text), 1, diag);
    free(text);
    top->dirty = 0;
    return rc;
}

void tow_outdir_close(tow_outdir *d)
{
    if (!d || d->top != d)
        return;     /* subfolders are closed with their top folder */
    for (int i = 0; i < d->sub_count; i++) {
        tow_outdir *s = d->subs[i];
        if (s->dirty)
            fsync(s->fd);
        close(s->fd);
        free(s->path);
        free(s->prefix);
        free(s);
    }
    if (d->dirty)
        fsync(d->fd);
    close(d->fd);
    for (int i = 0; i < d->written_count; i++)
        free(d->written[i]);
    free(d->written);
    for (int i = 0; i < d->old_count; i++)
        free(d->old[i]);
    free(d->old);
    free(d->subs);
    free(d->path);
    free(d->prefix);
    free(d);
}

/* ---- One file the user named ----------------------------------------------- */

/* Does the file name in dfd hold exactly these bytes? */
static int same_bytes(int dfd, const char *name, const void *data, size_t len)
{
    int fd = openat(dfd, name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return 0;
    struct stat st;
    int same = fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && (size_t)st.st_size == len;
    char buf[65536];
    size_t off = 0;
    while (same && off < len) {
        size_t want = len - off < sizeof buf ? len - off : sizeof buf;
        ssize_t r = read(fd, buf, want);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0 || memcmp(buf, (const char *)data + off, (size_t)r)) {
            same = 0;
            break;
        }
        off += (size_t)r;
    }
    close(fd);
    return same;
}

long tow_backup_number(const char *file, const char *name)
{
    size_t n = strlen(name);
    if (strncmp(file, name, n))
        return -1;
    const char *rest = file + n;
    if (!*rest)
        return 0;
    if (strncmp(rest, ".~", 2))
        return -1;
    char *end;
    long k = strtol(rest + 2, &end, 10);
    return end != rest + 2 && k > 0 && !strcmp(end, "~") ? k : -1;
}

/* Highest N of an existing NAME.~N~ in dfd, 0 when none. */
static long last_backup(int dfd, const char *name)
{
    int fd = dup(dfd);
    DIR *dir = fd >= 0 ? fdopendir(fd) : NULL;
    if (!dir) {
        if (fd >= 0)
            close(fd);
        return 0;
    }
    rewinddir(dir);
    long best = 0;
    struct dirent *e;
    while ((e = readdir(dir))) {
        long k = tow_backup_number(e->d_name, name);
        if (k > best)
            best = k;
    }
    closedir(dir);
    return best;
}

/* Hard-link name to the next free NAME.~N~ in dfd (written to kept). The
 * old bytes keep a name and name exists at every instant. Another writer
 * may take the same number at the same time: linkat fails with EEXIST
 * then, and the next is tried. 0, or -1 with errno set. */
static int keep_backup(int dfd, const char *name, char *kept, size_t size)
{
    for (long k = last_backup(dfd, name) + 1; k <= BACKUP_MAX; k++) {
        snprintf(kept, size, "%s.~%ld~", name, k);
        if (linkat(dfd, name, dfd, kept, 0) == 0)
            return 0;
        if (errno != EEXIST)
            break;
    }
    kept[0] = '\0';
    return -1;
}

int tow_write_file(const char *path, const void *data, size_t len, tow_replace_policy policy,
                   char *backup, size_t backup_size, int *unchanged, tow_diag_list *diag)
{
    if (backup && backup_size)
        backup[0] = '\0';
    if (unchanged)
        *unchanged = 0;
    char dir[4096];
    const char *slash = strrchr(path, '/');
    const char *name = slash ? slash + 1 : path;
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else if ((size_t)(slash - path) >= sizeof dir) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "path too long");
        return -1;
    } else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    if (!plain_name(name)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "not a file name (it names a folder)");
        return -1;
    }
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot write into '%s': %s", dir,
                     errno == ENOENT ? "no such folder (create it first)" : strerror(errno));
        return -1;
    }
    struct stat st;
    int exists = fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0;
    if (exists && !S_ISREG(st.st_mode)) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "%s; nothing written",
                     S_ISLNK(st.st_mode) ? "is a symbolic link (write to the file it points "
                     "to by its own name)" : "exists and is not a regular file");
        close(dfd);
        return -1;
    }
    if (exists && same_bytes(dfd, name, data, len)) {
        if (unchanged)
            *unchanged = 1;
        close(dfd);
        return 0;
    }
    if (exists && policy == TOW_REPLACE_REFUSE) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "exists; nothing written (use --force to "
                     "replace it, or give another name)");
        close(dfd);
        return -1;
    }
    char kept[4096] = "";
    if (exists && policy == TOW_REPLACE_BACKUP) {
        if (keep_backup(dfd, name, kept, sizeof kept) != 0) {
            int saved = errno;
            tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot keep the existing file as a "
                         "backup: %s; nothing written", strerror(saved));
            close(dfd);
            errno = saved;
            return -1;
        }
    }
    int rc = write_at(dfd, name, path, data, len, 1, diag);
    int saved = errno;      /* a failure's errno, kept for the caller (ENOSPC) */
    if (rc != 0 && kept[0])
        unlinkat(dfd, kept, 0);     /* the old file still has its name */
    if (rc == 0 && kept[0] && backup && backup_size)
        snprintf(backup, backup_size, "%s%s%s", slash ? dir : "",
                 !slash || slash == path ? "" : "/", kept);
    close(dfd);
    if (rc != 0)
        errno = saved;
    return rc;
}
