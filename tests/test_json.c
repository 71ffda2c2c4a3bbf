/* test_json.c - JSON documents when memory runs out (util/json.c).
 *
 * jansson's allocator is replaced by one that fails the k-th allocation,
 * for every k until a document builds: each earlier attempt must give NULL
 * (never a document with a part missing), and every attempt must give back
 * all it allocated. The reference is the document built with memory to
 * spare, so a producer that ignores one failed set or append fails here. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tow_bracket.h"
#include "tow_entry.h"
#include "tow_report.h"
#include "tow_rules.h"

#include "rules_fixture.h"

static long fail_at = -1;           /* the allocation that fails (0-based), -1: none */
static long allocations;            /* allocations asked for since the counter was reset */
static long outstanding;            /* blocks not yet freed */

static void *counting_malloc(size_t n)
{
    if (allocations++ == fail_at)
        return NULL;
    void *p = malloc(n);
    if (p)
        outstanding++;
    return p;
}

static void counting_free(void *p)
{
    if (p)
        outstanding--;
    free(p);
}

static void count_from_zero(long fail)
{
    fail_at = fail;
    allocations = 0;
    outstanding = 0;
}

/* The builder itself: a set into a missing object and a missing value both
 * mark the document failed, and the value is released. */
static void builder_records_failures(void **state)
{
    (void)state;
    json_set_alloc_funcs(counting_malloc, counting_free);
    count_from_zero(-1);
    tow_json b = {0};
    assert_null(tow_json_set(&b, NULL, "k", json_string("v")));
    assert_int_equal(b.failed, 1);
    assert_int_equal(outstanding, 0);
    tow_json c = {0};
    json_t *o = tow_json_object(&c);
    assert_non_null(tow_json_set(&c, o, "x", tow_json_num(1.5)));
    assert_int_equal(c.failed, 0);
    assert_null(tow_json_append(&c, o, json_integer(1)));   /* not an array */
    assert_int_equal(c.failed, 1);
    assert_null(tow_json_finish(&c, o));
    assert_int_equal(outstanding, 0);
    json_set_alloc_funcs(malloc, free);
}

/* NaN and infinities are null, -0 is 0 (a mirrored tie is 0, not -0). */
static void numbers_json_can_hold(void **state)
{
    (void)state;
    tow_json b = {0};
    json_t *a = tow_json_array(&b);
    tow_json_append(&b, a, tow_json_num(-0.0));
    tow_json_append(&b, a, tow_json_num(0.0 / 0.0));
    tow_json_append(&b, a, tow_json_num(1.0 / 0.0));
    tow_json_append(&b, a, tow_json_str(NULL));
    char *text = tow_json_dump(&b, a, JSON_COMPACT);
    assert_non_null(text);
    assert_string_equal(text, "[0.0,null,null,null]");
    free(text);
}

/* An entry's verdict (tow check --json, the portal's answer) under every
 * allocation failure: NULL, or exactly the reference. */
static void entry_json_is_whole_or_null(void **state)
{
    (void)state;
    tow_entry_options opt = {.rules = &rules};
    tow_entry e;
    /* An illegal entry: violations, warnings and results all have members. */
    assert_int_equal(tow_entry_load(TOW_SOURCE_ROOT "/tests/rules/self_contained_fail.msl", &opt,
                                    &e), 0);
    json_t *ref = tow_entry_json(&e);
    assert_non_null(ref);
    char *want = json_dumps(ref, JSON_COMPACT);
    assert_non_null(want);
    json_decref(ref);
    assert_true(strstr(want, "\"violations\":[{") != NULL);

    json_set_alloc_funcs(counting_malloc, counting_free);
    long k = 0;
    for (;; k++) {
        count_from_zero(k);
        json_t *j = tow_entry_json(&e);
        long asked = allocations;
        if (j) {
            fail_at = -1;            /* the dump's own allocations may not fail */
            char *got = json_dumps(j, JSON_COMPACT);
            json_decref(j);
            assert_non_null(got);
            assert_string_equal(got, want);
            counting_free(got);
            assert_int_equal(outstanding, 0);
            assert_true(asked <= k);   /* it built only once the failure came too late */
            break;
        }
        assert_int_equal(outstanding, 0);   /* a failed build gives everything back */
        assert_true(k < 100000);
    }
    json_set_alloc_funcs(malloc, free);
    assert_true(k > 10);             /* the verdict needs many allocations: each was tried */
    free(want);
    tow_entry_free(&e);
}

/* A played competition and its report as report/publish.c fills it (the
 * parts results.json reads): the sample entries, a copy of one (two equal
 * pulls, so the draw has a lot) and an entry that breaks a rule (so the
 * disqualified list has reasons); pull seeding, no motion, one thread. */
typedef struct {
    char dir[4096];
    tow_competition_options opt;
    tow_competition c;
    tow_report rep;
} played;

static void play(played *p, int league)
{
    tow_test_tmp_path(p->dir, sizeof p->dir, "tow-json-XXXXXX");
    assert_non_null(mkdtemp(p->dir));
    char cmd[3 * sizeof p->dir + 1024];
    snprintf(cmd, sizeof cmd,
             "cp '%s'/entries/*.msl '%s' && cp '%s/entries/sprinter.msl' '%s/twin.msl' && "
             "cp '%s/tests/rules/power_fail.msl' '%s'",
             TOW_SOURCE_ROOT, p->dir, TOW_SOURCE_ROOT, p->dir, TOW_SOURCE_ROOT, p->dir);
    assert_int_equal(system(cmd), 0);
    p->opt = (tow_competition_options){.league = league, .entries_dir = p->dir, .rules = &rules,
                                       .house_path = TOW_SOURCE_ROOT "/constraints/house.msl",
                                       .threads = 1, .motion = 0};
    assert_int_equal(tow_competition_load(&p->opt, &p->c), 0);
    assert_int_equal(tow_competition_play(&p->opt, &p->c, NULL, NULL, NULL), 0);
    const tow_competition *c = &p->c;
    p->rep = (tow_report){.kind = league ? "league" : "tournament", .entries = c->entries,
                          .entry_count = c->n, .disq = c->field.excluded,
                          .disq_count = c->field.excluded_count,
                          .seeding = tow_bracket_seeding_name(p->opt.seeding.kind),
                          .rules = rules.path, .rules_sha256 = NULL,
                          .house = c->have_house ? c->house_path : NULL,
                          .bracket = league ? NULL : &c->bracket,
                          .league = league ? &c->league : NULL, .motion = c->motion,
                          .command_line = "tow test", .date_utc = "2000-01-01T00:00:00Z",
                          .have_draw = c->have_draw, .draw_seed_given = c->draw_seed_given,
                          .draw_seed = c->draw_seed};
}

static void unplay(played *p)
{
    tow_competition_free(&p->c);
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", p->dir);
    assert_int_equal(system(cmd), 0);
}

/* results.json when the k-th jansson allocation fails, for every k: NULL,
 * or exactly the reference when the k-th allocation was never asked for.
 * The league asks for about 4,500 allocations and the tournament 1,100, so
 * trying every k costs some 10 million allocations, under 2 s; should that
 * grow too slow, stride k over the whole range rather than stop early. */
static void results_json_whole_or_null(int league)
{
    played p;
    play(&p, league);
    char *want = tow_report_results_json(&p.rep);
    assert_non_null(want);
    assert_true(strstr(want, "\"disqualified\": [\n  {") != NULL);
    assert_true(strstr(want, "\"lots\": [\n   {") != NULL);

    json_set_alloc_funcs(counting_malloc, counting_free);
    count_from_zero(-1);
    char *again = tow_report_results_json(&p.rep);
    long total = allocations;
    assert_int_equal(outstanding, 0);
    assert_non_null(again);
    assert_string_equal(again, want);
    free(again);
    for (long k = 0; k <= total; k++) {
        count_from_zero(k);
        char *got = tow_report_results_json(&p.rep);
        long asked = allocations;
        assert_int_equal(outstanding, 0);       /* a failed build gives everything back */
        if (got) {
            assert_true(asked <= k);              /* no failure was swallowed */
            assert_string_equal(got, want);
            free(got);
        } else {
            assert_true(k < total);               /* with memory to spare it builds */
        }
    }
    json_set_alloc_funcs(malloc, free);
    assert_true(total > 1000);                  /* the document needs many: each part was tried */
    free(want);
    unplay(&p);
}

static void results_json_tournament_is_whole_or_null(void **state)
{
    (void)state;
    results_json_whole_or_null(0);
}

static void results_json_league_is_whole_or_null(void **state)
{
    (void)state;
    results_json_whole_or_null(1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(builder_records_failures),
        cmocka_unit_test(numbers_json_can_hold),
        cmocka_unit_test(entry_json_is_whole_or_null),
        cmocka_unit_test(results_json_tournament_is_whole_or_null),
        cmocka_unit_test(results_json_league_is_whole_or_null),
    };
    return cmocka_run_group_tests(tests, rules_setup, rules_teardown);
}
