/*
 * The torque feed-forward (irb140/control/feedforward.h) against independent references: each
 * term set against RNEA's own passes (irb140_rnea, irb140_rnea_ext, irb140_friction_sign) on
 * a model with armature and friction; the lag lead through a first-order lag simulated on a
 * fine grid, where an affine τ_id comes out exact with the lead and T_c·slope behind without
 * it (the closed form of a ramp through 1/(1 + sT)); bad input refused, the output untouched.
 */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "irb140/control/feedforward.h"
#include "irb140/dynamics/dynamics.h"

static void arm_with_drives(irb140_model *m)
{
    irb140_model_reference(m);
    for (int i = 0; i < m->dof; ++i) {
        m->link[i].armature = 0.2 / (i + 1);
        m->link[i].viscous = 6.0 / (i + 1);
        m->link[i].coulomb = 9.0 / (i + 1);
    }
    assert_int_equal(irb140_model_finalize(m, NULL), 0);
}

/* A model with drive terms, its workspace, every feed-forward term, no lag, a fresh state. */
typedef struct fixture {
    irb140_model m;
    irb140_data d;
    irb140_feedforward_config cfg;
    irb140_feedforward_state st;
} fixture;

static void fixture_init(fixture *f)
{
    arm_with_drives(&f->m);
    irb140_data_init(&f->d);
    irb140_feedforward_config_default(&f->cfg, &f->m);
    irb140_feedforward_reset(&f->st);
}

static irb140_reference moving(void)
{
    irb140_reference r;
    memset(&r, 0, sizeof r);
    for (int i = 0; i < 6; ++i) {
        r.q[i] = 0.1 * (i + 1) - 0.3;
        r.qd[i] = (i % 2 ? -0.4 : 0.7) * (1 + 0.1 * i);
        r.qdd[i] = 2.0 - 0.5 * i;
    }
    return r;
}

static void test_terms_against_rnea(void **state)
{
    (void)state;
    fixture f;
    fixture_init(&f);
    const irb140_reference r = moving();
    double want[6], got[6];
    assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, 1e-3, got), 0); /* no lag set: none led */
    assert_int_equal(irb140_rnea(&f.m, &f.d, r.q, r.qd, r.qdd, want), 0);
    for (int i = 0; i < 6; ++i) assert_near(got[i], want[i], 1e-12);

    irb140_rnea_options opt;
    memset(&opt, 0, sizeof opt);
    opt.no_friction = 1;
    f.cfg.terms = IRB140_FF_RIGID_BODY;
    assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, 1e-3, got), 0);
    assert_int_equal(irb140_rnea_ext(&f.m, &f.d, r.q, r.qd, r.qdd, &opt, want), 0);
    for (int i = 0; i < 6; ++i) assert_near(got[i], want[i], 1e-12);

    f.cfg.terms = IRB140_FF_FRICTION;
    assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, 1e-3, got), 0);
    for (int i = 0; i < 6; ++i) assert_near(got[i], f.m.link[i].viscous * r.qd[i] + f.m.link[i].coulomb * (r.qd[i] > 0 ? 1 : -1), 1e-12);

    f.cfg.terms = 0;
    assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, 1e-3, got), 0);
    for (int i = 0; i < 6; ++i) assert_true(got[i] == 0.0);
}

/* y' = (u − y)/T_c with u held over each step of dt, exactly (e^{−h/T} per sub-step). */
static double lag_step(double y, double u, double T, double dt)
{
    return u + (y - u) * exp(-dt / T);
}

/* τ_id(t) = M(q)·α·t + G(q) (q̇* = 0, q̈* = α·t: affine in t), taken at the middle of each
   step it is held over (as the executive does). After the lag has settled, the lagged torque
   is τ_id(t) to O(dt²/T_c) with the lead, and T_c·dτ_id/dt behind without it. */
static double worst_lag_error(unsigned terms, double *slope_out)
{
    fixture f;
    fixture_init(&f);
    f.cfg.terms = terms;
    for (int i = 0; i < 6; ++i) f.cfg.lag[i] = 2e-4;
    const double dt = 1e-5;
    double y[6] = {0}, worst = 0, prev_id = 0, slope = 0;
    irb140_reference r;
    memset(&r, 0, sizeof r);
    for (int k = 0; k <= 400; ++k) {
        const double t = k * dt;
        for (int i = 0; i < 6; ++i) r.qdd[i] = 3.0 * (t + 0.5 * dt);
        double u[6], id[6];
        assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, dt, u), 0);
        assert_int_equal(irb140_rnea(&f.m, &f.d, r.q, r.qd, r.qdd, id), 0);
        /* u is applied over [t, t + dt]; compare the lag's output at its end with τ_id there */
        for (int i = 0; i < 6; ++i) y[i] = k == 0 ? id[i] : lag_step(y[i], u[i], f.cfg.lag[i], dt);
        if (k > 200) {
            const double err = fabs(y[0] - (id[0] + 0.5 * (id[0] - prev_id))); /* τ_id(t + dt) */
            if (err > worst) worst = err;
            slope = (id[0] - prev_id) / dt;
        }
        prev_id = id[0];
    }
    *slope_out = slope;
    return worst;
}

static void test_lag_lead(void **state)
{
    (void)state;
    double slope;
    const double with = worst_lag_error(IRB140_FF_ALL, &slope);
    const double without = worst_lag_error(IRB140_FF_RIGID_BODY | IRB140_FF_FRICTION, &slope);
    const double behind = 2e-4 * slope; /* T_c·dτ/dt: a ramp's lag through 1/(1 + sT_c) */
    assert_true(fabs(slope) > 1.0);
    assert_near(without, fabs(behind), 0.1 * fabs(behind)); /* without the lead: the ramp's lag */
    assert_true(with < 0.1 * fabs(behind));                  /* with it: within a tenth of that */
}

static void test_bad_input(void **state)
{
    (void)state;
    fixture f;
    fixture_init(&f);
    irb140_reference r = moving();
    double tau[6] = {7, 7, 7, 7, 7, 7};
    r.qdd[2] = NAN;
    assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, 1e-3, tau), IRB140_E_NONFINITE);
    r = moving();
    f.cfg.lag[4] = -1e-4;
    assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, 1e-3, tau), IRB140_E_INVAL);
    f.cfg.lag[4] = 0;
    assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, 0.0, tau), IRB140_E_INVAL);
    f.cfg.dof = 5;
    assert_int_equal(irb140_feedforward_step(&f.cfg, &f.st, &f.m, &f.d, &r, 1e-3, tau), IRB140_E_INVAL);
    for (int i = 0; i < 6; ++i) assert_true(tau[i] == 7.0);
    assert_int_equal(irb140_feedforward_step(NULL, &f.st, &f.m, &f.d, &r, 1e-3, tau), IRB140_E_INVAL);
}

static void test_terms_parse(void **state)
{
    (void)state;
    unsigned t = 99;
    assert_int_equal(irb140_feedforward_terms_parse("all", &t), 0);
    assert_int_equal(t, IRB140_FF_ALL);
    assert_int_equal(irb140_feedforward_terms_parse("none", &t), 0);
    assert_int_equal(t, 0);
    assert_int_equal(irb140_feedforward_terms_parse("rigid,lag", &t), 0);
    assert_int_equal(t, IRB140_FF_RIGID_BODY | IRB140_FF_LAG);
    t = 5;
    assert_int_equal(irb140_feedforward_terms_parse("rigid,frict", &t), -1);
    assert_int_equal(irb140_feedforward_terms_parse("", &t), -1);
    assert_int_equal(irb140_feedforward_terms_parse("rigid,", &t), -1);
    assert_int_equal(t, 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_terms_against_rnea),
        cmocka_unit_test(test_lag_lead),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_terms_parse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
