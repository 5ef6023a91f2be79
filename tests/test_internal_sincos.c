/* The library's own sincos against libm: within one ulp over every joint angle range. */
#include <string.h>
#include "testutil.h"
#include "core/core_internal.h"

static void test_sincos_matches_libm(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 17);
    double worst = 0.0;
    for (int k = 0; k < 2000000; ++k) {
        /* joint angles plus offsets stay far inside ±20 rad */
        const double x = k < 1000000 ? test_rng_uniform(&r, -20.0, 20.0) : test_rng_uniform(&r, -1e-3, 1e-3);
        double s, c;
        irb140_sincos(x, &s, &c);
        const double es = fabs(s - sin(x)), ec = fabs(c - cos(x));
        /* one ulp of the result (and 2^-53 absolute near zero crossings) */
        const double us = fmax(fabs(sin(x)) * 2.3e-16, 1.2e-16), uc = fmax(fabs(cos(x)) * 2.3e-16, 1.2e-16);
        if (es > us || ec > uc) {
            print_error("x = %.17g: sin %.17g vs %.17g, cos %.17g vs %.17g\n", x, s, sin(x), c, cos(x));
            fail();
        }
        worst = fmax(worst, fmax(es, ec));
    }
    assert_true(worst < 2.3e-16);
}

static void test_sincos_special_values(void **state)
{
    (void)state;
    const double xs[] = {0.0, -0.0, 1e-300, TEST_PI / 2, TEST_PI, -TEST_PI, 3 * TEST_PI / 2, 2 * TEST_PI, 400 * TEST_DEG};
    for (size_t k = 0; k < sizeof xs / sizeof xs[0]; ++k) {
        double s, c;
        irb140_sincos(xs[k], &s, &c);
        assert_near(s, sin(xs[k]), 2.3e-16);
        assert_near(c, cos(xs[k]), 2.3e-16);
    }
    /* outside the reduction's range and non-finite: libm's answers */
    double s, c;
    irb140_sincos(1e6, &s, &c);
    assert_true(s == sin(1e6) && c == cos(1e6));
    irb140_sincos(NAN, &s, &c);
    assert_true(isnan(s) && isnan(c));
}

/* The two-angle form (FK and the recursions' joint rotations use it) is the one-angle form
 * on each half, bit for bit, including past 1e5 rad (libm) and non-finite angles. */
static void test_sincos2_equals_sincos(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 23);
    for (int k = 0; k < 200000; ++k) {
        irb140_pair x = {test_rng_uniform(&r, -20.0, 20.0), test_rng_uniform(&r, -4.0, 4.0)};
        if (k == 1) x[1] = 3e5;
        if (k == 2) x[0] = NAN;
        irb140_pair s, c;
        irb140_sincos2(x, &s, &c);
        for (int l = 0; l < 2; ++l) {
            double s1, c1;
            irb140_sincos(x[l], &s1, &c1);
            if (memcmp(&s1, &s[l], sizeof s1) || memcmp(&c1, &c[l], sizeof c1)) {
                print_error("x = %.17g: sin %.17g vs %.17g, cos %.17g vs %.17g\n", x[l], s[l], s1, c[l], c1);
                fail();
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sincos_matches_libm),
        cmocka_unit_test(test_sincos_special_values),
        cmocka_unit_test(test_sincos2_equals_sincos),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
