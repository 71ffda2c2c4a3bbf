/* testutil.h - shared by the cmocka unit tests. */
#ifndef TOW_TESTUTIL_H
#define TOW_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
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

#endif
