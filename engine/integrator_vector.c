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

/* z = c x (a copy for c = 1, a negation for c = -1: both exact). */
static void scale(sunrealtype c, N_Vector x, N_Vector z)
{
    sunindextype n = LEN(x);
    sunrealtype *xd = DATA(x), *zd = DATA(z);
    if (c == 1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = xd[i];
    } else if (c == -1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = -xd[i];
    } else {
        for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
    }
}

/* The sum of c[k] X[k] for k >= 1 added to acc, element by element in
 * order of k, for vectors of N elements. With N a constant the compiler
 * keeps acc in registers for the whole sum. */
#define ADD_TERMS(N)                                                        \
    do {                                                                    \
        for (int k = 1; k < nvec; k++) {                                    \
            const sunrealtype *xk = DATA(X[k]);                             \
            sunrealtype ck = c[k];                                          \
            for (int i = 0; i < (N); i++) acc[i] += ck * xk[i];             \
        }                                                                   \
    } while (0)

/* z = sum of c[k] X[k], accumulated term by term from k = 0. The match's
 * state has 7 or 9 elements: those lengths sum in registers and store z
 * once, the same additions in the same order as storing after every term
 * (so the same bits), unless a later term is z itself. */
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
    int aliased = 0;
    for (int k = 1; k < nvec; k++)
        aliased |= X[k] == z;
    if (!aliased && (n == 7 || n == 9)) {
        sunrealtype acc[9];
        const sunrealtype *x0 = DATA(X[0]);
        for (int i = 0; i < n; i++) acc[i] = in_place ? zd[i] : c[0] * x0[i];
        if (n == 7) ADD_TERMS(7);
        else ADD_TERMS(9);
        for (int i = 0; i < n; i++) zd[i] = acc[i];
        return 0;
    }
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
