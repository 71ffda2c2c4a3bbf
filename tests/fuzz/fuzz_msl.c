/* fuzz_msl.c - libFuzzer target: arbitrary bytes through the entry
 * pipeline (reader, rules check, model builder), i.e. everything an entry's
 * text reaches before a match, and the invariant the class relies on: an
 * entry the pipeline calls legal is built and plays a match to the end
 * against the house muscle (abort otherwise, so libFuzzer keeps the input).
 *
 * Build and run with `make fuzz SECONDS=N` (clang, -fsanitize=fuzzer,
 * address,undefined). base_dir is NULL, so #include is refused: the fuzzer
 * must not read files of this machine, and the include path is exercised by
 * the hostile corpus (tests/hostile/) instead. Crashers found are kept in
 * tests/fuzz/regressions/ and replayed by tests/cli/test_hostile.sh. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tow.h"
#include "tow_bracket.h"
#include "tow_entry.h"
#include "tow_rules.h"

#ifndef TOW_FUZZ_RULES
#define TOW_FUZZ_RULES "constraints/rules.txt"
#endif
#ifndef TOW_FUZZ_HOUSE
#define TOW_FUZZ_HOUSE "constraints/house.msl"
#endif

static tow_rules rules;
static tow_muscle house;
static int have_rules;

/* The class rules and the house muscle, read once: a broken rules file is
 * a setup error, not something to fuzz (rules files come from the teacher). */
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    tow_diag_list diag = {0};
    if (tow_rules_read(TOW_FUZZ_RULES, &rules, &diag) != 0 ||
        tow_entry_load_one(TOW_FUZZ_HOUSE, &house, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        fprintf(stderr, "fuzz_msl: cannot read %s or %s\n", TOW_FUZZ_RULES, TOW_FUZZ_HOUSE);
        exit(2);
    }
    tow_diag_free(&diag);
    have_rules = 1;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tow_entry_options opt = {.rules = have_rules ? &rules : NULL};
    tow_entry e;
    /* The pipeline takes the bytes as they are (NULs included: the reader
     * must refuse them); base_dir NULL refuses #include. */
    if (tow_entry_load_text("fuzz.msl", (const char *)data, (long)size, NULL, NULL, &opt, &e) == 0 &&
        e.report.valid) {
        if (!e.built)
            abort();                    /* legal but not built: check and tournament disagree */
        tow_bracket_entry a, b;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        snprintf(a.id, sizeof a.id, "fuzz");
        snprintf(b.id, sizeof b.id, "house");
        a.muscle = &e.model;
        b.muscle = &house;
        tow_match_result r;
        tow_match_play(&a, &b, 0, &r);
        if (!r.ok)
            abort();                    /* a legal entry made the match fail */
        tow_match_result_free(&r);
    }
    tow_entry_free(&e);
    return 0;
}
