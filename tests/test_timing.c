/*
 * Time-optimal timing (timing.h): the solver against the closed-form time-optimal joint move
 * (bang-bang / trapezoid under velocity and acceleration bounds), the thesis trajectory at
 * `speed: max` checked at every millisecond by the trajectory checker and by torques from
 * M(q)q̈ + C(q, q̇)q̇ + G(q) (CRBA, Coriolis, gravity: a second algorithm beside the RNEA of the
 * timing layer), the profile's tightness (some limit is reached), the speed fraction's
 * duration T* ÷ f, the refusal naming joint and limit, and the program format's `speed`.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"

static irb140_model model;
static irb140_data data;

static int setup(void **state)
{
    (void)state;
    irb140_model_reference(&model);
    assert_int_equal(irb140_model_finalize(&model, 0), 0);
    irb140_data_init(&data);
    return 0;
}

/* Workspace for `segs` segments at grid n (the test's setup allocation). */
static double *workspace(irb140_timing_workspace *ws, int n, int segs)
{
    const size_t len = irb140_timing_workspace_doubles(n, segs);
    double *mem = malloc(len * sizeof *mem);
    assert_non_null(mem);
    assert_int_equal(irb140_timing_workspace_init(ws, mem, len, n, segs), 0);
    return mem;
}

/* Every move of the thesis program at max_speed f. */
static void thesis_at(irb140_program *p, double f)
{
    irb140_program_thesis(p, 0);
    for (int i = 0; i < p->count; ++i) {
        p->move[i].duration = 0.0;
        p->move[i].max_speed = f;
    }
}

/* τ = M q̈ + C q̇ + G by CRBA, Coriolis and gravity, |τ_j| <= tau_max_j at every step dt. */
static void assert_torques_by_crba(const irb140_trajectory *tr, double dt, double *peak)
{
    irb140_trajectory_cursor cur;
    irb140_trajectory_cursor_reset(&cur);
    memset(peak, 0, 6 * sizeof *peak);
    for (double t = 0.0; t <= tr->duration; t += dt) {
        irb140_trajectory_point p;
        double M[36], c[6], g[6];
        assert_int_equal(irb140_trajectory_sample(tr, &model, &data, t, &cur, &p), 0);
        assert_int_equal(irb140_crba(&model, &data, p.q, M), 0);
        assert_int_equal(irb140_coriolis(&model, &data, p.q, p.qd, c), 0);
        assert_int_equal(irb140_gravity(&model, &data, p.q, g), 0);
        for (int j = 0; j < 6; ++j) {
            double tau = c[j] + g[j];
            for (int k = 0; k < 6; ++k) tau += M[6 * j + k] * p.qdd[k];
            peak[j] = fmax(peak[j], fabs(tau));
            if (fabs(tau) > model.link[j].tau_max * (1.0 + 1e-9))
                fail_msg("t = %.4f s: joint %d torque %.6g beyond %.6g", t, j + 1, tau,
                         model.link[j].tau_max);
        }
    }
}

/* A MoveJ with torque limits out of the way: the time-optimal motion along a line in joint
 * space under |q̇_j| <= v_j, |q̈_j| <= a_j is the trapezoid (or triangle) in s of the tightest
 * joint: ṡ <= V = min v_j/|Δq_j|, |s̈| <= A = min a_j/|Δq_j|, T = 1/V + V/A or 2/√A. */
static void test_movej_closed_form(void **state)
{
    (void)state;
    static const double dq[2][6] = {{1.0, -0.6, 0.8, 2.0, -1.2, 2.5},   /* reaches its cruise */
                                    {0.2, -0.1, 0.15, 0.3, 0.1, -0.25}}; /* triangle */
    irb140_model m = model;
    for (int j = 0; j < 6; ++j) m.link[j].tau_max = 1e9;
    assert_int_equal(irb140_model_finalize(&m, 0), 0);
    for (int c = 0; c < 2; ++c) {
        irb140_program p;
        memset(&p, 0, sizeof p);
        p.start.kind = IRB140_TARGET_JOINTS;
        p.start.q[1] = 0.2;
        p.count = 1;
        irb140_move_init(&p.move[0], IRB140_MOVE_J);
        p.move[0].to.kind = IRB140_TARGET_JOINTS;
        for (int j = 0; j < 6; ++j) p.move[0].to.q[j] = p.start.q[j] + dq[c][j];
        p.move[0].max_speed = 1.0;
        double V = INFINITY, A = INFINITY;
        for (int j = 0; j < 6; ++j) {
            V = fmin(V, m.link[j].qd_max / fabs(dq[c][j]));
            A = fmin(A, m.link[j].qdd_max / fabs(dq[c][j]));
        }
        const double T = V * V / A >= 1.0 ? 2.0 / sqrt(A) : 1.0 / V + V / A;
        irb140_trajectory tr;
        assert_int_equal(irb140_trajectory_build(&m, &p, 0, &tr, 0, 0), 0);
        assert_int_equal(tr.pending, 1);
        irb140_trajectory_point pt;
        assert_int_equal(irb140_trajectory_sample(&tr, &m, &data, 0.0, 0, &pt), IRB140_E_STATE);
        irb140_timing_workspace ws;
        const int n = 2000;
        double *mem = workspace(&ws, n, 1);
        irb140_timing_options o = {n, 0, -1.0, 1e-3}; /* no margin: the exact optimum on the grid */
        irb140_error err;
        int rc = irb140_timing_apply(&m, &data, &tr, &o, &ws, 0, &err);
        /* at the exact limits the 1 ms check may see rounding at a bound (the sets' relative
           slack of 1e-10 over a step of 1/2000): within 1e-6 */
        if (rc) assert_int_equal(irb140_trajectory_check(&m, &data, &tr, 1e-3, 1.0 + 1e-6, 0, &err), 0);
        printf("case %d: T = %.6f s, closed form %.6f s\n", c, tr.duration, T);
        assert_true(fabs(tr.duration - T) <= 2e-3 * T);
        free(mem);
    }
}

/* The thesis program, every move at `speed: max`: within every limit at every millisecond
 * (trajectory checker, CRBA torques), and tight (at 99 % of the limits some check fails). */
static void test_thesis_max(void **state)
{
    (void)state;
    irb140_program p;
    thesis_at(&p, 1.0);
    irb140_trajectory tr;
    irb140_error err;
    assert_int_equal(irb140_trajectory_build(&model, &p, 0, &tr, 0, &err), 0);
    assert_int_equal(tr.pending, 9);
    irb140_timing_workspace ws;
    double *mem = workspace(&ws, 400, 9);
    irb140_trajectory_violation v;
    int rc = irb140_timing_apply(&model, &data, &tr, 0, &ws, &v, &err);
    if (rc) fail_msg("%s", err.message);
    assert_true(tr.checked);
    assert_int_equal(tr.pending, 0);
    assert_int_equal(irb140_trajectory_check(&model, &data, &tr, 1e-3, 1.0, 0, 0), 0);
    double peak[6];
    assert_torques_by_crba(&tr, 1e-3, peak);
    printf("thesis at max: %.4f s (thesis 18 s without waits); peak torques", tr.duration);
    for (int j = 0; j < 6; ++j) printf(" %.1f", peak[j]);
    printf(" N·m\n");
    assert_true(tr.duration < 18.0);
    /* tight: the solver ran at 99 % of the limits; at 98 % some limit must be broken */
    const int vel_acc = irb140_trajectory_check(&model, &data, &tr, 1e-3, 0.98, 0, 0);
    const int torque = irb140_timing_check_torque(&model, &data, &tr, 1e-3, 0.98, 0, 0, 0);
    assert_true(vel_acc != 0 || torque != 0);
    assert_int_equal(irb140_trajectory_check(&model, &data, &tr, 1e-3, 1.0, 0, 0), 0);
    free(mem);
}

/* speed 80 %: ṡ = 0.8·ṡ*, so each time-optimal move lasts T* ÷ 0.8. */
static void test_fraction(void **state)
{
    (void)state;
    double T[2];
    const double f[2] = {1.0, 0.8};
    for (int c = 0; c < 2; ++c) {
        irb140_program p;
        thesis_at(&p, f[c]);
        p.count = 2; /* to circle 1, circle 1 */
        irb140_trajectory tr;
        assert_int_equal(irb140_trajectory_build(&model, &p, 0, &tr, 0, 0), 0);
        irb140_timing_workspace ws;
        double *mem = workspace(&ws, 300, 2);
        assert_int_equal(irb140_timing_apply(&model, &data, &tr, 0, &ws, 0, 0), 0);
        T[c] = tr.duration;
        free(mem);
    }
    assert_near(T[1], T[0] / 0.8, 1e-9 * T[1]);
}

/* A torque limit below gravity's static torque somewhere on the path: refused before it
 * starts, naming the joint and tau_max. */
static void test_refused(void **state)
{
    (void)state;
    irb140_program p;
    thesis_at(&p, 1.0);
    p.count = 1;
    irb140_trajectory tr;
    assert_int_equal(irb140_trajectory_build(&model, &p, 0, &tr, 0, 0), 0);
    /* the gravity torque of joint 2 at the move's end: the limit set below it */
    double g[6];
    assert_int_equal(irb140_gravity(&model, &data, tr.seg[0].q1, g), 0);
    irb140_model m = model;
    m.link[1].tau_max = 0.5 * fabs(g[1]);
    assert_int_equal(irb140_model_finalize(&m, 0), 0);
    irb140_timing_workspace ws;
    double *mem = workspace(&ws, 200, 1);
    irb140_trajectory_violation v;
    irb140_error err;
    assert_int_equal(irb140_timing_apply(&m, &data, &tr, 0, &ws, &v, &err), IRB140_E_JOINT_LIMIT);
    assert_int_equal(v.joint, 2);
    assert_string_equal(v.limit, "tau_max");
    assert_false(tr.checked);
    assert_non_null(strstr(err.message, "joint 2"));
    assert_non_null(strstr(err.message, "tau_max"));
    printf("refused: %s\n", err.message);
    free(mem);
}

/* The program format: `speed: max`, `speed: 80 %`, and what it refuses. */
static void test_program_speed(void **state)
{
    (void)state;
    static const char head[] = "format: irb140-program/1\nstart: {joints: [0, 0, 0, 0, 0, 0]}\nmoves:\n";
    static const struct { const char *move; int rc; double f; } cases[] = {
        {"  - {type: MoveJ, to: {joints: [0.5, 0, 0, 0, 0, 0]}, speed: max}\n", 0, 1.0},
        {"  - {type: MoveJ, to: {joints: [0.5, 0, 0, 0, 0, 0]}, speed: 80 %}\n", 0, 0.8},
        {"  - {type: MoveL, to: {joints: [0.5, 0, 0, 0, 0, 0]}, speed: 25%}\n", 0, 0.25},
        {"  - {type: MoveJ, to: {joints: [0.5, 0, 0, 0, 0, 0]}, speed: 150 %}\n", IRB140_E_RANGE, 0},
        {"  - {type: MoveJ, to: {joints: [0.5, 0, 0, 0, 0, 0]}, speed: max, duration: 2}\n", IRB140_E_PARSE, 0},
        {"  - {type: MoveJ, to: {joints: [0.5, 0, 0, 0, 0, 0]}, speed: fast}\n", IRB140_E_PARSE, 0},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        char text[512];
        snprintf(text, sizeof text, "%s%s", head, cases[c].move);
        irb140_program p;
        irb140_error err;
        const int rc = irb140_program_load_string(text, strlen(text), "speed.yaml", &p, &err);
        if (rc != cases[c].rc) fail_msg("case %zu: rc %d (%s)", c, rc, err.message);
        if (rc == 0) assert_near(p.move[0].max_speed, cases[c].f, 1e-15);
        else assert_non_null(strstr(err.key, "speed"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_movej_closed_form), cmocka_unit_test(test_thesis_max),
        cmocka_unit_test(test_fraction),          cmocka_unit_test(test_refused),
        cmocka_unit_test(test_program_speed),
    };
    return cmocka_run_group_tests(tests, setup, 0);
}
