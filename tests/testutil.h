/* testutil.h - shared by the cmocka unit tests. */
#ifndef TOW_TESTUTIL_H
#define TOW_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

/* assert |a - b| <= tol, printing both values when it fails. */
#define assert_close(a, b, tol)                                                   \
    do {                                                                          \
        double a_ = (a), b_ = (b), t_ = (tol);                                    \
        if (!(fabs(a_ - b_) <= t_))                                               \
            fail_msg("%s = %.17g, %s = %.17g, |diff| = %.3g > %.3g", #a, a_, #b,  \
                     b_, fabs(a_ - b_), t_);                                      \
    } while (0)

/* Path of the repository root (tests run from it via make check). */
#ifndef TOW_SOURCE_ROOT
#define TOW_SOURCE_ROOT "."
#endif

/* A path in the tests' temporary folder: $TMPDIR (tests/run-all sets it to
 * one folder per run, removed when everything passed), else /tmp, then
 * "/" name, e.g. a mkstemp or mkdtemp template. Written to buf (size n);
 * the test fails when it does not fit. Returns buf. */
static inline char *tow_test_tmp_path(char *buf, size_t n, const char *name)
{
    const char *dir = getenv("TMPDIR");
    if (!dir || !*dir)
        dir = "/tmp";
    int len = snprintf(buf, n, "%s/%s", dir, name);
    if (len < 0 || (size_t)len >= n)
        fail_msg("temporary path too long: %s/%s", dir, name);
    return buf;
}

#endif
