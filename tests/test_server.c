/* test_server.c - the pieces of `tow serve` that need no socket: roster
 * and tokens, the rate bucket, the deadline, HTML escaping, templates, and
 * the duplicate finder's physical comparison. (tests/cli/test_serve.sh
 * tests the server itself over HTTP.) */
#include "testutil.h"

#include <arpa/inet.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "server_internal.h"
#include "tow_entry.h"

#define ENTRIES TOW_SOURCE_ROOT "/entries"

static char *write_temp(const char *text)
{
    char buf[4096];
    char *path = strdup(tow_test_tmp_path(buf, sizeof buf, "tow-test-server-XXXXXX"));
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
    close(fd);
    return path;
}

static int has_text(const tow_diag_list *d, const char *s)
{
    for (int i = 0; i < d->count; i++)
        if (strstr(d->items[i].message, s))
            return 1;
    return 0;
}

/* ---- Tokens ---- */

static void test_ct_equal(void **state)
{
    (void)state;
    assert_true(tow_ct_equal("abcdef", "abcdef", 6));
    assert_false(tow_ct_equal("abcdef", "abcdeg", 6));
    assert_false(tow_ct_equal("xbcdef", "abcdef", 6));
    assert_true(tow_ct_equal("", "", 0));
}

static void test_tokens_are_fresh_base64url(void **state)
{
    (void)state;
    enum { N = 500 };
    static char toks[N][TOW_TOKEN_CHARS + 1];
    for (int i = 0; i < N; i++) {
        assert_int_equal(tow_token_generate(toks[i]), 0);
        assert_int_equal(strlen(toks[i]), TOW_TOKEN_CHARS);
        for (int k = 0; k < TOW_TOKEN_CHARS; k++)
            assert_true(strchr("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                               "0123456789-_", toks[i][k]) != NULL);
        for (int j = 0; j < i; j++)
            assert_string_not_equal(toks[i], toks[j]);
    }
    /* >= 128 bits: 24 characters of 6 bits, if every character carries 6
     * bits: all 64 symbols occur, each near 1/64 of the time (500 tokens:
     * 187.5 times on average, standard deviation 13.6; fewer than 100 or
     * more than 300 is 6 to 8 deviations out). A generator of hex digits,
     * of 32 symbols, or biased toward some, fails. */
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                   "0123456789-_";
    int count[64] = {0};
    for (int i = 0; i < N; i++)
        for (int k = 0; k < TOW_TOKEN_CHARS; k++)
            count[strchr(alphabet, toks[i][k]) - alphabet]++;
    assert_int_equal(TOW_TOKEN_CHARS, 24);
    for (int c = 0; c < 64; c++)
        if (count[c] < 100 || count[c] > 300)
            fail_msg("token symbol '%c' occurs %d times in %d characters", alphabet[c], count[c],
                     N * TOW_TOKEN_CHARS);
}

/* ---- Roster ---- */

static void test_roster_reads_names_and_tokens(void **state)
{
    (void)state;
    char *path = write_temp("# the class\n"
                            "alice  AAAAAAAAAAAAAAAAAAAAAAAA   # first\n"
                            "\n"
                            "\tbob BBBBBBBBBBBBBBBBBBBBBBBB\r\n"
                            "carol.x-1 CCCCCCCCCCCCCCCCCCCCCCCC\n");
    tow_roster r;
    tow_diag_list d = {0};
    assert_int_equal(tow_roster_load(path, 0, &r, &d), 0);
    assert_int_equal(d.count, 0);
    assert_int_equal(r.count, 3);
    assert_string_equal(r.students[0].name, "alice");
    assert_string_equal(r.students[1].name, "bob");
    assert_string_equal(r.students[2].name, "carol.x-1");
    assert_int_equal(tow_roster_lookup(&r, "BBBBBBBBBBBBBBBBBBBBBBBB", 24), 1);
    assert_int_equal(tow_roster_lookup(&r, "CCCCCCCCCCCCCCCCCCCCCCCC", 24), 2);
    assert_int_equal(tow_roster_lookup(&r, "BBBBBBBBBBBBBBBBBBBBBBBC", 24), TOW_WHO_NOBODY);
    assert_int_equal(tow_roster_lookup(&r, "BBBBBBBBBBBBBBBBBBBBBBB", 23), TOW_WHO_NOBODY);
    assert_int_equal(tow_roster_lookup(&r, "", 0), TOW_WHO_NOBODY);
    /* The instructor's token: first line that is not a comment. */
    char *ipath = write_temp("# instructor\nIIIIIIIIIIIIIIIIIIIIIIII\n");
    assert_int_equal(tow_roster_load_instructor(&r, ipath, 0, &d), 0);
    assert_int_equal(tow_roster_lookup(&r, "IIIIIIIIIIIIIIIIIIIIIIII", 24), TOW_WHO_INSTRUCTOR);
    assert_int_equal(tow_roster_lookup(&r, "AAAAAAAAAAAAAAAAAAAAAAAA", 24), 0);
    tow_roster_free(&r);
    tow_diag_free(&d);
    unlink(path);
    unlink(ipath);
    free(path);
    free(ipath);
}

static void test_roster_errors_never_show_a_token(void **state)
{
    (void)state;
    char *path = write_temp("alice SECRETSECRETSECRETSECRET1\n"
                            "alice SECRETSECRETSECRETSECRET2\n"     /* name twice */
                            "bob SECRETSECRETSECRETSECRET1\n"       /* alice's token */
                            "carol\n"                               /* no token */
                            "../dave SECRETSECRETSECRETSECRET3\n"   /* not a name */
                            "erin SECRET<4>SECRETSECRETSECRET\n"    /* not URL-safe */
                            "frank a b\n");                         /* three fields */
    tow_roster r;
    tow_diag_list d = {0};
    assert_int_equal(tow_roster_load(path, 0, &r, &d), -1);
    assert_int_equal(d.error_count, 6);
    assert_true(has_text(&d, "alice is in the roster twice"));
    assert_true(has_text(&d, "bob has the same token as alice"));
    assert_true(has_text(&d, "expected NAME TOKEN"));
    assert_true(has_text(&d, "'../dave' is not a name"));
    assert_true(has_text(&d, "erin's token has a character"));
    for (int i = 0; i < d.count; i++)
        assert_null(strstr(d.items[i].message, "SECRET"));
    tow_diag_free(&d);
    unlink(path);
    free(path);
}

static void test_roster_weak_tokens_refused_unless_allowed(void **state)
{
    (void)state;
    char *path = write_temp("alice short1\n");
    tow_roster r;
    tow_diag_list d = {0};
    /* Under 128 bits: refused, naming the line, never the token. */
    assert_int_equal(tow_roster_load(path, 0, &r, &d), -1);
    assert_int_equal(d.error_count, 1);
    assert_int_equal(d.items[0].line, 1);
    assert_true(has_text(&d, "under 128 bits"));
    assert_true(has_text(&d, "--allow-weak-tokens"));
    assert_null(strstr(d.items[0].message, "short1"));
    tow_diag_free(&d);
    /* --allow-weak-tokens: a warning. */
    assert_int_equal(tow_roster_load(path, 1, &r, &d), 0);
    assert_int_equal(d.error_count, 0);
    assert_int_equal(d.count, 1);
    assert_true(has_text(&d, "could be guessed"));
    assert_null(strstr(d.items[0].message, "short1"));
    /* The instructor may not hold a student's token. */
    char *ipath = write_temp("short1\n");
    assert_int_equal(tow_roster_load_instructor(&r, ipath, 1, &d), -1);
    assert_true(has_text(&d, "alice's token too"));
    assert_int_equal(tow_roster_lookup(&r, "short1", 6), 0);
    tow_roster_free(&r);
    tow_diag_free(&d);
    /* A weak instructor token is refused like a student's. */
    char *rpath = write_temp("alice AAAAAAAAAAAAAAAAAAAAAAAA\n");
    char *wpath = write_temp("# instructor\nweak\n");
    assert_int_equal(tow_roster_load(rpath, 0, &r, &d), 0);
    assert_int_equal(tow_roster_load_instructor(&r, wpath, 0, &d), -1);
    assert_int_equal(d.items[d.count - 1].line, 2);
    assert_true(has_text(&d, "the instructor's token has only 4 characters"));
    assert_false(r.has_instructor);
    tow_roster_free(&r);
    tow_diag_free(&d);
    unlink(path);
    unlink(ipath);
    unlink(rpath);
    unlink(wpath);
    free(path);
    free(ipath);
    free(rpath);
    free(wpath);
}

static void test_roster_swapped_columns_refused(void **state)
{
    (void)state;
    /* TOKEN NAME: a tow roster token first, or a long first column with a
     * short second one (a token without digits). Never printed. */
    char *path = write_temp("alice AAAAAAAAAAAAAAAAAAAAAAAA\n"
                            "Zq3-x_Yt9LmP0aB7cD2eF4gH bob\n"
                            "QWERTYqwertyQWERTYqwerty carol\n"
                            "a_long_but_real_student_name_2024 DDDDDDDDDDDDDDDDDDDDDDDD\n");
    tow_roster r;
    tow_diag_list d = {0};
    assert_int_equal(tow_roster_load(path, 1, &r, &d), -1);
    assert_int_equal(d.error_count, 2);
    int lines = 0;
    for (int i = 0; i < d.count; i++) {
        if (d.items[i].level == TOW_DIAG_ERROR)
            lines = 10 * lines + d.items[i].line;
        assert_null(strstr(d.items[i].message, "Zq3-x_Yt9LmP0aB7cD2eF4gH"));
        assert_null(strstr(d.items[i].message, "QWERTYqwerty"));
    }
    assert_int_equal(lines, 23);
    assert_true(has_text(&d, "the first column looks like a token"));
    tow_diag_free(&d);
    unlink(path);
    free(path);
}

/* ---- Client addresses: connection shares and failed logins ---- */

static void test_login_backoff(void **state)
{
    (void)state;
    for (int k = 1; k <= TOW_LOGIN_FREE_FAILS; k++)
        assert_true(tow_login_wait_s(k) == 0.0);
    assert_true(tow_login_wait_s(TOW_LOGIN_FREE_FAILS + 1) == 1.0);
    assert_true(tow_login_wait_s(TOW_LOGIN_FREE_FAILS + 2) == 2.0);
    assert_true(tow_login_wait_s(TOW_LOGIN_FREE_FAILS + 3) == 4.0);
    assert_true(tow_login_wait_s(TOW_LOGIN_FREE_FAILS + 6) == 32.0);
    assert_true(tow_login_wait_s(TOW_LOGIN_FREE_FAILS + 7) == TOW_LOGIN_MAX_WAIT_S);
    assert_true(tow_login_wait_s(1000000) == TOW_LOGIN_MAX_WAIT_S);

    tow_addr a;
    memset(&a, 0, sizeof a);
    double retry = 0, t = 1000.0;
    for (int k = 0; k < TOW_LOGIN_FREE_FAILS; k++) {
        assert_int_equal(tow_login_allowed(&a, t, &retry), 1);
        tow_login_failed(&a, t);
    }
    assert_int_equal(tow_login_allowed(&a, t, &retry), 1);
    tow_login_failed(&a, t);                    /* the 6th: wait 1 s */
    assert_int_equal(tow_login_allowed(&a, t + 0.5, &retry), 0);
    assert_close(retry, 0.5, 1e-9);
    assert_int_equal(tow_login_allowed(&a, t + 1.0, &retry), 1);
    tow_login_failed(&a, t + 1.0);              /* the 7th: 2 s */
    assert_int_equal(tow_login_allowed(&a, t + 2.5, &retry), 0);
    assert_int_equal(tow_login_allowed(&a, t + 3.0, &retry), 1);
    /* Forgotten after a quiet while: the next failure is a first one. */
    tow_login_failed(&a, t + 3.0 + TOW_LOGIN_FORGET_S + 1);
    assert_int_equal(a.fails, 1);
    assert_int_equal(tow_login_allowed(&a, t + 3.0 + TOW_LOGIN_FORGET_S + 1, &retry), 1);
}

static void test_addr_table(void **state)
{
    (void)state;
    tow_addr *t = calloc(TOW_ADDR_SLOTS, sizeof *t);
    assert_non_null(t);
    struct sockaddr_in a = {.sin_family = AF_INET}, b = {.sin_family = AF_INET};
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    inet_pton(AF_INET, "127.0.0.2", &b.sin_addr);
    struct sockaddr_in6 m = {.sin6_family = AF_INET6};
    inet_pton(AF_INET6, "::ffff:127.0.0.1", &m.sin6_addr);
    assert_null(tow_addr_find(t, (struct sockaddr *)&a, 0, 0));     /* not created */
    tow_addr *x = tow_addr_find(t, (struct sockaddr *)&a, 0, 1);
    assert_non_null(x);
    x->conns = 3;
    assert_ptr_equal(tow_addr_find(t, (struct sockaddr *)&a, 0, 1), x);
    assert_ptr_equal(tow_addr_find(t, (struct sockaddr *)&m, 0, 1), x); /* v4-mapped is v4 */
    tow_addr *y = tow_addr_find(t, (struct sockaddr *)&b, 0, 1);
    assert_non_null(y);
    assert_ptr_not_equal(x, y);
    assert_int_equal(y->conns, 0);
    /* A full table of live addresses: none more (the caller treats it as no share). */
    for (int i = 0; i < TOW_ADDR_SLOTS; i++)
        t[i].key[0] = 6, t[i].conns = 1, t[i].key[1] = (unsigned char)(i >> 8),
        t[i].key[2] = (unsigned char)i;
    assert_null(tow_addr_find(t, (struct sockaddr *)&b, 0, 1));
    t[7].conns = 0;                             /* one idle: reused */
    assert_ptr_equal(tow_addr_find(t, (struct sockaddr *)&b, 0, 1), &t[7]);
    free(t);
}

/* ---- Temporaries a SIGKILL left ---- */

static void test_stale_temporaries_removed(void **state)
{
    (void)state;
    char dir[] = "/tmp/tow-test-temps-XXXXXX";
    assert_non_null(mkdtemp(dir));
    pid_t child = fork();
    if (child == 0)
        _exit(0);
    waitpid(child, NULL, 0);                    /* a writer that is gone */
    char dead[300], live[300], entry[300], lock[300];
    snprintf(dead, sizeof dead, "%s/.alice.msl.tmp.%ld.3", dir, (long)child);
    snprintf(live, sizeof live, "%s/.bob.msl.tmp.%ld.1", dir, (long)getppid());
    snprintf(entry, sizeof entry, "%s/alice.msl", dir);
    snprintf(lock, sizeof lock, "%s/.alice.msl.lock", dir);
    const char *all[] = {dead, live, entry, lock};
    for (int i = 0; i < 4; i++) {
        FILE *f = fopen(all[i], "w");
        assert_non_null(f);
        fclose(f);
    }
    assert_int_equal(tow_remove_stale_temps(dir), 1);
    assert_int_not_equal(access(dead, F_OK), 0);
    assert_int_equal(access(live, F_OK), 0);    /* its writer runs: kept */
    assert_int_equal(access(entry, F_OK), 0);
    assert_int_equal(access(lock, F_OK), 0);
    assert_int_equal(tow_remove_stale_temps(dir), 0);
    for (int i = 1; i < 4; i++)
        unlink(all[i]);
    rmdir(dir);
}

/* ---- The verdict cache (issue 25 items 2 and 6) ---- */

static tow_verdict verdict_named(const char *muscle, int valid)
{
    tow_verdict v;
    memset(&v, 0, sizeof v);
    snprintf(v.muscle, sizeof v.muscle, "%s", muscle);
    v.valid = valid;
    return v;
}

/* Full, it drops the least recently used verdict, one at a time: never
 * the whole table, and a verdict just read is kept. */
static void test_vcache_least_recently_used_goes(void **state)
{
    (void)state;
    tow_vcache c;
    assert_int_equal(tow_vcache_init(&c, 3), 0);
    tow_verdict a = verdict_named("a", 0), b = verdict_named("b", 0),
                d = verdict_named("d", 0), e = verdict_named("e", 0), got;
    tow_vcache_put(&c, "ka", &a);
    tow_vcache_put(&c, "kb", &b);
    tow_vcache_put(&c, "kc", &a);
    assert_int_equal(tow_vcache_get(&c, "ka", 0, &got), 1);    /* ka: used now */
    assert_string_equal(got.muscle, "a");
    tow_vcache_put(&c, "kd", &d);                               /* full: kb, the oldest use, goes */
    assert_int_equal(tow_vcache_get(&c, "kb", 0, &got), 0);
    assert_int_equal(tow_vcache_get(&c, "ka", 0, &got), 1);
    assert_int_equal(tow_vcache_get(&c, "kc", 0, &got), 1);
    assert_int_equal(tow_vcache_get(&c, "kd", 0, &got), 1);
    assert_string_equal(got.muscle, "d");
    assert_int_equal(c.used, 3);
    assert_int_equal(c.evictions, 1);
    /* Now ka is the least recently used: it goes next, the others stay. */
    tow_vcache_put(&c, "ke", &e);
    assert_int_equal(tow_vcache_get(&c, "ka", 0, &got), 0);
    assert_int_equal(tow_vcache_get(&c, "kc", 0, &got), 1);
    assert_int_equal(tow_vcache_get(&c, "ke", 0, &got), 1);
    /* A key put again is replaced, not doubled. */
    tow_vcache_put(&c, "ke", &a);
    assert_int_equal(tow_vcache_get(&c, "ke", 0, &got), 1);
    assert_string_equal(got.muscle, "a");
    assert_int_equal(c.used, 3);
    /* A legal verdict without its pull does not answer a caller who wants it. */
    tow_verdict legal = verdict_named("l", 1);
    tow_vcache_put(&c, "kl", &legal);
    assert_int_equal(tow_vcache_get(&c, "kl", 1, &got), 0);
    assert_int_equal(tow_vcache_get(&c, "kl", 0, &got), 1);
    legal.has_pull = 1;
    legal.pull_m = 0.0123;
    tow_vcache_put(&c, "kl", &legal);
    assert_int_equal(tow_vcache_get(&c, "kl", 1, &got), 1);
    assert_true(got.pull_m == 0.0123);
    tow_vcache_free(&c);
}

/* Many keys through a small table: every chain stays whole (each key
 * still there is found, each key gone is not). */
static void test_vcache_many_keys(void **state)
{
    (void)state;
    tow_vcache c;
    assert_int_equal(tow_vcache_init(&c, 64), 0);
    char key[64];
    for (int k = 0; k < 1000; k++) {
        tow_verdict v = verdict_named("", 0);
        snprintf(v.muscle, sizeof v.muscle, "m%d", k);
        snprintf(key, sizeof key, "key %d", k);
        tow_vcache_put(&c, key, &v);
    }
    int found = 0;
    for (int k = 0; k < 1000; k++) {
        tow_verdict got;
        snprintf(key, sizeof key, "key %d", k);
        if (tow_vcache_get(&c, key, 0, &got)) {
            char want[32];
            snprintf(want, sizeof want, "m%d", k);
            assert_string_equal(got.muscle, want);
            assert_true(k >= 1000 - 64);            /* only the last 64 put are left */
            found++;
        }
    }
    assert_int_equal(found, 64);
    tow_vcache_free(&c);
}

/* Item 6: bytes judged for student A are not a hit for student B, so
 * B's answer takes the time of new bytes whatever A uploaded. */
static void test_vcache_keyed_per_student(void **state)
{
    (void)state;
    const char *sha = "7ac71014342f1555701d054c70b4bec2d3a171460dbc4ee649410f47d70c90f0";
    char ka[200], kb[200];
    assert_int_equal(tow_vcache_key_bytes(ka, sizeof ka, 0, sha), 0);
    assert_int_equal(tow_vcache_key_bytes(kb, sizeof kb, 1, sha), 0);
    assert_string_not_equal(ka, kb);
    tow_vcache c;
    assert_int_equal(tow_vcache_init(&c, 16), 0);
    tow_verdict v = verdict_named("sprinter", 0), got;
    tow_vcache_put(&c, ka, &v);
    assert_int_equal(tow_vcache_get(&c, ka, 0, &got), 1);      /* A: a hit */
    assert_int_equal(tow_vcache_get(&c, kb, 0, &got), 0);      /* B: a miss */
    assert_int_equal(c.hits, 1);
    assert_int_equal(c.misses, 1);
    /* A stored file's key names the student too, and changes with the file. */
    tow_store_version f;
    memset(&f, 0, sizeof f);
    snprintf(f.file, sizeof f.file, "alice.msl");
    f.bytes = 1079;
    f.stored = 1700000000;
    f.stored_ns = 5;
    f.inode = 42;
    char f0[300], f1[300], f2[300];
    assert_int_equal(tow_vcache_key_file(f0, sizeof f0, 0, &f), 0);
    assert_int_equal(tow_vcache_key_file(f1, sizeof f1, 1, &f), 0);
    f.inode = 43;           /* the store renamed new bytes over it */
    assert_int_equal(tow_vcache_key_file(f2, sizeof f2, 0, &f), 0);
    assert_string_not_equal(f0, f1);
    assert_string_not_equal(f0, f2);
    assert_string_not_equal(f0, ka);
    tow_vcache_free(&c);
}

/* ---- The store's pages and quota ---- */

static void put_file(const char *dir, const char *name, const char *text)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* A page is the newest versions from an offset, in the store's order;
 * the quota moves the oldest into archive/ and deletes nothing. */
static void test_store_pages_and_archive(void **state)
{
    (void)state;
    char dir[4096];
    tow_test_tmp_path(dir, sizeof dir, "tow-test-quota-XXXXXX");
    assert_non_null(mkdtemp(dir));
    char name[32];
    for (int k = 1; k <= 6; k++) {
        snprintf(name, sizeof name, "ann.msl.~%d~", k);
        put_file(dir, name, name);
    }
    put_file(dir, "ann.msl", "current");
    put_file(dir, "bob.msl.~1~", "bob's");
    tow_diag_list diag = {0};
    tow_store_version *v;
    int total = -1;
    /* newest first: current, ~6~, ~5~ | ~4~, ~3~ | ~2~, ~1~ */
    tow_store_version cur;
    assert_int_equal(tow_store_versions_page(dir, "ann", 3, 2, &v, &total, &cur, &diag), 2);
    assert_int_equal(total, 7);
    assert_int_equal(v[0].number, 3);       /* the store's order: older first */
    assert_int_equal(v[1].number, 4);
    assert_int_equal(v[1].bytes, (long)strlen("ann.msl.~4~"));
    /* A later page still knows the current entry (its own size, its file). */
    assert_int_equal(cur.number, TOW_STORE_CURRENT);
    assert_int_equal(cur.bytes, (long)strlen("current"));
    assert_string_equal(cur.file, "ann.msl");
    free(v);
    assert_int_equal(tow_store_versions_page(dir, "ann", 0, 1, &v, &total, &cur, &diag), 1);
    assert_int_equal(v[0].number, TOW_STORE_CURRENT);
    assert_int_equal(cur.number, TOW_STORE_CURRENT);
    assert_int_equal(cur.inode, v[0].inode);
    free(v);
    assert_int_equal(tow_store_versions_page(dir, "ann", 9, 5, &v, &total, &cur, &diag), 0);
    assert_int_equal(cur.number, TOW_STORE_CURRENT);
    free(v);
    /* bob has kept versions and no current entry: none on any page. */
    assert_int_equal(tow_store_versions_page(dir, "bob", 0, 5, &v, &total, &cur, &diag), 1);
    assert_int_equal(cur.number, -1);
    free(v);
    assert_int_equal(tow_store_versions_page(dir, "bob", 1, 5, &v, &total, NULL, &diag), 0);
    free(v);
    /* Keep 3: ~1~ to ~4~ move, the current entry, ~5~ and ~6~ stay. */
    int full = -1;
    assert_int_equal(tow_store_archive(dir, "ann", 3, &full, &diag), 4);
    assert_int_equal(full, 0);
    assert_int_equal(tow_store_versions(dir, "ann", &v, &diag), 3);
    assert_int_equal(v[0].number, 5);
    assert_int_equal(v[1].number, 6);
    assert_int_equal(v[2].number, TOW_STORE_CURRENT);
    free(v);
    char path[4400];
    for (int k = 1; k <= 4; k++) {
        snprintf(path, sizeof path, "%s/archive/ann.msl.~%d~", dir, k);
        assert_int_equal(access(path, F_OK), 0);
    }
    assert_int_equal(tow_store_archive(dir, "bob", 3, &full, &diag), 0);   /* under the quota */
    /* A name the archive holds already is never replaced. */
    put_file(dir, "ann.msl.~1~", "again");
    assert_int_equal(tow_store_archive(dir, "ann", 3, &full, &diag), 1);
    snprintf(path, sizeof path, "%s/archive/ann.msl.~1~.~1~", dir);
    assert_int_equal(access(path, F_OK), 0);
    assert_int_equal(tow_store_archive(dir, "ann", 1, &full, &diag), -1);  /* keeps >= 2 */
    assert_true(has_text(&diag, "at least 2"));
    assert_int_equal(tow_store_archive(dir, "ann", 0, &full, &diag), 0);   /* no quota */
    tow_diag_free(&diag);
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* ---- Rate ---- */

static void test_rate_bucket(void **state)
{
    (void)state;
    double tokens = 0, updated = 0, retry = 0;
    /* 3 a minute: three at once, the fourth 20 s later. */
    for (int i = 0; i < 3; i++)
        assert_int_equal(tow_rate_take(&tokens, &updated, 3, 100.0, &retry), 1);
    assert_int_equal(tow_rate_take(&tokens, &updated, 3, 100.0, &retry), 0);
    assert_close(retry, 20.0, 1e-9);
    assert_int_equal(tow_rate_take(&tokens, &updated, 3, 110.0, &retry), 0);
    assert_close(retry, 10.0, 1e-9);
    assert_int_equal(tow_rate_take(&tokens, &updated, 3, 120.0, &retry), 1);
    /* A long pause refills to the burst size, not beyond. */
    for (int i = 0; i < 3; i++)
        assert_int_equal(tow_rate_take(&tokens, &updated, 3, 10000.0, &retry), 1);
    assert_int_equal(tow_rate_take(&tokens, &updated, 3, 10000.0, &retry), 0);
}

/* ---- Deadline ---- */

static void test_deadline_parse(void **state)
{
    (void)state;
    time_t t;
    char err[300], buf[32];
    /* 2025-05-01T15:00:00Z is 1746111600 s after the epoch. */
    assert_int_equal(tow_deadline_parse("2025-05-01T15:00:00Z", &t, err, sizeof err), 0);
    assert_int_equal((long long)t, 1746111600LL);
    assert_int_equal(tow_deadline_parse("2025-05-01T17:00+02:00", &t, err, sizeof err), 0);
    assert_int_equal((long long)t, 1746111600LL);
    assert_int_equal(tow_deadline_parse("2025-05-01 10:00:00-0500", &t, err, sizeof err), 0);
    assert_int_equal((long long)t, 1746111600LL);
    assert_int_equal(tow_deadline_parse("2025-05-01T15:00:00.250Z", &t, err, sizeof err), 0);
    assert_int_equal((long long)t, 1746111600LL);
    tow_deadline_format(t, buf, sizeof buf);
    assert_string_equal(buf, "2025-05-01T15:00:00Z");
    /* Local time: whatever the zone, it reads back as the same wall clock. */
    assert_int_equal(tow_deadline_parse("2025-05-01T17:00", &t, err, sizeof err), 0);
    struct tm tm;
    localtime_r(&t, &tm);
    assert_int_equal(tm.tm_hour, 17);
    assert_int_equal(tm.tm_mday, 1);
    static const char *bad[] = {"2025-05-01", "tomorrow", "2025-04-31T12:00Z",
                                "2025-13-01T12:00Z", "2025-05-01T25:00Z", "2025-05-01T12:00Zx",
                                "2025-05-01T12:00+5", ""};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        assert_int_equal(tow_deadline_parse(bad[i], &t, err, sizeof err), -1);
        assert_non_null(strstr(err, "2025-05-01T17:00:00Z"));   /* says what to write */
    }
}

/* ---- Pages ---- */

static void test_templates(void **state)
{
    (void)state;
    /* Every page the server renders exists and renders with its values. */
    tow_page_value v[] = {{"file", "<b>x.msl</b>", NULL}};
    tow_strbuf b = {0};
    assert_int_equal(tow_page_render(&b, "other_item.html", v, 1), 0);
    char *s = tow_strbuf_finish(&b);
    assert_string_equal(s, "<li><code>&lt;b&gt;x.msl&lt;/b&gt;</code></li>\n");
    free(s);
    /* A missing value or an unknown template is refused, leaving b alone. */
    tow_strbuf c = {0};
    tow_strbuf_puts(&c, "kept");
    assert_int_equal(tow_page_render(&c, "other_item.html", NULL, 0), -1);
    assert_int_equal(tow_page_render(&c, "no_such.html", v, 1), -1);
    tow_page_value raw_only[] = {{"file", NULL, "<i>"}};
    assert_int_equal(tow_page_render(&c, "other_item.html", raw_only, 1), -1);
    s = tow_strbuf_finish(&c);
    assert_string_equal(s, "kept");
    free(s);
    /* The layout takes the body as HTML and the title as text. */
    char *page = tow_page_wrap("a < b", "<p>body</p>");
    assert_non_null(page);
    assert_non_null(strstr(page, "<title>a &lt; b - virtual muscle tug of war</title>"));
    assert_non_null(strstr(page, "<p>body</p>"));
    assert_null(strstr(page, "{{"));
    free(page);
}

/* ---- Duplicates: the same muscle ---- */

static void load(const char *text, const char *name, tow_entry *e)
{
    assert_int_equal(tow_entry_load_text(name, text, (long)strlen(text), NULL, NULL, NULL, e), 0);
    assert_true(e->built);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char *buf = calloc(1, 1 << 16);
    size_t n = fread(buf, 1, (1 << 16) - 1, f);
    fclose(f);
    buf[n] = '\0';
    return buf;
}

/* Replace the first occurrence of from with to (fresh string). */
static char *replace(const char *s, const char *from, const char *to)
{
    const char *at = strstr(s, from);
    assert_non_null(at);
    char *out = malloc(strlen(s) + strlen(to) + 1);
    memcpy(out, s, (size_t)(at - s));
    strcpy(out + (at - s), to);
    strcat(out, at + strlen(from));
    return out;
}

static void test_same_physics(void **state)
{
    (void)state;
    char *steady = slurp(ENTRIES "/steady.msl");
    /* Another name, other comments, the numbers written differently. */
    char *renamed = replace(steady, "beginmuscle steady", "beginmuscle copycat");
    char *r2 = replace(renamed, "max_force 350              /* N */", "max_force 3.5e2 // mine");
    char *stronger = replace(steady, "max_force 350", "max_force 351");
    char *later = replace(steady, "(0.5, 1)", "(0.51, 1)");
    tow_entry a, b, c, d;
    load(steady, "a.msl", &a);
    load(r2, "b.msl", &b);
    load(stronger, "c.msl", &c);
    load(later, "d.msl", &d);
    assert_string_not_equal(a.sha256, b.sha256);
    assert_true(tow_entry_same_physics(&a.model, &b.model));
    assert_true(tow_entry_same_physics(&b.model, &a.model));
    assert_false(tow_entry_same_physics(&a.model, &c.model));   /* 1 N more */
    assert_false(tow_entry_same_physics(&a.model, &d.model));   /* the step 10 ms later */
    tow_entry other;
    char *sprinter = slurp(ENTRIES "/sprinter.msl");
    load(sprinter, "e.msl", &other);
    assert_false(tow_entry_same_physics(&a.model, &other.model));
    tow_entry_free(&a);
    tow_entry_free(&b);
    tow_entry_free(&c);
    tow_entry_free(&d);
    tow_entry_free(&other);
    free(steady);
    free(renamed);
    free(r2);
    free(stronger);
    free(later);
    free(sprinter);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ct_equal),
        cmocka_unit_test(test_tokens_are_fresh_base64url),
        cmocka_unit_test(test_roster_reads_names_and_tokens),
        cmocka_unit_test(test_roster_errors_never_show_a_token),
        cmocka_unit_test(test_roster_weak_tokens_refused_unless_allowed),
        cmocka_unit_test(test_roster_swapped_columns_refused),
        cmocka_unit_test(test_login_backoff),
        cmocka_unit_test(test_addr_table),
        cmocka_unit_test(test_stale_temporaries_removed),
        cmocka_unit_test(test_vcache_least_recently_used_goes),
        cmocka_unit_test(test_vcache_many_keys),
        cmocka_unit_test(test_vcache_keyed_per_student),
        cmocka_unit_test(test_store_pages_and_archive),
        cmocka_unit_test(test_rate_bucket),
        cmocka_unit_test(test_deadline_parse),
        cmocka_unit_test(test_templates),
        cmocka_unit_test(test_same_physics),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
