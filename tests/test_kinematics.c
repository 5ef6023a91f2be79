/* Forward kinematics, quaternions and Jacobians against reference data and finite differences. */
#include <string.h>
#include "testutil.h"

typedef struct fk_case {
    double q_deg[6];
    double p[3];
    double quat[4];
} fk_case;

/* The thesis' MATLAB forward kinematics for its three RobotStudio test configurations (flange,
 * L_h = 0), as printed there. RobotStudio itself agreed with them only to about the fifth
 * decimal (its values are in the thesis' figures): these are MATLAB's numbers, not RobotStudio's. */
static const fk_case thesis_rs[] = {
    {{28.79, -34.07, 19.54, 7.62, 38.93, 56.38},
     {0.256169020979862, 0.146951811198975, 0.719041733432580},
     {0.355266700974361, 0.220219321995462, 0.809549214980808, 0.412212433003434}},
    {{-79.56, -39.46, -144.26, 71.05, 84.59, -62.73},
     {-0.038652641991809, 0.547532574301628, 0.625862378140839},
     {0.270294220765169, -0.584219321953463, 0.020946045331934, -0.764977176955064}},
    {{-16.15, 34.64, -9.11, 113.11, 46.53, -72.67},
     {0.651650430407853, -0.143535605813641, 0.481847014812847},
     {0.542604000206256, 0.158528784053503, 0.703280404944469, 0.431098823482308}},
};

static void test_fk_thesis_robotstudio_configs(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    for (size_t c = 0; c < sizeof thesis_rs / sizeof thesis_rs[0]; ++c) {
        double q[6], pose[7];
        for (int i = 0; i < 6; ++i) q[i] = thesis_rs[c].q_deg[i] * TEST_DEG;
        assert_int_equal(irb140_fk_pose(&m, &d, q, pose), IRB140_OK);
        test_assert_near_vec(pose, thesis_rs[c].p, 3, 1e-9, "position");
        test_assert_quat_near(pose + 3, thesis_rs[c].quat, 1e-9, "quaternion");
    }
}

static void test_fk_home(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    const double q[6] = {0};
    double pose[7];
    assert_int_equal(irb140_fk_pose(&m, &d, q, pose), IRB140_OK);
    const double home[7] = {0.515, 0, 0.712, sqrt(0.5), 0, sqrt(0.5), 0};
    test_assert_near_vec(pose, home, 7, 1e-12, "home pose");
}


/* A tool and payload make no difference to the flange; the tool sits L_h along z6. */
static void test_fk_tool_offset(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    m.tool_length = 0.1;
    assert_int_equal(irb140_model_finalize(&m, NULL), IRB140_OK);
    const double q[6] = {0};
    irb140_transform tool;
    assert_int_equal(irb140_fk(&m, &d, q, &tool), IRB140_OK);
    /* at home z6 points along +x0 (quaternion (√2/2, 0, √2/2, 0) is a +90° turn about y) */
    const double p[3] = {0.615, 0, 0.712};
    test_assert_near_vec(tool.p, p, 3, 1e-12, "tool position");
    const irb140_transform *flange = irb140_flange(&m, &d);
    const double pf[3] = {0.515, 0, 0.712};
    test_assert_near_vec(flange->p, pf, 3, 1e-12, "flange position");
}

/* Quaternion ↔ rotation round trips, including the half turns where the skew part vanishes. */
static void test_quaternion_round_trip(void **state)
{
    (void)state;
    test_rng r;
    test_rng_seed(&r, 3);
    for (int s = 0; s < 2000; ++s) {
        double quat[4], R[9], back[4];
        test_random_vec(&r, 4, 1.0, quat);
        if (s % 4 == 0) quat[0] = 0.0; /* half turns */
        double n = sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]);
        for (int k = 0; k < 4; ++k) quat[k] /= n;
        irb140_rotation_from_quat(quat, R);
        irb140_quat_from_rotation(R, back);
        test_assert_quat_near(back, quat, 1e-12, "quat(R(quat))");
        assert_true(back[0] >= 0.0);
        assert_near(irb140_quat_angle(back, quat), 0.0, 1e-7);
    }
    /* the tool-down orientation of the test trajectory: a half turn about y */
    const double down[9] = {-1, 0, 0, 0, 1, 0, 0, 0, -1}, expect[4] = {0, 0, 1, 0};
    double qd[4];
    irb140_quat_from_rotation(down, qd);
    test_assert_near_vec(qd, expect, 4, 1e-15, "tool down");
    /* sign continuity */
    double a[4] = {-0.5, 0.5, 0.5, 0.5};
    const double prev[4] = {0.5, -0.5, -0.5, -0.4};
    irb140_quat_make_continuous(a, prev);
    const double flipped[4] = {0.5, -0.5, -0.5, -0.5};
    test_assert_near_vec(a, flipped, 4, 0.0, "continuity");
    const double q90[4] = {cos(TEST_PI / 4), sin(TEST_PI / 4), 0, 0}, id[4] = {1, 0, 0, 0};
    assert_near(irb140_quat_angle(q90, id), TEST_PI / 2, 1e-15);
}

/* J against central differences of FK: position rows directly, angular rows from R(q+h)R(q−h)ᵀ. */
static void test_jacobian_finite_differences(void **state)
{
    (void)state;
    for (int tool = 0; tool < 2; ++tool) {
        irb140_model m;
        irb140_data d;
        irb140_model_reference(&m);
        m.tool_length = tool ? 0.15 : 0.0;
        irb140_model_finalize(&m, NULL);
        test_rng r;
        test_rng_seed(&r, 5 + tool);
        for (int s = 0; s < 500; ++s) {
            double q[6], J[36];
            test_random_q(&r, &m, 0.0, q);
            assert_int_equal(irb140_jacobian(&m, &d, q, J), IRB140_OK);
            const double h = 1e-6;
            for (int c = 0; c < 6; ++c) {
                double qp[6], qm[6];
                memcpy(qp, q, sizeof q);
                memcpy(qm, q, sizeof q);
                qp[c] += h;
                qm[c] -= h;
                irb140_transform Tp, Tm;
                irb140_fk(&m, &d, qp, &Tp);
                irb140_fk(&m, &d, qm, &Tm);
                double col[6], Jc[6];
                for (int k = 0; k < 3; ++k) col[k] = (Tp.p[k] - Tm.p[k]) / (2 * h);
                /* dR Rᵀ ≈ [ω]× · 2h */
                double W[9];
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) {
                        W[3 * a + b] = 0.0;
                        for (int k = 0; k < 3; ++k)
                            W[3 * a + b] += (Tp.R[3 * a + k] - Tm.R[3 * a + k]) / (2 * h) * Tp.R[3 * b + k];
                    }
                col[3] = 0.5 * (W[7] - W[5]);
                col[4] = 0.5 * (W[2] - W[6]);
                col[5] = 0.5 * (W[3] - W[1]);
                for (int k = 0; k < 6; ++k) Jc[k] = J[k * 6 + c];
                test_assert_near_vec(Jc, col, 6, 1e-8, "J column");
            }
        }
    }
}

/* J̇q̇ against the central difference of J along q̇: (J(q + hq̇) − J(q − hq̇)) q̇ / 2h. */
static void test_jacobian_dot_finite_differences(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    m.tool_length = 0.1;
    irb140_model_finalize(&m, NULL);
    test_rng r;
    test_rng_seed(&r, 7);
    for (int s = 0; s < 500; ++s) {
        double q[6], qd[6], Jdqd[6], qp[6], qm[6], Jp[36], Jm[36], fd[6];
        test_random_q(&r, &m, 0.0, q);
        test_random_vec(&r, 6, 2.0, qd);
        assert_int_equal(irb140_jacobian_dot_qd(&m, &d, q, qd, Jdqd), IRB140_OK);
        const double h = 1e-6;
        for (int i = 0; i < 6; ++i) {
            qp[i] = q[i] + h * qd[i];
            qm[i] = q[i] - h * qd[i];
        }
        irb140_jacobian(&m, &d, qp, Jp);
        irb140_jacobian(&m, &d, qm, Jm);
        for (int k = 0; k < 6; ++k) {
            fd[k] = 0.0;
            for (int c = 0; c < 6; ++c) fd[k] += (Jp[k * 6 + c] - Jm[k * 6 + c]) / (2 * h) * qd[c];
        }
        test_assert_near_vec(Jdqd, fd, 6, 1e-7, "Jdot qd");
    }
}

/*
 * The 7×6 pose Jacobian against the derivative of the pose vector along a path through
 * q(t) = q0 + t q̇, sign-continuous quaternion; and the pose acceleration against a second
 * difference along q(t) = q0 + t q̇ + ½ t² q̈.
 */
static void test_pose_jacobian_and_derivatives(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    test_rng r;
    test_rng_seed(&r, 9);
    for (int s = 0; s < 500; ++s) {
        double q[6], qd[6], qdd[6], Jp[42], pose[7], prev[4] = {0};
        test_random_q(&r, &m, 0.0, q);
        test_random_vec(&r, 6, 2.0, qd);
        test_random_vec(&r, 6, 4.0, qdd);
        /* a previous sample with the negative sign forces the continuity flip */
        irb140_fk_pose(&m, &d, q, pose);
        for (int k = 0; k < 4; ++k) prev[k] = -pose[3 + k];
        assert_int_equal(irb140_pose_jacobian(&m, &d, q, prev, Jp, pose), IRB140_OK);
        assert_true(pose[3] * prev[0] + pose[4] * prev[1] + pose[5] * prev[2] + pose[6] * prev[3] > 0);
        const double h = 1e-5;
        double P[3][7];
        for (int k = -1; k <= 1; ++k) {
            double qt[6];
            for (int i = 0; i < 6; ++i) qt[i] = q[i] + k * h * qd[i] + 0.5 * k * k * h * h * qdd[i];
            irb140_fk_pose(&m, &d, qt, P[k + 1]);
            irb140_quat_make_continuous(P[k + 1] + 3, pose + 3);
        }
        double rate[7], fd_rate[7], acc_fd[7];
        for (int k = 0; k < 7; ++k) {
            rate[k] = 0.0;
            for (int c = 0; c < 6; ++c) rate[k] += Jp[k * 6 + c] * qd[c];
            fd_rate[k] = (P[2][k] - P[0][k]) / (2 * h);
            acc_fd[k] = (P[2][k] - 2 * P[1][k] + P[0][k]) / (h * h);
        }
        test_assert_near_vec(rate, fd_rate, 7, 1e-8, "Jp qd");
        double p2[7], pd[7], pdd[7];
        assert_int_equal(irb140_pose_derivatives(&m, &d, q, qd, qdd, prev, p2, pd, pdd), IRB140_OK);
        test_assert_near_vec(p2, pose, 7, 0.0, "pose");
        test_assert_near_vec(pd, rate, 7, 1e-12, "pose rate");
        test_assert_near_vec(pdd, acc_fd, 7, 2e-4, "pose acceleration");
    }
}

static void test_kinematics_nonfinite(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    for (int j = 0; j < 6; ++j) {
        double q[6] = {0}, qd[6] = {0}, pose[7] = {7, 7, 7, 7, 7, 7, 7}, J[36], Jd[6];
        q[j] = NAN;
        assert_int_equal(irb140_fk_pose(&m, &d, q, pose), IRB140_E_NONFINITE);
        for (int k = 0; k < 7; ++k) assert_true(pose[k] == 7.0);
        assert_int_equal(irb140_jacobian(&m, &d, q, J), IRB140_E_NONFINITE);
        q[j] = 0.0;
        qd[j] = -INFINITY;
        assert_int_equal(irb140_jacobian_dot_qd(&m, &d, q, qd, Jd), IRB140_E_NONFINITE);
    }
    assert_int_equal(irb140_fk(&m, NULL, (double[6]){0}, NULL), IRB140_E_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fk_thesis_robotstudio_configs),
        cmocka_unit_test(test_fk_home),
        cmocka_unit_test(test_fk_tool_offset),
        cmocka_unit_test(test_quaternion_round_trip),
        cmocka_unit_test(test_jacobian_finite_differences),
        cmocka_unit_test(test_jacobian_dot_finite_differences),
        cmocka_unit_test(test_pose_jacobian_and_derivatives),
        cmocka_unit_test(test_kinematics_nonfinite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
