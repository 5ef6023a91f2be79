/*
 * A drive's cascaded loops (drive_loop.c) against the closed forms of drive_loop.h: the CSP
 * interpolation (on the interpolated path at the feed-forward speed the output is exactly
 * the torque offset, at every fraction of the period; a position error δ gives −K_v·K_p·δ),
 * a late SYNC (holds the last target, no feed-forward), CSV's reference, the PI's integral
 * (K_v/T_i·e·T_d per step), halt (v_ref = 0, no offset) and the anti-windup (the integral
 * is frozen while the clamp holds in the error's direction and moves again when the error
 * reverses), and the velocity feed-forward closed in a loop: a joint J·q̈ = τ following a ramp
 * at v in CSP settles on the path with it, and v/K_p behind without it (the PI velocity loop
 * holds q̇ = v_ref = K_p·e, the P position loop's steady error).
 */
#include <math.h>
#include "testutil.h"
#include "irb140/drive/drive_loop.h"

static const irb140_drive_loop_gains G = {.kp = 100, .kv = 50, .ti = 0.01, .tau_max = 20};
static const double TD = 1.25e-4;

static void test_csp_interpolation(void **s)
{
    (void)s;
    const irb140_drive_setpoint sp = {.mode = IRB140_LOOP_POSITION, .q0 = 1.0, .q1 = 1.002, .v_off = 0.5,
                                      .tau_off = 3.0, .period = 1e-3};
    irb140_drive_loop l;
    irb140_drive_loop_reset(&l);
    const double v = 0.002 / 1e-3 + 0.5; /* (q1 − q0)/T + 0x60B1 */
    for (int k = 0; k < 8; ++k) {
        const double q = 1.0 + 0.002 * k * TD / 1e-3;
        assert_near(irb140_drive_loop_step(&G, &sp, &l, q, v, TD), 3.0, 1e-9);
    }
    assert_near(l.integral, 0.0, 1e-12);
    /* a position error δ at the SYNC: v_ref = ff − K_p·δ */
    irb140_drive_loop_sync(&l);
    const double delta = 1e-4;
    assert_near(irb140_drive_loop_step(&G, &sp, &l, 1.0 + delta, v, TD), 3.0 - G.kv * G.kp * delta, 1e-9);
    /* the integral after that step: (K_v/T_i)·e·T_d */
    assert_near(l.integral, G.kv / G.ti * (-G.kp * delta) * TD, 1e-12);
}

static void test_late_sync_holds(void **s)
{
    (void)s;
    const irb140_drive_setpoint sp = {.mode = IRB140_LOOP_POSITION, .q0 = 0.0, .q1 = 0.01, .period = 1e-3};
    irb140_drive_loop l;
    irb140_drive_loop_reset(&l);
    l.t = 1.5e-3; /* past the period: q_ref = q1, no feed-forward */
    assert_near(irb140_drive_loop_step(&G, &sp, &l, 0.01, 0.0, TD), 0.0, 1e-12);
}

static void test_csv_and_halt(void **s)
{
    (void)s;
    irb140_drive_setpoint sp = {.mode = IRB140_LOOP_VELOCITY, .v = 0.3, .v_off = 0.1, .tau_off = 2.0, .period = 1e-3};
    irb140_drive_loop l;
    irb140_drive_loop_reset(&l);
    assert_near(irb140_drive_loop_step(&G, &sp, &l, 5.0, 0.2, TD), G.kv * 0.2 + 2.0, 1e-9);
    irb140_drive_loop_reset(&l);
    sp.halted = 1; /* v_ref = 0, no torque offset */
    assert_near(irb140_drive_loop_step(&G, &sp, &l, 5.0, 0.2, TD), -G.kv * 0.2, 1e-9);
}

static void test_anti_windup(void **s)
{
    (void)s;
    const irb140_drive_setpoint sp = {.mode = IRB140_LOOP_VELOCITY, .v = 10.0, .period = 1e-3};
    irb140_drive_loop l;
    irb140_drive_loop_reset(&l);
    for (int k = 0; k < 100; ++k) assert_near(irb140_drive_loop_step(&G, &sp, &l, 0, 0, TD), G.tau_max, 0);
    assert_true(l.limited);
    assert_near(l.integral, 0.0, 0); /* frozen from the first clamped step */
    /* the error reverses: K_v·e within the limit, the integral moves at once */
    assert_near(irb140_drive_loop_step(&G, &sp, &l, 0, 10.1, TD), -G.kv * 0.1, 1e-9);
    assert_false(l.limited);
    assert_near(l.integral, G.kv / G.ti * (-0.1) * TD, 1e-12);
}

/* A ramp q*(t) = v·t through the drive's CSP loop on J·q̈ = τ, 1 kHz SYNCs, 8 kHz loop; the
   steady following error after 1 s. v_off = −(q1 − q0)/T cancels the interpolation's
   velocity feed-forward (the same as a drive without one). */
static double ramp_following_error(int with_velocity_feedforward)
{
    const double J = 0.05, v = 0.4, T = 1e-3;
    irb140_drive_loop l;
    irb140_drive_loop_reset(&l);
    double q = 0, qd = 0, t = 0;
    for (int k = 0; k < 1000; ++k) {
        const irb140_drive_setpoint sp = {.mode = IRB140_LOOP_POSITION, .q0 = v * k * T, .q1 = v * (k + 1) * T,
                                          .v_off = with_velocity_feedforward ? 0.0 : -v, .period = T};
        irb140_drive_loop_sync(&l);
        for (int j = 0; j < 8; ++j) {
            const double tau = irb140_drive_loop_step(&G, &sp, &l, q, qd, TD);
            /* exact for constant τ over the step */
            q += qd * TD + 0.5 * tau / J * TD * TD;
            qd += tau / J * TD;
            t += TD;
        }
    }
    return v * t - q;
}

static void test_velocity_feedforward_dropped(void **s)
{
    (void)s;
    const double behind = 0.4 / G.kp; /* v/K_p */
    const double with = ramp_following_error(1), without = ramp_following_error(0);
    assert_true(fabs(with) < 0.01 * behind);
    assert_near(without, behind, 0.02 * behind);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csp_interpolation),
        cmocka_unit_test(test_late_sync_holds),
        cmocka_unit_test(test_csv_and_halt),
        cmocka_unit_test(test_anti_windup),
        cmocka_unit_test(test_velocity_feedforward_dropped),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
