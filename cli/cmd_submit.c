/* cmd_submit.c - `tow submit ENTRY.msl --to DIR [--as NAME]`: the student's way in.
 *
 * The entry is read once into memory; those very bytes are checked and,
 * when legal, stored, so nothing can change between the check and the copy.
 * The store is atomic (temporary file in DIR, fsync, rename) and never loses
 * an earlier submission: the previous NAME.msl is kept as NAME.msl.~N~
 * (numbered backups, as GNU cp --backup=numbered) before the new one takes
 * its name. The SHA-256 printed lets student and instructor compare what
 * was stored. Exit 0 stored (or unchanged), 1 refused (breaks a rule, or
 * not self-contained), 2 unreadable or a wrong call or a failed write. */
#include "check_report.h"
#include "commands.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <nettle/sha2.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define PROG "tow submit"
#define NAME_MAX_CHARS 100      /* longest submission name (without .msl) */
#define BACKUP_MAX 1000000      /* numbered backups per name */

/* ---- Reading the entry ---------------------------------------------------------------- */

/* Whole file into memory, at most TOW_MSL_MAX_FILE_BYTES (the reader's own
 * limit). Returns 0, or -1 after printing why. */
static int slurp(const char *path, char **text, long *length)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, PROG ": cannot open %s: %s\n", path, strerror(errno));
        return -1;
    }
    char *buf = malloc(TOW_MSL_MAX_FILE_BYTES + 1);
    size_t n = buf ? fread(buf, 1, TOW_MSL_MAX_FILE_BYTES + 1, f) : 0;
    int failed = !buf || ferror(f);
    fclose(f);
    if (failed || n > (size_t)TOW_MSL_MAX_FILE_BYTES) {
        fprintf(stderr, PROG ": cannot read %s: %s\n", path,
                !buf ? "out of memory" : failed ? "read error" : "larger than the reader's limit");
        free(buf);
        return -1;
    }
    buf[n] = '\0';
    *text = buf;
    *length = (long)n;
    return 0;
}

/* ---- Names ---------------------------------------------------------------------------------- */

static int name_char(char ch)
{
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
           ch == '_' || ch == '-' || ch == '.';
}

/* The submission name: --as NAME must already be clean (the student chose
 * it, so refuse rather than store under a name they did not ask for); a
 * name taken from the file is cleaned (other bytes become '_'). A trailing
 * ".msl" is dropped; a leading '.' is never allowed (hidden files, ".."). */
static int submission_name(const char *as, const char *entry, char *out, size_t size)
{
    const char *src = as;
    if (!src) {
        src = strrchr(entry, '/');
        src = src ? src + 1 : entry;
    }
    size_t n = strlen(src);
    if (n > 4 && !strcmp(src + n - 4, ".msl"))
        n -= 4;
    if (n == 0 || n > NAME_MAX_CHARS || n + 1 > size) {
        fprintf(stderr, PROG ": submission name must have 1 to %d characters\n",
                NAME_MAX_CHARS);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        char ch = src[i];
        int ok = name_char(ch) && !(i == 0 && ch == '.');
        if (!ok && as) {
            fprintf(stderr, PROG ": --as %s: a name may use letters, digits, '_', '-' and "
                            "'.' (not first)\n", as);
            return -1;
        }
        out[i] = ok ? ch : '_';
    }
    out[n] = '\0';
    return 0;
}

/* ---- Storing ------------------------------------------------------------------------------------ */

static void sha256_hex(const char *data, size_t len, char hex[2 * SHA256_DIGEST_SIZE + 1])
{
    struct sha256_ctx ctx;
    uint8_t digest[SHA256_DIGEST_SIZE];
    sha256_init(&ctx);
    sha256_update(&ctx, len, (const uint8_t *)data);
    sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
    for (int i = 0; i < SHA256_DIGEST_SIZE; i++)
        snprintf(hex + 2 * i, 3, "%02x", digest[i]);
}

/* Does path hold exactly these bytes? (-1: cannot tell) */
static int same_content(const char *path, const char *data, long len)
{
    char *old;
    long old_len;
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    fclose(f);
    if (slurp(path, &old, &old_len) < 0)
        return -1;
    int same = old_len == len && !memcmp(old, data, (size_t)len);
    free(old);
    return same;
}

/* Highest N of an existing NAME.msl.~N~ in dir, 0 when none. */
static long last_backup(const char *dir, const char *file)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    size_t n = strlen(file);
    long best = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *s = e->d_name;
        if (strncmp(s, file, n) || strncmp(s + n, ".~", 2))
            continue;
        char *end;
        long k = strtol(s + n + 2, &end, 10);
        if (k > best && end != s + n + 2 && !strcmp(end, "~"))
            best = k;
    }
    closedir(d);
    return best;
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

/* Write data to a fresh temporary file in dir, flushed to disk, with the
 * permissions a plain new file would get. Returns the open-and-closed
 * file's path in tmp, or -1 after printing why (nothing left behind). */
static int write_temporary(const char *dir, const char *file, const char *data, long len,
                           char *tmp, size_t size)
{
    if (snprintf(tmp, size, "%s/.%s.XXXXXX", dir, file) >= (int)size) {
        fprintf(stderr, PROG ": path too long\n");
        return -1;
    }
    int fd = mkstemp(tmp);
    if (fd < 0) {
        fprintf(stderr, PROG ": cannot create a file in %s: %s\n", dir, strerror(errno));
        return -1;
    }
    mode_t mask = umask(0);
    umask(mask);
    int bad = fchmod(fd, 0666 & ~mask) < 0 || write_all(fd, data, (size_t)len) < 0 ||
              fsync(fd) < 0;
    int saved = errno;
    if (close(fd) < 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    if (bad) {
        fprintf(stderr, PROG ": cannot write %s: %s\n", tmp, strerror(saved));
        unlink(tmp);
        return -1;
    }
    return 0;
}

typedef struct {
    char target[4096];      /* DIR/NAME.msl */
    char backup[4200];      /* DIR/NAME.msl.~N~ when a previous submission was kept, else "" */
    int unchanged;          /* 1: the same bytes were already stored; nothing written */
} store_result;

/* Store data as dir/file: keep an existing one as a numbered backup (a hard
 * link, so NAME.msl exists at every instant), then rename the new file over
 * it. Returns 0, or -1 after printing why (then nothing changed). */
static int store(const char *dir, const char *file, const char *data, long len,
                 store_result *res)
{
    memset(res, 0, sizeof *res);
    size_t dir_len = strlen(dir);
    while (dir_len > 1 && dir[dir_len - 1] == '/') /* "subs/" + "/" reads badly */
        dir_len--;
    if (snprintf(res->target, sizeof res->target, "%.*s/%s", (int)dir_len, dir, file) >=
        (int)sizeof res->target) {
        fprintf(stderr, PROG ": path too long\n");
        return -1;
    }
    struct stat st;
    int exists = lstat(res->target, &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) {
        fprintf(stderr, PROG ": %s exists and is not a regular file; nothing stored\n",
                res->target);
        return -1;
    }
    if (exists && same_content(res->target, data, len) == 1) {
        res->unchanged = 1;
        return 0;
    }
    char tmp[4200];
    if (write_temporary(dir, file, data, len, tmp, sizeof tmp) < 0)
        return -1;
    if (exists) {
        /* Another submit may take the same number at the same time: link
         * fails with EEXIST then, and the next number is tried. */
        int linked = 0;
        for (long k = last_backup(dir, file) + 1; k <= BACKUP_MAX && !linked; k++) {
            snprintf(res->backup, sizeof res->backup, "%s.~%ld~", res->target, k);
            if (link(res->target, res->backup) == 0)
                linked = 1;
            else if (errno != EEXIST)
                break;
        }
        if (!linked) {
            fprintf(stderr, PROG ": cannot keep the previous submission as %s: %s; nothing "
                            "stored\n", res->backup, strerror(errno));
            unlink(tmp);
            return -1;
        }
    }
    if (rename(tmp, res->target) < 0) {
        fprintf(stderr, PROG ": cannot store %s: %s\n", res->target, strerror(errno));
        unlink(tmp);
        if (res->backup[0])
            unlink(res->backup); /* the old file still has its name */
        return -1;
    }
    /* Make the rename itself durable. */
    int dfd = open(dir, O_RDONLY | O_DIRECTORY);
    if (dfd >= 0) {
        fsync(dfd);
        close(dfd);
    }
    return 0;
}

/* ---- The command ---------------------------------------------------------------------------------- */

static void usage(FILE *out)
{
    fprintf(out,
            "usage: tow submit ENTRY.msl --to DIR [--as NAME] [--rules FILE] [--json]\n\n"
            "Check an entry against the class rules and, when it is legal, store it as\n"
            "DIR/NAME.msl (NAME: the file's own name by default). An earlier submission\n"
            "of the same name is kept as NAME.msl.~1~, ~2~, ...; the store is atomic.\n"
            "Prints what was stored and its SHA-256 checksum.\n\n"
            "  --to DIR      the submissions folder (must exist)\n"
            "  --as NAME     store under this name (letters, digits, _ - .)\n"
            "  --rules FILE  rules file (default: constraints/rules.txt beside the program)\n"
            "  --json        print the outcome and the check as one JSON object\n"
            "  --help        this text\n\n"
            "Exit status: 0 stored (or already stored unchanged), 1 refused (the entry\n"
            "breaks a rule, or #includes other files), 2 unreadable entry, wrong call or\n"
            "failed write. Nothing is written unless the exit status is 0.\n");
}

static int print_json(const tow_check_report *r, const char *status, const store_result *res,
                      long len, const char *hex)
{
    json_t *o = json_object();
    int bad = !o;
    bad = bad || json_object_set_new(o, "status", json_string(status));
    if (res) {
        bad = bad || json_object_set_new(o, "stored", json_string(res->target));
        bad = bad || json_object_set_new(o, "bytes", json_integer(len));
        bad = bad || json_object_set_new(o, "sha256", json_string(hex));
        bad = bad || json_object_set_new(o, "backup", res->backup[0]
                                                          ? json_string(res->backup)
                                                          : json_null());
    }
    json_t *check = tow_cli_report_json(r);
    bad = bad || !check || json_object_set_new(o, "check", check);
    bad = bad || json_dumpf(o, stdout, JSON_INDENT(2)) < 0;
    json_decref(o);
    if (!bad)
        fputc('\n', stdout);
    return bad ? -1 : 0;
}

int cmd_submit(int argc, char **argv)
{
    static const struct option opts[] = {
        {"to", required_argument, NULL, 't'},
        {"as", required_argument, NULL, 'a'},
        {"rules", required_argument, NULL, 'r'},
        {"json", no_argument, NULL, 'j'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *to = NULL, *as = NULL, *rules_path = NULL;
    int json = 0, c;
    opterr = 0;
    optind = 1;
    while ((c = getopt_long(argc, argv, "t:a:r:jh", opts, NULL)) != -1) {
        switch (c) {
        case 't': to = optarg; break;
        case 'a': as = optarg; break;
        case 'r': rules_path = optarg; break;
        case 'j': json = 1; break;
        case 'h': usage(stdout); return 0;
        default:
            fprintf(stderr, PROG ": bad option '%s'\n", argv[optind - 1]);
            usage(stderr);
            return 2;
        }
    }
    if (optind != argc - 1 || !to) {
        fprintf(stderr, PROG ": %s\n", optind >= argc ? "no entry given"
                                       : optind < argc - 1 ? "one entry at a time"
                                                           : "--to DIR is required");
        usage(stderr);
        return 2;
    }
    const char *entry = argv[optind];
    char name[NAME_MAX_CHARS + 1], file[NAME_MAX_CHARS + 5];
    struct stat st;
    if (submission_name(as, entry, name, sizeof name) < 0)
        return 2;
    snprintf(file, sizeof file, "%s.msl", name);
    if (stat(to, &st) < 0 || !S_ISDIR(st.st_mode)) {
        /* not created here: a mistyped path must not become a stray folder */
        fprintf(stderr, PROG ": --to %s: no such folder (the instructor's submissions folder; "
                        "check the path, or create it with mkdir)\n", to);
        return 2;
    }

    tow_rules rules;
    if (tow_cli_load_rules(PROG, rules_path, &rules) < 0) {
        tow_rules_free(&rules);
        return 2;
    }
    char *text = NULL;
    long len = 0;
    if (slurp(entry, &text, &len) < 0) {
        tow_rules_free(&rules);
        return 2;
    }
    /* #include resolves beside the entry, as tow check would. */
    char *base = strdup(entry);
    char *slash = base ? strrchr(base, '/') : NULL;
    if (slash)
        *slash = '\0';
    tow_check_report report;
    int status = 0;
    const char *outcome = "stored";
    store_result res;
    char hex[2 * SHA256_DIGEST_SIZE + 1] = "";
    if (!base || tow_check_text(&rules, entry, text, len, slash ? base : ".", &report) < 0) {
        fprintf(stderr, PROG ": out of memory\n");
        free(base);
        free(text);
        tow_rules_free(&rules);
        return 2;
    }
    if (report.read_failed) {
        status = 2;
        outcome = "unreadable";
    } else if (!report.valid) {
        status = 1;
        outcome = "refused";
    } else if (report.file_count > 1) {
        /* Only the entry itself is stored: an #included file would be missing. */
        status = 1;
        outcome = "refused";
        fprintf(stderr, PROG ": %s #includes other files; submit one self-contained file "
                        "(nothing stored)\n", entry);
    } else if (store(to, file, text, len, &res) < 0) {
        status = 2;
        outcome = "failed";
    } else {
        sha256_hex(text, (size_t)len, hex);
        if (res.unchanged)
            outcome = "unchanged";
    }
    int stored = status == 0;
    if (json) {
        if (print_json(&report, outcome, stored ? &res : NULL, len, hex) < 0 && status == 0)
            status = 2;
    } else {
        tow_cli_print_report(stdout, &report, !stored);
        if (stored && res.unchanged)
            printf("already stored, unchanged: %s (%ld bytes, sha256 %s)\n", res.target, len,
                   hex);
        else if (stored)
            printf("stored %s (%ld bytes, sha256 %s)\n", res.target, len, hex);
        if (stored && res.backup[0])
            printf("previous submission kept as %s\n", res.backup);
        if (status == 1 || status == 2)
            printf("%s: nothing stored\n", entry);
    }
    if (fflush(stdout) != 0 && status == 0)
        status = 2;
    tow_check_report_free(&report);
    free(base);
    free(text);
    tow_rules_free(&rules);
    return status;
}
