/* test_vector.c - the compiled vector kernels (engine/integrator_vector.c)
 * against SUNDIALS' own serial kernels: the same values, bit for bit, for
 * every special case of the coefficients and every aliasing of the
 * arguments the solvers use. "Same" is memcmp, not a tolerance: the kernels
 * exist only for speed and must not move a result by one ulp. */
#include "testutil.h"

#include "integrator_vector.h"

#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>

#if SUNDIALS_VERSION_MAJOR >= 7
#define TEST_SUN_COMM SUN_COMM_NULL
#else
#define TEST_SUN_COMM NULL
#endif

enum { NV = 8 };                  /* vectors per family */
static const int lengths[] = {1, 2, 7, 9, 33};

typedef struct {
    SUNContext ctx;
    N_Vector lib[NV];             /* SUNDIALS' kernels (fused ops on) */
    N_Vector fast[NV];            /* ours, cloned from a fast vector */
    int n;
} fixture;

static double rnd(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return ((double)(*s >> 11) / 9007199254740992.0 - 0.5) * 10.0;
}

/* Fill both families with the same pseudo-random data. */
static void fill(fixture *f, uint64_t seed)
{
    for (int k = 0; k < NV; k++)
        for (int i = 0; i < f->n; i++) {
            double v = rnd(&seed);
            if (i == 0 && k == 3)
                v = 0.0; /* a zero entry: 1/0 and |0| must agree too */
            NV_Ith_S(f->lib[k], i) = NV_Ith_S(f->fast[k], i) = v;
        }
}

static void setup_n(fixture *f, int n)
{
    memset(f, 0, sizeof *f);
    f->n = n;
    assert_int_equal(SUNContext_Create(TEST_SUN_COMM, &f->ctx), 0);
    N_Vector lib = N_VNew_Serial(n, f->ctx), fast = N_VNew_Serial(n, f->ctx);
    assert_non_null(lib);
    assert_non_null(fast);
    assert_int_equal(N_VEnableFusedOps_Serial(lib, SUNTRUE), 0);
    assert_int_equal(N_VEnableFusedOps_Serial(fast, SUNTRUE), 0);
    assert_int_equal(tow_vector_use_fast_kernels(fast), 0);
    for (int k = 0; k < NV; k++) { /* clones, as the solvers make them */
        f->lib[k] = N_VClone(lib);
        f->fast[k] = N_VClone(fast);
    }
    N_VDestroy(lib);
    N_VDestroy(fast);
    fill(f, 12345u + (uint64_t)n);
}

static void teardown_n(fixture *f)
{
    for (int k = 0; k < NV; k++) {
        N_VDestroy(f->lib[k]);
        N_VDestroy(f->fast[k]);
    }
    SUNContext_Free(&f->ctx);
}

static void assert_same(const fixture *f, const char *what)
{
    for (int k = 0; k < NV; k++)
        if (memcmp(NV_DATA_S(f->lib[k]), NV_DATA_S(f->fast[k]), (size_t)f->n * sizeof(double)))
            fail_msg("%s: vector %d differs (n = %d), e.g. %.17g vs %.17g", what, k, f->n,
                     NV_Ith_S(f->lib[k], 0), NV_Ith_S(f->fast[k], 0));
}

static const double coefs[] = {1.0, -1.0, 0.3, -0.3, 2.5, 0.0};
#define NCOEF (int)(sizeof coefs / sizeof coefs[0])

/* The clones carry the fast table: the solvers' work vectors get it. */
static void test_clones_inherit(void **state)
{
    (void)state;
    fixture f;
    setup_n(&f, 7);
    assert_ptr_equal(f.fast[5]->ops->nvlinearcombination, f.fast[0]->ops->nvlinearcombination);
    assert_ptr_not_equal(f.fast[5]->ops->nvlinearcombination, f.lib[0]->ops->nvlinearcombination);
    assert_int_equal(tow_vector_use_fast_kernels(NULL), -1);
    teardown_n(&f);
}

static void test_linear_sum(void **state)
{
    (void)state;
    for (size_t L = 0; L < sizeof lengths / sizeof lengths[0]; L++) {
        fixture f;
        setup_n(&f, lengths[L]);
        for (int ia = 0; ia < NCOEF; ia++)
            for (int ib = 0; ib < NCOEF; ib++)
                for (int alias = 0; alias < 3; alias++) { /* z apart, z = x, z = y */
                    double a = coefs[ia], b = coefs[ib];
                    int zx = alias == 1 ? 0 : alias == 2 ? 1 : 2;
                    fill(&f, (uint64_t)(ia * 100 + ib * 10 + alias));
                    N_VLinearSum(a, f.lib[0], b, f.lib[1], f.lib[zx]);
                    N_VLinearSum(a, f.fast[0], b, f.fast[1], f.fast[zx]);
                    char what[64];
                    snprintf(what, sizeof what, "linear sum a=%g b=%g alias=%d", a, b, alias);
                    assert_same(&f, what);
                }
        teardown_n(&f);
    }
}

static void test_linear_combination(void **state)
{
    (void)state;
    double c[NV];
    for (size_t L = 0; L < sizeof lengths / sizeof lengths[0]; L++) {
        fixture f;
        setup_n(&f, lengths[L]);
        for (int nvec = 1; nvec < NV; nvec++)
            for (int first = 0; first < NCOEF; first++)
                for (int in_place = 0; in_place < 3; in_place++) {
                    /* z apart, z = X[0], z = the last term (a later term
                     * read after z was written: the kernels hand back) */
                    if (in_place == 2 && nvec < 2)
                        continue;
                    fill(&f, (uint64_t)(nvec * 31 + first * 7 + in_place));
                    for (int k = 0; k < nvec; k++)
                        c[k] = k == 0 ? coefs[first] : coefs[(first + k) % NCOEF] + 0.01 * k;
                    N_Vector Xl[NV], Xf[NV];
                    for (int k = 0; k < nvec; k++) {
                        Xl[k] = f.lib[k];
                        Xf[k] = f.fast[k];
                    }
                    int zk = in_place == 1 ? 0 : in_place == 2 ? nvec - 1 : NV - 1;
                    N_Vector zl = f.lib[zk], zf = f.fast[zk];
                    assert_int_equal(N_VLinearCombination(nvec, c, Xl, zl), 0);
                    assert_int_equal(N_VLinearCombination(nvec, c, Xf, zf), 0);
                    char what[64];
                    snprintf(what, sizeof what, "combination of %d, c0=%g, z mode %d", nvec,
                             c[0], in_place);
                    assert_same(&f, what);
                }
        teardown_n(&f);
    }
}

static void test_scale_abs_inv_norms(void **state)
{
    (void)state;
    for (size_t L = 0; L < sizeof lengths / sizeof lengths[0]; L++) {
        fixture f;
        setup_n(&f, lengths[L]);
        for (int ic = 0; ic < NCOEF; ic++)
            for (int in_place = 0; in_place < 2; in_place++) {
                int z = in_place ? 2 : 4;
                N_VScale(coefs[ic], f.lib[2], f.lib[z]);
                N_VScale(coefs[ic], f.fast[2], f.fast[z]);
                assert_same(&f, "scale");
            }
        fill(&f, 99);
        N_VAbs(f.lib[3], f.lib[5]);
        N_VAbs(f.fast[3], f.fast[5]);
        N_VInv(f.lib[3], f.lib[6]);
        N_VInv(f.fast[3], f.fast[6]);
        assert_same(&f, "abs and inverse");
        double nl = N_VWrmsNorm(f.lib[1], f.lib[2]), nf = N_VWrmsNorm(f.fast[1], f.fast[2]);
        assert_memory_equal(&nl, &nf, sizeof nl);
        nl = N_VWSqrSumLocal(f.lib[1], f.lib[4]);
        nf = N_VWSqrSumLocal(f.fast[1], f.fast[4]);
        assert_memory_equal(&nl, &nf, sizeof nl);
        N_VConst(0.0, f.lib[1]);
        N_VConst(0.0, f.fast[1]);
        nl = N_VWrmsNorm(f.lib[1], f.lib[2]);
        nf = N_VWrmsNorm(f.fast[1], f.fast[2]);
        assert_true(nl == 0.0 && nf == 0.0);
        teardown_n(&f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clones_inherit),
        cmocka_unit_test(test_linear_sum),
        cmocka_unit_test(test_linear_combination),
        cmocka_unit_test(test_scale_abs_inv_norms),
    };
    return cmocka_run_group_tests_name("vector", tests, NULL, NULL);
}
