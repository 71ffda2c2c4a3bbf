/* fuzz_msl.c - libFuzzer target: arbitrary bytes through the .msl reader,
 * the rules checker and the model builder, i.e. everything an entry's text
 * reaches before a match is simulated.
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
#include "tow_rules.h"

#ifndef TOW_FUZZ_RULES
#define TOW_FUZZ_RULES "constraints/rules.txt"
#endif

static tow_rules rules;
static int have_rules;

/* The class rules, read once: a broken rules file is a setup error, not
 * something to fuzz (rules files come from the teacher). */
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    tow_diag_list diag = {0};
    if (tow_rules_read(TOW_FUZZ_RULES, &rules, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        fprintf(stderr, "fuzz_msl: cannot read %s\n", TOW_FUZZ_RULES);
        exit(2);
    }
    tow_diag_free(&diag);
    have_rules = 1;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* tow_msl_parse wants NUL-terminated text of the given length; the
     * input may itself contain NULs (the reader must refuse them). */
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';

    tow_msl_file f;
    tow_diag_list diag = {0};
    int rc = tow_msl_parse("fuzz.msl", text, (long)size, NULL, &f, &diag);
    if (rc == 0 && have_rules) {
        tow_check_report report;
        tow_check_msl(&rules, &f, &report);
        tow_check_report_free(&report);
        for (int i = 0; i < f.muscle_count; i++) {
            tow_muscle m;
            tow_diag_list md = {0};
            if (tow_model_build(&f.muscles[i], &m, &md) == 0)
                tow_muscle_free(&m);
            tow_diag_free(&md);
        }
    }
    tow_msl_free(&f);
    tow_diag_free(&diag);
    free(text);
    return 0;
}
