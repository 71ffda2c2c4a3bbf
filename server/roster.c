/* roster.c - who is who: the roster, the instructor's token, fresh tokens
 * (server_internal.h).
 *
 * Only the SHA-256 of each token is kept after loading. A lookup hashes the
 * presented token and compares the digest with every holder's in constant
 * time, so neither the time an answer takes nor a page or log line can
 * reveal a token; messages about the roster name its lines, never a token. */
#include "server_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <nettle/sha2.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <unistd.h>

#define ROSTER_MAX_BYTES (4L * 1024 * 1024) /* a roster of tens of thousands of lines */

int tow_token_char(int c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           c == '-' || c == '_' || c == '.' || c == '~';
}

int tow_ct_equal(const void *a, const void *b, size_t n)
{
    const volatile unsigned char *x = a, *y = b;
    unsigned char diff = 0;
    for (size_t i = 0; i < n; i++)
        diff |= (unsigned char)(x[i] ^ y[i]);
    return diff == 0;
}

static void hash_token(const char *token, size_t len, unsigned char out[TOW_TOKEN_HASH_BYTES])
{
    struct sha256_ctx ctx;
    sha256_init(&ctx);
    sha256_update(&ctx, len, (const uint8_t *)token);
    sha256_digest(&ctx, SHA256_DIGEST_SIZE, out);
}

int tow_roster_lookup(const tow_roster *r, const char *token, size_t len)
{
    if (!token || len == 0 || len > TOW_TOKEN_MAX_CHARS)
        return TOW_WHO_NOBODY;
    unsigned char h[TOW_TOKEN_HASH_BYTES];
    hash_token(token, len, h);
    /* Every holder is compared, and the match is selected by arithmetic,
     * not by leaving the loop. */
    int found = TOW_WHO_NOBODY;
    for (int i = 0; i < r->count; i++) {
        int eq = tow_ct_equal(h, r->students[i].token_hash, sizeof h);
        int mask = -eq;
        found = (found & ~mask) | (i & mask);
    }
    if (r->has_instructor) {
        int eq = tow_ct_equal(h, r->instructor_hash, sizeof h);
        int mask = -eq;
        found = (found & ~mask) | (TOW_WHO_INSTRUCTOR & mask);
    }
    return found;
}

/* ---- Fresh tokens ---- */

int tow_token_generate(char out[TOW_TOKEN_CHARS + 1])
{
    static const char alphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
    unsigned char raw[TOW_TOKEN_BYTES];
    size_t got = 0;
    while (got < sizeof raw) {
        ssize_t n = getrandom(raw + got, sizeof raw - got, 0);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return -1;          /* no weaker fallback: a guessable token is worse than none */
        got += (size_t)n;
    }
    /* 18 bytes = 6 groups of 3 bytes = 24 characters of 6 bits each. */
    for (int g = 0; g < TOW_TOKEN_BYTES / 3; g++) {
        unsigned v = (unsigned)raw[3 * g] << 16 | (unsigned)raw[3 * g + 1] << 8 | raw[3 * g + 2];
        for (int k = 0; k < 4; k++)
            out[4 * g + k] = alphabet[(v >> (18 - 6 * k)) & 63];
    }
    out[TOW_TOKEN_CHARS] = '\0';
    memset(raw, 0, sizeof raw);
    return 0;
}

tow_token_file_status tow_token_file_create(const char *path)
{
    char tok[TOW_TOKEN_CHARS + 1];
    if (tow_token_generate(tok) != 0)
        return TOW_TOKEN_FILE_NO_RANDOM;
    /* O_EXCL: an instructor's existing token is never replaced by mistake. */
    int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd < 0) {
        memset(tok, 0, sizeof tok);
        return TOW_TOKEN_FILE_OPEN;
    }
    char line[TOW_TOKEN_CHARS + 2];
    int n = snprintf(line, sizeof line, "%s\n", tok);
    int bad = write(fd, line, (size_t)n) != n || fsync(fd) != 0;
    bad |= close(fd) != 0;
    memset(tok, 0, sizeof tok);
    memset(line, 0, sizeof line);
    if (bad) {
        int e = errno;
        unlink(path);
        errno = e;
        return TOW_TOKEN_FILE_WRITE;
    }
    return TOW_TOKEN_FILE_OK;
}

/* ---- Reading ---- */

/* The next line of text (NUL-terminated in place), without its comment,
 * CR and surrounding blanks. NULL at the end. */
static char *next_line(char **cursor)
{
    char *s = *cursor;
    if (!s || !*s)
        return NULL;
    char *nl = strchr(s, '\n');
    *cursor = nl ? nl + 1 : s + strlen(s);
    if (nl)
        *nl = '\0';
    char *hash = strchr(s, '#');
    if (hash)
        *hash = '\0';
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
        s[--n] = '\0';
    return s;
}

/* Does a roster's first column look like a token rather than a name (the
 * columns swapped, TOKEN NAME)? As long as a strong token and made of
 * upper case, lower case and digits alike, or longer than a strong token
 * with a short second column. A name like that is refused too: better a
 * clear error than a token printed as a name. */
static int looks_like_token(const char *first, const char *second)
{
    size_t n = strlen(first);
    if (n < TOW_TOKEN_STRONG_CHARS)
        return 0;
    int upper = 0, lower = 0, digit = 0;
    for (size_t i = 0; i < n; i++) {
        if (!tow_token_char((unsigned char)first[i]))
            return 0;
        upper |= first[i] >= 'A' && first[i] <= 'Z';
        lower |= first[i] >= 'a' && first[i] <= 'z';
        digit |= first[i] >= '0' && first[i] <= '9';
    }
    return (upper && lower && digit) || strlen(second) < TOW_TOKEN_STRONG_CHARS;
}

/* Check a token's characters and length; messages never quote it. A token
 * under 128 bits is refused, or only warned about when allow_weak. */
static int token_ok(const char *file, int line, const char *who, const char *tok,
                    int allow_weak, tow_diag_list *diag)
{
    size_t n = strlen(tok);
    for (size_t i = 0; i < n; i++)
        if (!tow_token_char((unsigned char)tok[i])) {
            tow_diag_add(diag, TOW_DIAG_ERROR, file, line, "%s's token has a character that is "
                         "not A-Z a-z 0-9 - _ . ~ (make tokens with tow roster)", who);
            return -1;
        }
    if (n > TOW_TOKEN_MAX_CHARS) {
        tow_diag_add(diag, TOW_DIAG_ERROR, file, line, "%s's token is longer than %d "
                     "characters (make tokens with tow roster)", who, TOW_TOKEN_MAX_CHARS);
        return -1;
    }
    if (n < TOW_TOKEN_STRONG_CHARS && !allow_weak) {
        tow_diag_add(diag, TOW_DIAG_ERROR, file, line, "%s's token has only %zu characters "
                     "(under 128 bits) and could be guessed; make tokens of %d or more with "
                     "tow roster (it makes %d), or start the server with --allow-weak-tokens",
                     who, n, TOW_TOKEN_STRONG_CHARS, TOW_TOKEN_CHARS);
        return -1;
    }
    if (n < TOW_TOKEN_STRONG_CHARS)
        tow_diag_add(diag, TOW_DIAG_WARNING, file, line, "%s's token has only %zu characters "
                     "and could be guessed (--allow-weak-tokens); tokens of %d or more (tow "
                     "roster makes %d) are safe", who, n, TOW_TOKEN_STRONG_CHARS, TOW_TOKEN_CHARS);
    return 0;
}

static int read_text(const char *path, const char *what, char **text, long *length,
                     tow_diag_list *diag)
{
    char err[256];
    long len;
    if (tow_read_file(path, ROSTER_MAX_BYTES, text, &len, err, sizeof err) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "cannot read the %s: %s", what, err);
        return -1;
    }
    if ((long)strlen(*text) != len) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "the %s holds a NUL byte; it must be text",
                     what);
        free(*text);
        *text = NULL;
        return -1;
    }
    *length = len;
    return 0;
}

/* Tokens are not left in freed memory. */
static void wipe_free(char *text, long len)
{
    if (text)
        memset(text, 0, (size_t)len);
    free(text);
}

int tow_roster_load(const char *path, int allow_weak, tow_roster *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    char *text;
    long len;
    if (read_text(path, "roster", &text, &len, diag) != 0)
        return -1;
    int errors = diag->error_count, cap = 0, lineno = 0;
    char *cursor = text, *line;
    while ((line = next_line(&cursor))) {
        lineno++;
        if (!*line)
            continue;
        char *name = line, *tok = line + strcspn(line, " \t");
        if (*tok)
            *tok++ = '\0';
        tok += strspn(tok, " \t");
        if (!*tok || tok[strcspn(tok, " \t")]) {
            tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "expected NAME TOKEN (one student "
                         "a line; make a roster with tow roster NAME...)");
            continue;
        }
        if (looks_like_token(name, tok)) {
            tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "the first column looks like a "
                         "token, not a name: are the columns swapped? Lines are NAME TOKEN "
                         "(make a roster with tow roster NAME...)");
            continue;
        }
        if (!tow_store_name_valid(name)) {
            char *clean = tow_utf8_clean(name);
            tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "'%s' is not a name: 1 to %d "
                         "letters, digits, '_', '-' and '.' (not first); it names the "
                         "student's NAME.msl", clean ? clean : "?", TOW_STORE_NAME_MAX);
            free(clean);
            continue;
        }
        if (token_ok(path, lineno, name, tok, allow_weak, diag) != 0)
            continue;
        if (out->count == cap) {
            int ncap = cap ? 2 * cap : 32;
            tow_student *p = realloc(out->students, (size_t)ncap * sizeof *p);
            if (!p) {
                tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "out of memory");
                break;
            }
            out->students = p;
            cap = ncap;
        }
        tow_student *st = &out->students[out->count];
        memset(st, 0, sizeof *st);
        snprintf(st->name, sizeof st->name, "%s", name);
        hash_token(tok, strlen(tok), st->token_hash);
        int dup = 0;
        for (int i = 0; i < out->count && !dup; i++) {
            if (!strcmp(out->students[i].name, st->name)) {
                tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "%s is in the roster twice "
                             "(one line per student)", st->name);
                dup = 1;
            } else if (!memcmp(out->students[i].token_hash, st->token_hash,
                               TOW_TOKEN_HASH_BYTES)) {
                tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "%s has the same token as %s; "
                             "every student needs their own", st->name, out->students[i].name);
                dup = 1;
            }
        }
        if (!dup)
            out->count++;
    }
    wipe_free(text, len);
    if (diag->error_count == errors && out->count == 0)
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "the roster names no student (lines NAME "
                     "TOKEN; make one with tow roster NAME... > roster.txt)");
    if (diag->error_count > errors) {
        tow_roster_free(out);
        return -1;
    }
    return 0;
}

int tow_roster_load_instructor(tow_roster *r, const char *path, int allow_weak,
                               tow_diag_list *diag)
{
    char *text;
    long len;
    if (read_text(path, "instructor token file", &text, &len, diag) != 0)
        return -1;
    char *cursor = text, *line, *tok = NULL;
    int lineno = 0;
    while (!tok && (line = next_line(&cursor))) {
        lineno++;
        if (*line)
            tok = line;
    }
    int rc = -1;
    if (!tok)
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "holds no token (put one line in it, e.g. "
                     "a token made by tow roster)");
    else if (tok[strcspn(tok, " \t")])
        tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "expected the token alone on its line");
    else if (token_ok(path, lineno, "the instructor", tok, allow_weak, diag) == 0) {
        hash_token(tok, strlen(tok), r->instructor_hash);
        rc = 0;
        for (int i = 0; i < r->count; i++)
            if (!memcmp(r->students[i].token_hash, r->instructor_hash, TOW_TOKEN_HASH_BYTES)) {
                tow_diag_add(diag, TOW_DIAG_ERROR, path, lineno, "the instructor's token is "
                             "%s's token too; give the instructor a token of their own",
                             r->students[i].name);
                rc = -1;
            }
        r->has_instructor = rc == 0;
    }
    wipe_free(text, len);
    return rc;
}

void tow_roster_free(tow_roster *r)
{
    if (r->students)
        memset(r->students, 0, (size_t)r->count * sizeof *r->students);
    free(r->students);
    memset(r, 0, sizeof *r);
}
