/* Online jerk-limited moves (online_move.h): durations against the closed form of the
 * rest-to-rest double-S profile, a braking move against the closed-form stopping distance,
 * time synchronisation (every joint ends at T), retargeting from a moving state, and bad
 * input refused with the joint named. ruckig comparisons: tests/online/test_online_ruckig.py. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "irb140/irb140.h"

static const irb140_online_limits L = {2.0, 10.0, 100.0};

/* Rest to rest over D: with D large enough to cruise at v_max after reaching a_max,
 * T = D/v + v/a + a/j (Biagiotti & Melchiorri, Trajectory Planning for Automatic Machines, 3.4). */
static void test_rest_to_rest_closed_form(void **state)
{
    (void)state;
    irb140_online_move m;
    const double p0 = 0.3, pf = 0.3 + 3.0;
    assert_int_equal(irb140_online_move_plan(&m, 1, &p0, NULL, NULL, &pf, &L, NULL), 0);
    assert_true(fabs(m.T - (3.0 / 2.0 + 2.0 / 10.0 + 10.0 / 100.0)) < 1e-9);
    /* short move, no cruise, no a_max: T = 4 (D/(2j))^(1/3) */
    const double pf2 = p0 + 0.01;
    assert_int_equal(irb140_online_move_plan(&m, 1, &p0, NULL, NULL, &pf2, &L, NULL), 0);
    assert_true(fabs(m.T - 4.0 * cbrt(0.01 / 200.0)) < 1e-9);
}

/* A stop from v0 (a0 = 0) with v0 >= a²/j: distance v0/2·(v0/a + a/j), time v0/a + a/j. */
static void test_stop_closed_form(void **state)
{
    (void)state;
    irb140_online_move m;
    const double p0 = -1.0, v0 = -1.5;
    assert_int_equal(irb140_online_move_stop(&m, 1, &p0, &v0, NULL, &L, NULL), 0);
    assert_true(fabs(m.T - (1.5 / 10.0 + 10.0 / 100.0)) < 1e-9);
    double p, v, a;
    irb140_online_move_eval(&m, m.T, &p, &v, &a);
    assert_true(fabs(p - (p0 - 0.75 * (1.5 / 10.0 + 0.1))) < 1e-9);
    assert_true(v == 0.0 && a == 0.0);
}

/* Six joints from a moving state: all reach the target together at T (not before). */
static void test_synchronised(void **state)
{
    (void)state;
    irb140_online_limits lim[6];
    for (int i = 0; i < 6; i++) lim[i] = (irb140_online_limits){1.0 + i, 5.0 + 3 * i, 50.0 + 40 * i};
    const double p0[6] = {0, 0.5, -1, 2, 0.1, -0.3}, v0[6] = {0.5, -1, 0, 2, -4.5, 0.1},
                 a0[6] = {0, 3, -5, 0, 10, -2}, pf[6] = {1, 0.4, -1, -2, 0.2, 3};
    irb140_online_move m;
    assert_int_equal(irb140_online_move_plan(&m, 6, p0, v0, a0, pf, lim, NULL), 0);
    double tmax = 0;
    for (int i = 0; i < 6; i++) {
        assert_true(fabs(m.prof[i].t[IRB140_ONLINE_PHASES] - m.T) < 1e-9);
        assert_true(fabs(m.prof[i].p[IRB140_ONLINE_PHASES] - pf[i]) < 1e-9);
        assert_true(fabs(m.prof[i].v[IRB140_ONLINE_PHASES]) < 1e-9);
        tmax = fmax(tmax, m.prof[i].t_min);
    }
    assert_true(fabs(m.T - tmax) < 1e-12);
    /* continuity across the phase boundaries: sample just before and after each */
    for (int i = 0; i < 6; i++)
        for (int k = 1; k < IRB140_ONLINE_PHASES; k++) {
            double pa[6], va[6], aa[6], pb[6], vb[6], ab[6];
            const double tk = m.prof[i].t[k];
            if (tk <= 1e-6 || tk >= m.T - 1e-6) continue;
            irb140_online_move_eval(&m, tk - 1e-9, pa, va, aa);
            irb140_online_move_eval(&m, tk + 1e-9, pb, vb, ab);
            assert_true(fabs(pa[i] - pb[i]) < 1e-8 && fabs(va[i] - vb[i]) < 1e-6 && fabs(aa[i] - ab[i]) < 1e-6);
        }
}

/* Retargeting mid-move: the new move starts in the old one's state, stays within the limits
 * (by sampling), and irb140_online_move_range matches the sampled extremes (it overshoots). */
static void test_retarget_and_range(void **state)
{
    (void)state;
    irb140_online_move a, b;
    const double p0 = 0.0, pf = 2.0, back = 0.5;
    assert_int_equal(irb140_online_move_plan(&a, 1, &p0, NULL, NULL, &pf, &L, NULL), 0);
    double p, v, acc;
    irb140_online_move_eval(&a, 0.9, &p, &v, &acc);
    assert_true(v > 1.0); /* moving forward fast */
    assert_int_equal(irb140_online_move_plan(&b, 1, &p, &v, &acc, &back, &L, NULL), 0);
    double p1, v1, a1;
    irb140_online_move_eval(&b, 0.0, &p1, &v1, &a1);
    assert_true(p1 == p && v1 == v && a1 == acc);
    double lo = p, hi = p, prev_a = acc;
    const double dt = 1e-4;
    for (double t = dt; t <= b.T + dt; t += dt) {
        irb140_online_move_eval(&b, t, &p1, &v1, &a1);
        assert_true(fabs(v1) <= L.v_max * (1 + 1e-9) && fabs(a1) <= L.a_max * (1 + 1e-9));
        assert_true(fabs(a1 - prev_a) <= L.j_max * dt * (1 + 1e-9));
        prev_a = a1;
        lo = fmin(lo, p1);
        hi = fmax(hi, p1);
    }
    assert_true(fabs(p1 - back) < 1e-12);
    double rlo, rhi;
    irb140_online_move_range(&b, 0, &rlo, &rhi);
    assert_true(hi > p + 0.05); /* it overshoots before coming back */
    assert_true(rhi >= hi - 1e-12 && rhi - hi < 1e-6 && fabs(rlo - lo) < 1e-6 && rlo <= lo + 1e-12);
}

static void test_bad_input(void **state)
{
    (void)state;
    irb140_online_move m;
    irb140_error err;
    const double p0 = 0, pf = 1, nan = NAN, fast = 2.5, a_bad = 9.0, v_edge = 1.9;
    irb140_online_limits zero = L;
    zero.j_max = 0;
    memset(&err, 0, sizeof err);
    assert_int_equal(irb140_online_move_plan(&m, 1, &nan, NULL, NULL, &pf, &L, &err), IRB140_E_NONFINITE);
    assert_string_equal(err.key, "joint[0]");
    assert_int_equal(irb140_online_move_plan(&m, 1, &p0, NULL, NULL, &pf, &zero, &err), IRB140_E_INVAL);
    assert_int_equal(irb140_online_move_plan(&m, 1, &p0, &fast, NULL, &pf, &L, &err), IRB140_E_INVAL);
    assert_non_null(strstr(err.message, "v_max"));
    assert_int_equal(irb140_online_move_plan(&m, 1, &p0, &v_edge, &a_bad, &pf, &L, &err), IRB140_E_INVAL);
    assert_non_null(strstr(err.message, "whatever the jerk"));
    assert_int_equal(irb140_online_move_plan(&m, 0, &p0, NULL, NULL, &pf, &L, &err), IRB140_E_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_to_rest_closed_form),
        cmocka_unit_test(test_stop_closed_form),
        cmocka_unit_test(test_synchronised),
        cmocka_unit_test(test_retarget_and_range),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
