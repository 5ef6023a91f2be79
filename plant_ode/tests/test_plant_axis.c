/*
 * The plant's CiA 402 drives (plant_axis.c) on the ODE arm, in virtual time (one call per
 * control period, no bus): the state machine through control words (CiA 402 table 5, status
 * word values of table 30, halt and mode-specific bits accepted), each mode against a
 * closed form or a physical law (CST: 0x6077 = the commanded per mille; CSP following a ramp
 * at its speed; CSP holding a pose:
 * the torque it settles to is the gravity torque of the library's RNEA, a second
 * implementation of the arm's dynamics; CSV: the commanded velocity), the scaling
 * (0x608F · 0x6091 increments are one shaft revolution), the following-error fault exactly
 * after 0x6066 ms, the position-limit and over-current faults and the 0x6007 reactions.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include <math.h>
#include "plant_axis.h"
#include "plant_sim.h"

#define PERIOD 1e-3
#define N 6
#define PI 3.14159265358979323846

static irb140_model g_model;
static irb140_drive_profile g_ideal;
static plant_sim sim;
static plant_axis ax[N];

static int setup_group(void **s)
{
    (void)s;
    plant_ode_init();
    irb140_error err;
    if (irb140_model_load(IRB140_MODELS_DIR "/irb140.yaml", &g_model, &err)) return -1;
    if (irb140_drive_profile_load(IRB140_MODELS_DIR "/irb140-drives.yaml", "ideal", &g_ideal, &err)) return -1;
    return 0;
}

static int teardown_group(void **s) { (void)s; plant_ode_close(); return 0; }

static void make(const double *q0, const irb140_drive_profile *prof)
{
    if (sim.arm) plant_sim_free(&sim);
    assert_int_equal(plant_sim_init(&sim, &g_model, prof, q0, NULL, 5e-4, 2, 1), 0);
    plant_sim_set_integrator(&sim, PLANT_RICHARDSON);
    for (int i = 0; i < N; ++i) plant_axis_init(&ax[i], &sim.drives, i, &g_model.link[i], PERIOD);
}

static int setup(void **s)
{
    (void)s;
    static const double q0[N] = {0, 0.3, -0.4, 0, 0.5, 0};
    make(q0, &g_ideal);
    return 0;
}

static int teardown(void **s) { (void)s; plant_sim_free(&sim); sim.arm = NULL; return 0; }

static void cw(int i, uint16_t w)
{
    ax[i].o.controlword = w;
    plant_axis_controlword(&ax[i]);
}

/* One period: commands, physics, feedback; returns the EMCY codes raised (last nonzero). */
static uint16_t period(void)
{
    uint16_t code = 0, c;
    for (int i = 0; i < N; ++i)
        if ((c = plant_axis_command(&ax[i], sim.q[i], sim.qd[i]))) code = c;
    plant_sim_period(&sim);
    for (int i = 0; i < N; ++i)
        if ((c = plant_axis_feedback(&ax[i], sim.q[i], sim.qd[i]))) code = c;
    return code;
}

static void enable_all(int8_t mode)
{
    for (int i = 0; i < N; ++i) {
        ax[i].o.mode = mode;
        ax[i].o.target_position = ax[i].o.position_actual;
        cw(i, 0x06), cw(i, 0x07), cw(i, 0x0F);
    }
}

static void test_state_machine(void **s)
{
    (void)s;
    period();
    /* SWITCH ON DISABLED: xxxx xxxx x1xx 0000 (table 30), remote, brake engaged */
    assert_int_equal(ax[0].o.statusword & 0x4F, 0x40);
    assert_true(ax[0].o.statusword & IRB140_402_SW_REMOTE);
    assert_true(ax[0].o.statusword & IRB140_402_SW_BRAKE_ENGAGED);
    ax[0].o.target_position = ax[0].o.position_actual;
    ax[0].o.mode = IRB140_402_MODE_CSP;
    cw(0, 0x0006 | 0x0070); /* shutdown with the mode-specific bits */
    period();
    assert_int_equal(ax[0].o.statusword & 0x6F, 0x21);
    cw(0, 0x0007 | 0x0100); /* switch on, halt set */
    period();
    assert_int_equal(ax[0].o.statusword & 0x6F, 0x23);
    cw(0, 0x010F);
    period();
    assert_int_equal(ax[0].o.statusword & 0x6F, 0x27);
    assert_false(ax[0].o.statusword & IRB140_402_SW_BRAKE_ENGAGED);
    assert_false(ax[0].o.statusword & IRB140_402_SW_FOLLOWS_TARGET); /* halted */
    assert_int_equal(ax[0].o.mode_display, IRB140_402_MODE_CSP);
    cw(0, 0x000F);
    period();
    assert_true(ax[0].o.statusword & IRB140_402_SW_FOLLOWS_TARGET);
    /* quick stop (0x605A = 2): QUICK STOP ACTIVE, then SWITCH ON DISABLED once stopped */
    cw(0, 0x000B);
    assert_int_equal(sim.drives.sm[0].state, IRB140_DS_QUICK_STOP_ACTIVE);
    for (int k = 0; k < 50; ++k) period();
    assert_int_equal(ax[0].o.statusword & 0x4F, 0x40);
    /* a fault, then the fault reset's rising edge */
    plant_drives_fault(&sim.drives, 0, IRB140_CO_EMCY_GENERIC);
    period();
    assert_int_equal(ax[0].o.statusword & 0x4F, 0x08);
    assert_int_equal(ax[0].o.error_code, IRB140_CO_EMCY_GENERIC);
    cw(0, 0x0080);
    period();
    assert_int_equal(ax[0].o.statusword & 0x4F, 0x40);
    assert_int_equal(ax[0].o.error_code, 0);
}

static void test_scaling(void **s)
{
    (void)s;
    for (int i = 0; i < N; ++i) {
        const irb140_cia402_objects *o = &ax[i].o;
        const double inc_per_shaft_rev =
            (double)o->encoder_increments / o->encoder_revolutions * o->gear_motor_revolutions / o->gear_shaft_revolutions;
        assert_true(fabs(plant_axis_rad_of_inc(&ax[i], inc_per_shaft_rev) - 2 * PI) < 1e-12);
        assert_int_equal(o->rated_torque, (uint32_t)lround(g_ideal.joint[i].rated_torque * 1000));
        assert_int_equal(o->interpolation_value, 1);
        assert_int_equal(o->interpolation_index, -3);
    }
    /* a gear ratio that is not whole: n/1000 */
    irb140_drive_profile p = g_ideal;
    p.joint[1].gear_ratio = 117.5;
    make(sim.q, &p);
    assert_int_equal(ax[1].o.gear_motor_revolutions, 117500);
    assert_int_equal(ax[1].o.gear_shaft_revolutions, 1000);
}

static void test_cst(void **s)
{
    (void)s;
    enable_all(IRB140_402_MODE_CST);
    ax[0].o.target_torque = 1234;
    ax[0].o.torque_offset = -34;
    plant_axis_command(&ax[0], sim.q[0], sim.qd[0]);
    /* τ = N·1200‰·rated, i = τ/(N·k_t) */
    const irb140_drive_params *p = &g_ideal.joint[0];
    assert_true(fabs(sim.drives.i_cmd[0] - 1.2 * p->rated_torque / p->torque_constant) < 1e-12);
    period();
    assert_int_equal(ax[0].o.torque_actual, 1200);
    assert_int_equal(ax[0].o.current_actual, 1200);
}

static void test_csp_holds_against_gravity(void **s)
{
    (void)s;
    period();
    enable_all(IRB140_402_MODE_CSP);
    double q_target[N];
    for (int i = 0; i < N; ++i) q_target[i] = plant_axis_rad_of_inc(&ax[i], ax[i].o.target_position);
    for (int k = 0; k < 3000; ++k) {
        const uint16_t c = period();
        if (c) { for (int i = 0; i < N; ++i) fprintf(stderr, "k %d joint %d q %g target %g qd %g\n", k, i + 1, sim.q[i], q_target[i], sim.qd[i]); }
        assert_int_equal(c, 0);
    }
    irb140_data d;
    irb140_data_init(&d);
    const double zero[N] = {0};
    double g[N];
    assert_int_equal(irb140_rnea(&sim.model, &d, sim.q, zero, zero, g), 0);
    for (int i = 0; i < N; ++i) {
        assert_true(fabs(sim.q[i] - q_target[i]) < 1e-4);
        const double tau = plant_axis_joint_torque_of_permille(&ax[i], ax[i].o.torque_actual);
        const double lsb = plant_axis_joint_torque_of_permille(&ax[i], 1.0);
        if (fabs(tau - g[i]) > 2 * lsb + 1e-3 * fabs(g[i]))
            fail_msg("joint %d: held with %.5f N·m, gravity %.5f N·m", i + 1, tau, g[i]);
        assert_true(ax[i].o.statusword & IRB140_402_SW_FOLLOWS_TARGET);
    }
}

static void test_csv_velocity(void **s)
{
    (void)s;
    period();
    enable_all(IRB140_402_MODE_CSP);
    ax[0].o.mode = IRB140_402_MODE_CSV;
    const double v = 0.5; /* rad/s on the vertical axis 1 */
    ax[0].o.target_velocity = (int32_t)lround(v * g_ideal.joint[0].encoder_counts / (2 * PI));
    for (int k = 0; k < 500; ++k) period();
    assert_int_equal(ax[0].o.mode_display, IRB140_402_MODE_CSV);
    assert_true(fabs(sim.qd[0] - v) < 1e-3);
    assert_true(abs(ax[0].o.velocity_actual - ax[0].o.target_velocity) < ax[0].o.target_velocity / 500);
}

/* CSP ramp on the vertical axis: the velocity reference comes from successive targets over
   0x60C2, so the axis follows at the ramp's speed with a bounded lag. */
static void test_csp_ramp(void **s)
{
    (void)s;
    period();
    enable_all(IRB140_402_MODE_CSP);
    const double v = 0.4, inc_per_rad = g_ideal.joint[0].encoder_counts / (2 * PI);
    const double start = ax[0].o.target_position;
    for (int k = 1; k <= 1500; ++k) {
        ax[0].o.target_position = (int32_t)lround(start + v * k * PERIOD * inc_per_rad);
        assert_int_equal(period(), 0);
    }
    const double target = plant_axis_rad_of_inc(&ax[0], ax[0].o.target_position);
    assert_true(fabs(sim.qd[0] - v) < 1e-3 * v + 1e-4);
    /* each target is the position for the period's end: reached, to a tenth of a step v·T */
    if (fabs(sim.q[0] - target) > 0.1 * v * PERIOD) fail_msg("lag %g rad", sim.q[0] - target);
}

static void test_following_error(void **s)
{
    (void)s;
    period();
    enable_all(IRB140_402_MODE_CSP);
    ax[0].o.following_error_window = 1000;
    ax[0].o.following_error_timeout = 10;
    period();
    ax[0].o.target_position += 1000000; /* 0.37 rad at 2^24 increments per revolution */
    ax[0].have_prev = 0;                /* no velocity feed-forward from the jump */
    int k = 0;
    uint16_t code = 0;
    while (!code && k < 100) code = period(), ++k;
    assert_int_equal(code, IRB140_CO_EMCY_FOLLOWING_ERROR);
    assert_int_equal(k, 11); /* beyond the window for more than 10 ms: the 11th period */
    assert_true(ax[0].o.statusword & IRB140_402_SW_FOLLOWING_ERROR);
    assert_int_equal(ax[0].o.statusword & 0x4F, 0x08);
}

static void test_position_limit_and_over_current(void **s)
{
    (void)s;
    double q0[N] = {0, 0.3, -0.4, 0, 0.5, 0};
    q0[4] = g_model.link[4].q_max + 0.01;
    make(q0, &g_ideal);
    assert_int_equal(period(), IRB140_CO_EMCY_POSITION_LIMIT);
    assert_int_equal(ax[4].o.error_code, IRB140_CO_EMCY_POSITION_LIMIT);
    assert_true(ax[4].o.statusword & IRB140_402_SW_INTERNAL_LIMIT);
    irb140_drive_profile p = g_ideal;
    p.joint[0].current_limit = 5.0;
    q0[4] = 0.5;
    make(q0, &p);
    enable_all(IRB140_402_MODE_CST);
    /* 1.0 A = 1 N·m·1000/10 N·m ‰: 10.1 A is above twice the limit */
    ax[0].o.target_torque = 1010;
    assert_int_equal(plant_axis_command(&ax[0], sim.q[0], sim.qd[0]), IRB140_EMCY_OVER_CURRENT);
    assert_int_equal(sim.drives.sm[0].fault_code, 0x2310);
}

static void test_connection_lost(void **s)
{
    (void)s;
    period();
    enable_all(IRB140_402_MODE_CSP);
    period();
    ax[0].o.abort_connection_option = IRB140_402_ABORT_FAULT;
    ax[1].o.abort_connection_option = IRB140_402_ABORT_QUICK_STOP;
    ax[2].o.abort_connection_option = IRB140_402_ABORT_DISABLE_VOLTAGE;
    ax[3].o.abort_connection_option = IRB140_402_ABORT_NO_ACTION;
    assert_int_equal(plant_axis_connection_lost(&ax[0]), IRB140_CO_EMCY_HEARTBEAT);
    assert_int_equal(plant_axis_connection_lost(&ax[1]), 0);
    plant_axis_connection_lost(&ax[2]);
    plant_axis_connection_lost(&ax[3]);
    assert_int_equal(sim.drives.sm[1].state, IRB140_DS_QUICK_STOP_ACTIVE);
    assert_int_equal(sim.drives.sm[2].state, IRB140_DS_SWITCH_ON_DISABLED);
    assert_int_equal(sim.drives.sm[3].state, IRB140_DS_OPERATION_ENABLED);
    period();
    assert_int_equal(ax[0].o.statusword & 0x4F, 0x08);
    assert_int_equal(ax[0].o.error_code, 0x8130);
    assert_true(ax[0].o.statusword & IRB140_402_SW_SYNC_MISSED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_state_machine, setup, teardown),
        cmocka_unit_test_setup_teardown(test_scaling, setup, teardown),
        cmocka_unit_test_setup_teardown(test_cst, setup, teardown),
        cmocka_unit_test_setup_teardown(test_csp_holds_against_gravity, setup, teardown),
        cmocka_unit_test_setup_teardown(test_csv_velocity, setup, teardown),
        cmocka_unit_test_setup_teardown(test_csp_ramp, setup, teardown),
        cmocka_unit_test_setup_teardown(test_following_error, setup, teardown),
        cmocka_unit_test_setup_teardown(test_position_limit_and_over_current, setup, teardown),
        cmocka_unit_test_setup_teardown(test_connection_lost, setup, teardown),
    };
    return cmocka_run_group_tests(tests, setup_group, teardown_group);
}
