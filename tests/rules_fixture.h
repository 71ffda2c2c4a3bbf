/* rules_fixture.h - the shipped rules as a cmocka group fixture: `rules`
 * is read once before a test file's tests and freed after them. */
#ifndef TOW_RULES_FIXTURE_H
#define TOW_RULES_FIXTURE_H

#include "testutil.h"
#include "tow_rules.h"

static tow_rules rules;

static int rules_setup(void **state)
{
    (void)state;
    tow_diag_list d = {0};
    int rc = tow_rules_read(TOW_SOURCE_ROOT "/constraints/rules.txt", &rules, &d);
    tow_diag_print(&d, stderr);
    tow_diag_free(&d);
    return rc;
}

static int rules_teardown(void **state)
{
    (void)state;
    tow_rules_free(&rules);
    return 0;
}

#endif
