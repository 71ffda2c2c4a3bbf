/* test_text.c - the one cleaner (util/text.c) for every byte a user chose
 * that reaches a terminal, a log, a text file or a page.
 *
 * Issue 22: a file named "ESC[2J ESC]0;pwned BEL bad.msl" cleared the
 * instructor's screen; muscle names with C1 controls (U+009B, an 8-bit CSI)
 * passed tow_utf8_clean; U+202E showed "gnp.exe" as "exe.png". Issue 23:
 * the HTML escaper turned a file's newlines into '?', so the lab report's
 * appendix was one paragraph. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tow_util.h"

/* No byte of a terminal control survives: C0 (ESC, BEL, CR, LF unless
 * kept), DEL, C1 as raw bytes or as UTF-8, the bidi controls. */
static void assert_no_control(const char *s, int keep_lines)
{
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (keep_lines && (*p == '\n' || *p == '\t' || (*p == '\r' && p[1] == '\n')))
            continue;
        assert_false(*p < 0x20 || *p == 0x7f);
        /* a raw 0x80-0x9F byte, or U+0080-U+009F (C2 80-9F) */
        assert_false(*p >= 0x80 && *p <= 0x9f &&
                     (p == (const unsigned char *)s || p[-1] < 0x80 || p[-1] == 0xc2));
        /* U+200E/F, U+202A-E, U+2066-9 are E2 80 8E/8F, E2 80 AA-AE, E2 81 A6-A9 */
        if (p[0] == 0xe2 && p[1] == 0x80)
            assert_false(p[2] == 0x8e || p[2] == 0x8f || (p[2] >= 0xaa && p[2] <= 0xae));
        if (p[0] == 0xe2 && p[1] == 0x81)
            assert_false(p[2] >= 0xa6 && p[2] <= 0xa9);
    }
}

static void test_terminal_escapes_removed(void **state)
{
    (void)state;
    const char *evil = "\x1b[2J\x1b]0;pwned\x07 bad.msl";
    char *s = tow_utf8_clean(evil);
    assert_non_null(s);
    assert_string_equal(s, "?[2J?]0;pwned? bad.msl");
    assert_no_control(s, 0);
    free(s);
    /* DEL, CR, LF, TAB: a name never starts a line of its own */
    s = tow_utf8_clean("a\x7f" "b\rc\nd\te");
    assert_string_equal(s, "a?b?c?d?e");
    free(s);
}

static void test_c1_controls_removed(void **state)
{
    (void)state;
    /* U+009B as UTF-8 (C2 9B), U+0085 (NEL), and a raw 0x9B byte */
    char *s = tow_utf8_clean("m\xc2\x9b" "2Jx\xc2\x85y\x9b" "z");
    assert_non_null(s);
    assert_string_equal(s, "m?2Jx?y\xef\xbf\xbdz");
    assert_no_control(s, 0);
    free(s);
    /* the letters around them are kept: U+00A0 and U+00E9 are text */
    s = tow_utf8_clean("\xc2\xa0\xc3\xa9");
    assert_string_equal(s, "\xc2\xa0\xc3\xa9");
    free(s);
}

static void test_bidi_controls_removed(void **state)
{
    (void)state;
    static const char *bidi[] = {"\xe2\x80\x8e", "\xe2\x80\x8f", "\xe2\x80\xaa", "\xe2\x80\xab",
                                 "\xe2\x80\xac", "\xe2\x80\xad", "\xe2\x80\xae", "\xe2\x81\xa6",
                                 "\xe2\x81\xa7", "\xe2\x81\xa8", "\xe2\x81\xa9"};
    for (size_t i = 0; i < sizeof bidi / sizeof bidi[0]; i++) {
        char in[32];
        snprintf(in, sizeof in, "a%sgnp.exe", bidi[i]);
        char *s = tow_utf8_clean(in);
        assert_string_equal(s, "a?gnp.exe");
        free(s);
    }
    /* U+2010 (a hyphen) next to them is text */
    char *s = tow_utf8_clean("\xe2\x80\x90");
    assert_string_equal(s, "\xe2\x80\x90");
    free(s);
}

/* The reader's test for muscle names: the cleaner's own notion of a control. */
static void test_has_control(void **state)
{
    (void)state;
    assert_false(tow_text_has_control("sprinter_2", 10));
    assert_false(tow_text_has_control("\xc3\xa9l\xc3\xa8ve", 8));   /* letters */
    assert_false(tow_text_has_control("\xff", 1));                   /* invalid, not C1 */
    assert_true(tow_text_has_control("a\x1b[2J", 5));
    assert_true(tow_text_has_control("a\tb", 3));
    assert_true(tow_text_has_control("a\x7f", 2));
    assert_true(tow_text_has_control("c1\xc2\x9b" "2J", 6));          /* U+009B */
    assert_true(tow_text_has_control("c1\x9b", 3));                   /* raw C1 byte */
    assert_true(tow_text_has_control("\xe2\x80\xaegnp.exe", 10));     /* U+202E */
    assert_true(tow_text_has_control("x\xe2\x81\xa6", 4));            /* U+2066 */
    assert_false(tow_text_has_control("ab\x1b", 2));                  /* only n bytes */
}

/* Issue 23: the HTML escaper keeps a file's lines and tabs, nothing else. */
static void test_html_keeps_lines(void **state)
{
    (void)state;
    tow_strbuf b = {0};
    tow_html_escape(&b, "beginmuscle a\n\tmax_force 1\r\n<x>\x1b[2J\xe2\x80\xae\r");
    char *s = tow_strbuf_finish(&b);
    assert_string_equal(s, "beginmuscle a\n\tmax_force 1\r\n&lt;x&gt;?[2J??");
    assert_no_control(s, 1);
    free(s);
    /* & < > " ' as entities (safe in attributes); an invalid byte as U+FFFD */
    tow_strbuf c = {0};
    tow_html_escape(&c, "<script>alert(\"x&y\")</script> it's \xff");
    s = tow_strbuf_finish(&c);
    assert_string_equal(s, "&lt;script&gt;alert(&quot;x&amp;y&quot;)&lt;/script&gt; it&#39;s "
                           "\xef\xbf\xbd");
    free(s);
    s = tow_utf8_clean_lines("a\nb\tc\x1b");
    assert_string_equal(s, "a\nb\tc?");
    free(s);
}

/* tow_print_line: the formatted line cleaned whole, one '\n' at the end. */
static void test_print_line(void **state)
{
    (void)state;
    char path[] = "/tmp/tow_text_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w+");
    assert_non_null(f);
    tow_print_line(f, "'%s' does not play", "\x1b[2J\nforged line\xc2\x9b");
    char big[3000];
    memset(big, 'x', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    tow_print_line(f, "%s\x1b", big);      /* longer than the small buffer */
    rewind(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "'?[2J?forged line?' does not play\n");
    assert_non_null(fgets(line, sizeof line, f));
    assert_int_equal(strlen(line), sizeof big + 1);   /* 2999 x, ?, newline */
    assert_string_equal(line + sizeof big - 1, "?\n");
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
    unlink(path);
}

/* Edit distances known by hand (Levenshtein, with a swap of neighbours as
 * one edit), and suggestions only for slips. */
static void test_did_you_mean(void **state)
{
    (void)state;
    assert_int_equal(tow_edit_distance("kitten", "sitting"), 3);
    assert_int_equal(tow_edit_distance("simualte", "simulate"), 1);   /* ua <-> ul swapped */
    assert_int_equal(tow_edit_distance("max_forse", "max_force"), 1);
    assert_int_equal(tow_edit_distance("", "abc"), 3);
    assert_int_equal(tow_edit_distance("abc", "abc"), 0);
    assert_int_equal(tow_edit_distance("ca", "ac"), 1);
    const char *const cmds[] = {"simulate", "check", "submit", "sweep"};
    assert_string_equal(tow_suggest("simualte", cmds, 4), "simulate");
    assert_string_equal(tow_suggest("chek", cmds, 4), "check");
    assert_null(tow_suggest("frobnicate", cmds, 4));
    assert_null(tow_suggest("check", cmds, 4));          /* the word itself is no suggestion */
    const char *const opts[] = {"out", "json"};
    assert_string_equal(tow_suggest("otu", opts, 2), "out");
    assert_null(tow_suggest("x", opts, 2));              /* "x" -> "out" is 3 edits */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_terminal_escapes_removed),
        cmocka_unit_test(test_c1_controls_removed),
        cmocka_unit_test(test_bidi_controls_removed),
        cmocka_unit_test(test_has_control),
        cmocka_unit_test(test_html_keeps_lines),
        cmocka_unit_test(test_print_line),
        cmocka_unit_test(test_did_you_mean),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
