/* integrator_vector.c - the serial vector's hot operations, compiled here.
 *
 * Why: Debian bookworm's SUNDIALS 6.4.1 (libsundials-arkode5,
 * libsundials-nvecserial6) is built without optimization: its vector
 * kernels are -O0 code (every loop index lives on the stack; `objdump -d`
 * on N_VLinearCombination_Serial shows it). On our 7-element state one
 * fused linear combination costs about 900 instructions, and those kernels
 * were a third of a match's time (issue 7, callgrind).
 *
 * How: a SUNDIALS vector dispatches every operation through its table of
 * function pointers, which the library lets its users fill (the NVECTOR
 * interface is designed for user implementations, and clones copy the
 * table). We keep the serial vector, its content and every other
 * operation, and point the handful the explicit Runge-Kutta step calls at
 * each step to the kernels below. They compute what nvector_serial.c
 * computes, case for case and in the same order of operations, so the
 * results are identical bit for bit (tests/test_engine.c compares both
 * tables on whole matches). The integrator itself stays ARKODE's. */
#include "integrator_vector.h"

#include <math.h>
#include <string.h>

#define LEN(v) NV_LENGTH_S(v)
#define DATA(v) NV_DATA_S(v)

/* z = a x + b y, with nvector_serial's special cases: each one rounds
 * differently from the general formula (c (x + y) is not a x + a y), so
 * they are kept, not merely their results' intent. */
static void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    sunindextype n = LEN(x);
    sunrealtype *xd = DATA(x), *yd = DATA(y), *zd = DATA(z);
    if (b == 1.0 && z == y) { /* y <- a x + y */
        if (a == 1.0)
            for (sunindextype i = 0; i < n; i++) yd[i] += xd[i];
        else if (a == -1.0)
            for (sunindextype i = 0; i < n; i++) yd[i] -= xd[i];
        else
            for (sunindextype i = 0; i < n; i++) yd[i] += a * xd[i];
        return;
    }
    if (a == 1.0 && z == x) { /* x <- x + b y */
        linear_sum(b, y, 1.0, x, x);
        return;
    }
    if (a == 1.0 && b == 1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
        return;
    }
    if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) { /* differences */
        const sunrealtype *p = b == -1.0 ? xd : yd, *q = b == -1.0 ? yd : xd;
        for (sunindextype i = 0; i < n; i++) zd[i] = p[i] - q[i];
        return;
    }
    if (a == 1.0 || b == 1.0) { /* c v1 + v2 */
        sunrealtype c = a == 1.0 ? b : a;
        const sunrealtype *v1 = a == 1.0 ? yd : xd, *v2 = a == 1.0 ? xd : yd;
        for (sunindextype i = 0; i < n; i++) zd[i] = c * v1[i] + v2[i];
        return;
    }
    if (a == -1.0 || b == -1.0) { /* c v1 - v2 */
        sunrealtype c = a == -1.0 ? b : a;
        const sunrealtype *v1 = a == -1.0 ? yd : xd, *v2 = a == -1.0 ? xd : yd;
        for (sunindextype i = 0; i < n; i++) zd[i] = c * v1[i] - v2[i];
        return;
    }
    if (a == b) {
        for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
        return;
    }
    if (a == -b) {
        for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
        return;
    }
    for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

/* z = c x (a copy for c = 1, a negation for c = -1: both exact). The copy
 * is most of the calls (ARKODE keeps y_n, the interpolant's ends and the
 * last RHS by copying), so the match's lengths get a copy of known size,
 * which the compiler inlines as a few moves. */
static void scale(sunrealtype c, N_Vector x, N_Vector z)
{
    sunindextype n = LEN(x);
    sunrealtype *xd = DATA(x), *zd = DATA(z);
    if (c == 1.0) {
        if (xd == zd)
            return;
        if (n == 7)
            memcpy(zd, xd, 7 * sizeof *zd);
        else if (n == 9)
            memcpy(zd, xd, 9 * sizeof *zd);
        else
            memmove(zd, xd, (size_t)n * sizeof *zd);
    } else if (c == -1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = -xd[i];
    } else {
        for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
    }
}

/* z = sum of c[k] X[k] for vectors of exactly 7 or 9 elements: each
 * element's sum is a local scalar (a register) from
 * its first term to its one store, so no partial sum goes through memory.
 * (Summing into a stack array, as before issue 27, had the compiler copy
 * the array with `rep movsq` and reload it across two stores: store-
 * forwarding stalls that cost more time than the instructions show.) Term
 * by term from k = 0, as nvector_serial.c adds them: the same bits. When
 * X[0] is z with c[0] = 1 (z += the rest), z's own elements start the sums.
 * When a later term is z (nvector_serial.c then reads the partial sums it
 * stored), the kernel returns -1 before storing anything, and the caller
 * takes the general loop; checking in the loop costs less than a pass of
 * its own over X before it (2.3 % of a match's instructions). */
#define EACH7(F) F(0) F(1) F(2) F(3) F(4) F(5) F(6)
#define EACH9(F) EACH7(F) F(7) F(8)
#define SUM_DECLARE(i) sunrealtype s##i;
#define SUM_FROM_Z(i) s##i = zd[i];
#define SUM_FROM_X0(i) s##i = c0 * x0[i];
#define SUM_ADD(i) s##i += ck * xk[i];
#define SUM_STORE(i) zd[i] = s##i;
#define FIXED_LENGTH_COMBINATION(NAME, EACH)                                \
    static int NAME(int nvec, const sunrealtype *c, N_Vector *X, N_Vector z, \
                    sunrealtype *zd, int in_place)                          \
    {                                                                       \
        EACH(SUM_DECLARE)                                                   \
        if (in_place) {                                                     \
            EACH(SUM_FROM_Z)                                                \
        } else {                                                            \
            const sunrealtype c0 = c[0], *x0 = DATA(X[0]);                  \
            EACH(SUM_FROM_X0)                                               \
        }                                                                   \
        for (int k = 1; k < nvec; k++) {                                    \
            if (X[k] == z)                                                  \
                return -1; /* z is a later term: nothing stored yet */      \
            const sunrealtype ck = c[k], *xk = DATA(X[k]);                  \
            EACH(SUM_ADD)                                                   \
        }                                                                   \
        EACH(SUM_STORE)                                                     \
        return 0;                                                           \
    }
FIXED_LENGTH_COMBINATION(combination7, EACH7)
FIXED_LENGTH_COMBINATION(combination9, EACH9)

/* z = sum of c[k] X[k], accumulated term by term from k = 0. The match's
 * state has 7 or 9 elements: those lengths go to the kernels above, which
 * hand back (before storing anything) when a later term is z itself. */
static int linear_combination(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    if (nvec < 1)
        return -1;
    if (nvec == 1) {
        scale(c[0], X[0], z);
        return 0;
    }
    if (nvec == 2) {
        linear_sum(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    sunindextype n = LEN(z);
    sunrealtype *zd = DATA(z);
    int in_place = X[0] == z && c[0] == 1.0; /* z += the sum from k = 1 */
    if (n == 7 && combination7(nvec, c, X, z, zd, in_place) == 0)
        return 0;
    if (n == 9 && combination9(nvec, c, X, z, zd, in_place) == 0)
        return 0;
    if (!in_place) { /* z = c0 X0 first (in place when X0 is z) */
        const sunrealtype *x0 = DATA(X[0]);
        for (sunindextype i = 0; i < n; i++) zd[i] = c[0] * x0[i];
    }
    for (int k = 1; k < nvec; k++) {
        const sunrealtype *xk = DATA(X[k]);
        sunrealtype ck = c[k];
        for (sunindextype i = 0; i < n; i++) zd[i] += ck * xk[i];
    }
    return 0;
}

static sunrealtype wsqrsum(N_Vector x, N_Vector w)
{
    sunindextype n = LEN(x);
    const sunrealtype *xd = DATA(x), *wd = DATA(w);
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        sunrealtype p = xd[i] * wd[i];
        sum += p * p;
    }
    return sum;
}

static sunrealtype wrms_norm(N_Vector x, N_Vector w)
{
    sunrealtype s = wsqrsum(x, w) / (sunrealtype)LEN(x);
    return s <= 0.0 ? 0.0 : sqrt(s);
}

static void vabs(N_Vector x, N_Vector z)
{
    sunindextype n = LEN(x);
    sunrealtype *xd = DATA(x), *zd = DATA(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void vinv(N_Vector x, N_Vector z)
{
    sunindextype n = LEN(x);
    sunrealtype *xd = DATA(x), *zd = DATA(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

int tow_vector_use_fast_kernels(N_Vector v)
{
    if (!v || !v->ops)
        return -1;
    v->ops->nvlinearsum = linear_sum;
    v->ops->nvscale = scale;
    v->ops->nvlinearcombination = linear_combination;
    v->ops->nvwrmsnorm = wrms_norm;
    v->ops->nvwsqrsumlocal = wsqrsum;
    v->ops->nvabs = vabs;
    v->ops->nvinv = vinv;
    return 0;
}
