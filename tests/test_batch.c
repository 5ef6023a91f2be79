/*
 * The batched forms (irb140_*_batch) against the single forms, state by state, bit for bit:
 * the lanes do the single form's operations in the same order, and nothing fuses a·b + c
 * into one FMA on either side: the library is ISO C99 (CMAKE_C_EXTENSIONS OFF, -std=c99), in
 * which GCC does not contract (-ffp-contract=off), so this holds with -march=native too
 * (checked). Clang contracts within an expression by default; built so with FMA available,
 * the comparison is within 1e-14 relative instead. Every kernel (generic lanes, AVX2 lanes when
 * the CPU has AVX2, the single form state by state) is checked, for N that is and is not a
 * multiple of the 4 lanes, on three model variants (reference; tool and payload; drive
 * terms), with angles over the joint ranges and over ±20 rad (every quadrant of sin/cos) and
 * one beyond 1e5 rad (the libm fallback). NaN/Inf states get the single form's code and
 * untouched outputs while the others are computed.
 */
#include <string.h>
#include "testutil.h"

#define DOF 6
#define NMAX 1027 /* 4·256 + 3 */

typedef struct variant {
    double tool_length, payload_mass, armature, viscous, coulomb;
} variant;
static const variant variants[] = {
    {0.0, 0.0, 0.0, 0.0, 0.0}, {0.12, 4.5, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.35, 2.0, 1.5}};

static double q[NMAX * DOF], qd[NMAX * DOF], x[NMAX * DOF]; /* x: q̈ for RNEA, τ for ABA */
static double out[(NMAX + 1) * 36], ref[36]; /* one state more: nothing written there */
static int status[NMAX];

static void build_variant(const variant *v, irb140_model *m)
{
    irb140_model_reference(m);
    m->tool_length = v->tool_length;
    if (v->payload_mass > 0.0) {
        const double com[3] = {0.02, -0.01, 0.08}, I[6] = {0.012, 0.011, 0.008, 0.0005, -0.0003, 0.0002};
        m->payload.mass = v->payload_mass;
        memcpy(m->payload.com, com, sizeof com);
        memcpy(m->payload.inertia, I, sizeof I);
    }
    for (int i = 0; i < DOF; ++i) {
        m->link[i].armature = v->armature / (i + 1);
        m->link[i].viscous = v->viscous / (i + 1);
        m->link[i].coulomb = v->coulomb / (i + 1);
    }
    assert_int_equal(irb140_model_finalize(m, NULL), IRB140_OK);
}

/* States: the first third over ±20 rad, the rest in the joint ranges; q̇ sometimes exactly 0. */
static void fill_states(test_rng *r, const irb140_model *m, int n)
{
    for (int k = 0; k < n; ++k) {
        if (k < n / 3) test_random_vec(r, DOF, 20.0, q + k * DOF);
        else test_random_q(r, m, 0.0, q + k * DOF);
        test_random_vec(r, DOF, 2.0, qd + k * DOF);
        test_random_vec(r, DOF, 5.0, x + k * DOF);
        if (k % 7 == 0) qd[k * DOF + k % DOF] = 0.0;
    }
    if (n > 5) q[5 * DOF + 3] = 2.5e5; /* beyond the reduction's range: libm */
}

static void assert_same(const double *a, const double *b, int count, int fn, int k)
{
    for (int i = 0; i < count; ++i) {
#if defined(__clang__) && defined(__FMA__)
        const int same = fabs(a[i] - b[i]) <= 1e-14 * fmax(1.0, fabs(b[i]));
#else
        const int same = memcmp(&a[i], &b[i], sizeof a[i]) == 0;
#endif
        if (!same) {
            print_error("function %d, state %d, output %d: batch %.17g, single %.17g\n", fn, k, i, a[i], b[i]);
            fail();
        }
    }
}

/* Run function fn (0 FK, 1 RNEA, 2 CRBA, 3 ABA) batched; returns its return code. */
static int run_batch(int fn, const irb140_model *m, irb140_batch_data *w, int n)
{
    switch (fn) {
    case 0: return irb140_fk_batch(m, w, (size_t)n, q, (irb140_transform *)out, status);
    case 1: return irb140_rnea_batch(m, w, (size_t)n, q, qd, x, out, status);
    case 2: return irb140_crba_batch(m, w, (size_t)n, q, out, status);
    default: return irb140_aba_batch(m, w, (size_t)n, q, qd, x, out, status);
    }
}

/* The single form for state k into ref; returns its code and the output's length. */
static int run_single(int fn, const irb140_model *m, irb140_data *d, int k, int *count)
{
    const double *qk = q + k * DOF, *qdk = qd + k * DOF, *xk = x + k * DOF;
    switch (fn) {
    case 0: *count = 12; return irb140_fk(m, d, qk, (irb140_transform *)ref);
    case 1: *count = DOF; return irb140_rnea(m, d, qk, qdk, xk, ref);
    case 2: *count = DOF * DOF; return irb140_crba(m, d, qk, ref);
    default: *count = DOF; return irb140_aba(m, d, qk, qdk, xk, ref);
    }
}

/* Batch of n against the single form for every function, on the path `path`. */
static void check_all(const irb140_model *m, int path, int n)
{
    irb140_batch_data w;
    irb140_data d;
    irb140_batch_data_init(&w);
    w.path = path;
    for (int fn = 0; fn < 4; ++fn) {
        for (int i = 0; i < (NMAX + 1) * 36; ++i) out[i] = 12345.0;
        const int rc = run_batch(fn, m, &w, n);
        int first_rc = 0, count = 0;
        for (int k = 0; k < n; ++k) {
            const int single = run_single(fn, m, &d, k, &count);
            if (single && !first_rc) first_rc = single;
            assert_int_equal(status[k], single);
            if (single == 0) assert_same(out + k * count, ref, count, fn, k);
            else
                for (int i = 0; i < count; ++i) assert_true(out[k * count + i] == 12345.0);
        }
        assert_int_equal(rc, first_rc);
        /* nothing written past the n states */
        assert_true(out[n * count] == 12345.0);
    }
}

static const int sizes[] = {1, 2, 3, 4, 5, 7, 8, 1024, NMAX};

static void for_every_kernel(void (*check)(const irb140_model *, int, int))
{
    test_rng r;
    test_rng_seed(&r, 2026);
    irb140_batch_data w;
    irb140_batch_data_init(&w);
    w.path = IRB140_BATCH_AVX2;
    const int avx2 = irb140_batch_path_used(&w) == IRB140_BATCH_AVX2;
    print_message("kernels checked: generic, single%s\n", avx2 ? ", avx2" : " (this CPU has no AVX2)");
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; ++v) {
        irb140_model m;
        build_variant(&variants[v], &m);
        for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
            fill_states(&r, &m, sizes[s]);
            check(&m, IRB140_BATCH_GENERIC, sizes[s]);
            check(&m, IRB140_BATCH_SINGLE, sizes[s]);
            if (avx2) check(&m, IRB140_BATCH_AVX2, sizes[s]);
        }
    }
}

static void test_batch_equals_single(void **state)
{
    (void)state;
    for_every_kernel(check_all);
}

/* NaN and Inf in some states (the last one too, which the tail lanes mirror). */
static void check_nonfinite(const irb140_model *m, int path, int n)
{
    if (n < 8) return;
    q[2 * DOF + 1] = NAN;
    qd[5 * DOF + 4] = INFINITY; /* q̇ only matters to RNEA and ABA */
    x[6 * DOF] = -INFINITY;
    q[(n - 1) * DOF + 5] = NAN;
    check_all(m, path, n);
}

static void test_batch_nonfinite_states(void **state)
{
    (void)state;
    for_every_kernel(check_nonfinite);
}

/* A massless last link without armature: D_6 = 0, every state IRB140_E_NOT_POSDEF in both forms. */
static void test_batch_aba_not_posdef(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    m.link[5].body.mass = 0.0;
    for (int k = 0; k < 6; ++k) m.link[5].body.inertia[k] = 0.0;
    assert_int_equal(irb140_model_finalize(&m, NULL), IRB140_OK);
    test_rng r;
    test_rng_seed(&r, 7);
    fill_states(&r, &m, 6);
    check_all(&m, IRB140_BATCH_AUTO, 6);
    assert_int_equal(status[0], IRB140_E_NOT_POSDEF);
}

static void test_batch_bad_arguments(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    irb140_batch_data w;
    irb140_batch_data_init(&w);
    double v[DOF] = {0};
    irb140_transform T;
    assert_int_equal(irb140_fk_batch(NULL, &w, 1, v, &T, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_fk_batch(&m, NULL, 1, v, &T, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_fk_batch(&m, &w, 1, NULL, &T, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_rnea_batch(&m, &w, 1, v, NULL, v, v, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_crba_batch(&m, &w, 1, v, NULL, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_aba_batch(&m, &w, 1, v, v, v, NULL, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_rnea_batch(&m, &w, 0, NULL, NULL, NULL, NULL, NULL), IRB140_OK);
    irb140_model unfinished = m;
    unfinished.finalized = 0;
    assert_int_equal(irb140_aba_batch(&unfinished, &w, 1, v, v, v, v, NULL), IRB140_E_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_batch_equals_single),
        cmocka_unit_test(test_batch_nonfinite_states),
        cmocka_unit_test(test_batch_aba_not_posdef),
        cmocka_unit_test(test_batch_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
