/*
 * Closed-form inverse kinematics: round trips through the forward kinematics, the thesis'
 * MATLAB poses for its RobotStudio test configurations and the alternative configurations,
 * singular and unreachable poses, joint limits, configuration labels, the nearest solution,
 * polish and argument checks.
 */
#include <stdio.h>
#include <string.h>
#include "testutil.h"

/* |a − b| modulo 2π */
static double ang_dist(double a, double b)
{
    return fabs(remainder(a - b, 2.0 * TEST_PI));
}

/* Index of the solution equal to q joint by joint modulo 2π (tol rad), −1 if none. */
static int find_solution(const irb140_ik_result *res, const double *q, double tol)
{
    for (int k = 0; k < res->count; ++k) {
        int ok = 1;
        for (int i = 0; i < 6 && ok; ++i)
            if (!(ang_dist(res->sol[k].q[i], q[i]) <= tol)) ok = 0;
        if (ok) return k;
    }
    return -1;
}

/* Independent check: FK of q against the target transform (position m, angle rad). */
static void fk_error(const irb140_model *m, const double *q, const irb140_transform *T,
                     double *pe, double *oe)
{
    irb140_data d;
    double pose[7], target[7];
    assert_int_equal(irb140_fk_pose(m, &d, q, pose), IRB140_OK);
    irb140_pose_from_transform(T, target);
    double s = 0.0;
    for (int k = 0; k < 3; ++k) s += (pose[k] - target[k]) * (pose[k] - target[k]);
    *pe = sqrt(s);
    *oe = irb140_quat_angle(pose + 3, target + 3);
}

static void assert_reproduces(const irb140_model *m, const irb140_ik_result *res,
                              const irb140_transform *T, double tol)
{
    for (int k = 0; k < res->count; ++k) {
        double pe, oe;
        fk_error(m, res->sol[k].q, T, &pe, &oe);
        if (!(pe <= tol) || !(oe <= tol)) {
            print_error("solution %d: position error %.3g, orientation error %.3g\n", k, pe, oe);
            fail();
        }
    }
}

static void assert_labels_equal(const irb140_ik_solution *a, const irb140_ik_solution *b)
{
    assert_int_equal(a->shoulder, b->shoulder);
    assert_int_equal(a->elbow, b->elbow);
    assert_int_equal(a->wrist, b->wrist);
    assert_int_equal(a->cf1, b->cf1);
    assert_int_equal(a->cf4, b->cf4);
    assert_int_equal(a->cf6, b->cf6);
}

static void assert_labels_distinct(const irb140_ik_result *res)
{
    for (int a = 0; a < res->count; ++a)
        for (int b = a + 1; b < res->count; ++b) {
            const irb140_ik_solution *x = &res->sol[a], *y = &res->sol[b];
            if (x->shoulder == y->shoulder && x->elbow == y->elbow && x->wrist == y->wrist) {
                print_error("solutions %d and %d have the same labels\n", a, b);
                fail();
            }
        }
}

static void fk_transform(const irb140_model *m, const double *q, irb140_transform *T)
{
    irb140_data d;
    assert_int_equal(irb140_fk(m, &d, q, T), IRB140_OK);
}

/*
 * Round trip q → FK → IK over n random joint vectors: every solution reproduces the pose,
 * lies inside the limits, and q is among them with the labels irb140_ik_configuration()
 * gives it. Returns the number of samples skipped as wrist-singular.
 */
static int round_trip(const irb140_model *m, int n, uint64_t seed, double q_tol)
{
    test_rng rng;
    test_rng_seed(&rng, seed);
    int skipped = 0, eight = 0;
    for (int t = 0; t < n; ++t) {
        double q[6];
        irb140_transform T;
        irb140_ik_result res;
        test_random_q(&rng, m, 1e-3, q);
        fk_transform(m, q, &T);
        assert_int_equal(irb140_ik(m, &T, NULL, &res), IRB140_OK);
        assert_true(res.count >= 1 && res.count <= IRB140_IK_MAX_SOLUTIONS);
        assert_true(res.count <= res.count_unfiltered);
        assert_reproduces(m, &res, &T, 1e-10);
        for (int k = 0; k < res.count; ++k) {
            assert_int_equal(res.sol[k].within_limits, 1);
            for (int i = 0; i < 6; ++i) {
                assert_true(res.sol[k].q[i] >= m->link[i].q_min);
                assert_true(res.sol[k].q[i] <= m->link[i].q_max);
            }
        }
        if (fabs(sin(q[4] + m->link[4].theta_offset)) < 1e-6) {
            ++skipped;
            continue;
        }
        const int k = find_solution(&res, q, q_tol);
        if (k < 0) {
            print_error("sample %d: q = [%.17g %.17g %.17g %.17g %.17g %.17g] not among the "
                        "%d solutions\n", t, q[0], q[1], q[2], q[3], q[4], q[5], res.count);
            fail();
        }
        irb140_ik_solution lab;
        assert_int_equal(irb140_ik_configuration(m, q, &lab), IRB140_OK);
        assert_int_equal(res.sol[k].shoulder, lab.shoulder);
        assert_int_equal(res.sol[k].elbow, lab.elbow);
        assert_int_equal(res.sol[k].wrist, lab.wrist);
        /* each returned solution carries the labels of its own joint vector */
        for (int j = 0; j < res.count; ++j) {
            irb140_ik_solution l2;
            assert_int_equal(irb140_ik_configuration(m, res.sol[j].q, &l2), IRB140_OK);
            assert_labels_equal(&res.sol[j], &l2);
        }
        assert_labels_distinct(&res);
        /* without filtering: up to 8, all labels distinct */
        irb140_ik_options opt = {0};
        opt.keep_out_of_limits = 1;
        irb140_ik_result all;
        assert_int_equal(irb140_ik(m, &T, &opt, &all), IRB140_OK);
        assert_int_equal(all.count, all.count_unfiltered);
        assert_int_equal(all.count_unfiltered, res.count_unfiltered);
        assert_reproduces(m, &all, &T, 1e-10);
        assert_labels_distinct(&all);
        if (all.count == 8) ++eight;
    }
    /* the back solutions are out of reach for part of the workspace, not for most of it */
    assert_true(eight > n / 4);
    return skipped;
}

static void test_ik_random_round_trip(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    const int n = 10000;
    const int skipped = round_trip(&m, n, 140, 1e-8);
    print_message("wrist-singular samples skipped: %d of %d\n", skipped, n);
    assert_true(skipped <= 5);
}

/* The thesis' MATLAB forward kinematics for its three RobotStudio test configurations (flange,
 * L_h = 0), as printed there; RobotStudio itself agreed only to about the fifth decimal (its
 * values are in the thesis' figures). */
static const struct {
    double q_deg[6];
    double pose[7];
} thesis_rs[] = {
    {{28.79, -34.07, 19.54, 7.62, 38.93, 56.38},
     {0.256169020979862, 0.146951811198975, 0.719041733432580, 0.355266700974361,
      0.220219321995462, 0.809549214980808, 0.412212433003434}},
    {{-79.56, -39.46, -144.26, 71.05, 84.59, -62.73},
     {-0.038652641991809, 0.547532574301628, 0.625862378140839, 0.270294220765169,
      -0.584219321953463, 0.020946045331934, -0.764977176955064}},
    {{-16.15, 34.64, -9.11, 113.11, 46.53, -72.67},
     {0.651650430407853, -0.143535605813641, 0.481847014812847, 0.542604000206256,
      0.158528784053503, 0.703280404944469, 0.431098823482308}},
};

/* The thesis' other configurations for the poses of tests 2 and 3 [deg]. */
static const double thesis_alt[2][6] = {
    {-79.560, -95.3068, -35.7400, 82.6736, 71.6844, -115.1241},
    {-16.150, 34.640, -9.110, -66.890, -46.530, 107.330},
};

static void test_ik_thesis_robotstudio_configs(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    irb140_ik_options keep = {0};
    keep.keep_out_of_limits = 1;
    for (int c = 0; c < 3; ++c) {
        irb140_ik_result res, filtered;
        irb140_transform T;
        irb140_transform_from_pose(thesis_rs[c].pose, &T);
        assert_int_equal(irb140_ik_pose(&m, thesis_rs[c].pose, &keep, &res), IRB140_OK);
        assert_int_equal(irb140_ik_pose(&m, thesis_rs[c].pose, NULL, &filtered), IRB140_OK);
        assert_reproduces(&m, &res, &T, 1e-10);
        double q[6];
        for (int i = 0; i < 6; ++i) q[i] = thesis_rs[c].q_deg[i] * TEST_DEG;
        /* the printed pose has 15 decimals: the angles come back to far better than 1e-3° */
        const int k = find_solution(&res, q, 1e-6 * TEST_DEG);
        assert_true(k >= 0);
        assert_int_equal(res.sol[k].within_limits, 1);
        assert_true(find_solution(&filtered, q, 1e-6 * TEST_DEG) >= 0);
        if (c == 0) {
            assert_int_equal(res.count, 8);
            assert_labels_distinct(&res);
        }
        if (c >= 1) {
            double alt[6];
            for (int i = 0; i < 6; ++i) alt[i] = thesis_alt[c - 1][i] * TEST_DEG;
            /* the thesis printed 4 decimals (3 for the exact ones) */
            const int a = find_solution(&res, alt, 1e-3 * TEST_DEG);
            assert_true(a >= 0);
            assert_true(a != k);
            irb140_ik_solution lq, la;
            assert_int_equal(irb140_ik_configuration(&m, q, &lq), IRB140_OK);
            assert_int_equal(irb140_ik_configuration(&m, alt, &la), IRB140_OK);
            assert_labels_equal(&res.sol[k], &lq);
            assert_int_equal(res.sol[a].shoulder, la.shoulder);
            assert_int_equal(res.sol[a].elbow, la.elbow);
            assert_int_equal(res.sol[a].wrist, la.wrist);
            if (c == 1) {
                /* test 2: same shoulder (back), the other elbow; q2 = −95.3° is outside
                   the −90° limit, so filtering drops it */
                assert_int_equal(lq.shoulder, -1);
                assert_int_equal(la.shoulder, -1);
                assert_int_equal(lq.elbow, -la.elbow);
                assert_int_equal(res.sol[a].within_limits, 0);
                assert_true(find_solution(&filtered, alt, 1e-3 * TEST_DEG) < 0);
            } else {
                /* test 3: the wrist flip */
                assert_int_equal(lq.elbow, la.elbow);
                assert_int_equal(lq.wrist, +1);
                assert_int_equal(la.wrist, -1);
                assert_int_equal(res.sol[a].within_limits, 1);
            }
        }
    }
}

static void test_ik_home_singular(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    const double q0[6] = {0};
    irb140_transform T;
    irb140_ik_result res;
    fk_transform(&m, q0, &T);
    assert_int_equal(irb140_ik(&m, &T, NULL, &res), IRB140_OK);
    assert_true(res.singular & IRB140_SINGULAR_WRIST);
    assert_reproduces(&m, &res, &T, 1e-12);
    const int k = find_solution(&res, q0, 1e-12);
    assert_true(k >= 0);
    assert_true(res.sol[k].singular & IRB140_SINGULAR_WRIST);
    for (int i = 0; i < 6; ++i) assert_near(res.sol[k].q[i], 0.0, 1e-12);
    irb140_ik_solution lab;
    assert_int_equal(irb140_ik_configuration(&m, q0, &lab), IRB140_OK);
    assert_true(lab.singular & IRB140_SINGULAR_WRIST);
    assert_int_equal(lab.shoulder, 1);
    assert_int_equal(lab.elbow, 1);
    assert_int_equal(lab.wrist, 1);

    /* with a seed: q4 follows the seed, q6 compensates (q4 + q6 fixed at q5 = 0) */
    const double seed[6] = {0.01, -0.02, 0.03, 0.3, 0.0, 0.1};
    irb140_ik_options opt = {0};
    opt.seed = seed;
    assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_OK);
    assert_reproduces(&m, &res, &T, 1e-12);
    const double expect[6] = {0, 0, 0, 0.3, 0, -0.3};
    assert_true(find_solution(&res, expect, 1e-12) >= 0);
    double q[6];
    irb140_ik_solution which;
    assert_int_equal(irb140_ik_nearest(&m, &T, seed, q, &which), IRB140_OK);
    test_assert_near_vec(q, expect, 6, 1e-12, "nearest at home");
    assert_true(which.singular & IRB140_SINGULAR_WRIST);
}

static void test_ik_elbow_singular(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    /* q3 = −90°: upper arm and forearm in line (a3 = 0), the arm fully stretched */
    const double q[6] = {0.3, 0.2, -TEST_PI / 2, 0.4, 0.5, 0.6};
    irb140_transform T;
    fk_transform(&m, q, &T);
    irb140_ik_options opt = {0};
    opt.keep_out_of_limits = 1;
    irb140_ik_result res;
    assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_OK);
    assert_true(res.singular & IRB140_SINGULAR_ELBOW);
    assert_reproduces(&m, &res, &T, 1e-10);
    const int k = find_solution(&res, q, 1e-7);
    assert_true(k >= 0);
    assert_true(res.sol[k].singular & IRB140_SINGULAR_ELBOW);
    int flagged = 0;
    for (int j = 0; j < res.count; ++j)
        if (res.sol[j].singular & IRB140_SINGULAR_ELBOW) ++flagged;
    /* one elbow solution (two wrists), not two coincident ones; the back arm (a1 > 0
       puts it farther from the wrist centre) is out of reach */
    assert_int_equal(flagged, 2);
    assert_int_equal(res.count, 2);
    assert_labels_distinct(&res);
    irb140_ik_solution lab;
    assert_int_equal(irb140_ik_configuration(&m, q, &lab), IRB140_OK);
    assert_true(lab.singular & IRB140_SINGULAR_ELBOW);
    assert_labels_equal(&res.sol[k], &lab);
}

static void test_ik_shoulder_singular(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    /* wrist centre on axis 1 at height 0.6 m, tool axis horizontal */
    irb140_transform T;
    const double quat[4] = {cos(0.4), 0.3 * sin(0.4), 0.5 * sin(0.4), sqrt(1 - 0.34) * sin(0.4)};
    irb140_rotation_from_quat(quat, T.R);
    const double dt = m.link[5].d + m.tool_length;
    for (int k = 0; k < 3; ++k) T.p[k] = (k == 2 ? 0.6 : 0.0) + dt * T.R[3 * k + 2];
    irb140_ik_result res;
    irb140_ik_options opt = {0};
    opt.keep_out_of_limits = 1;
    assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_OK);
    assert_true(res.singular & IRB140_SINGULAR_SHOULDER);
    assert_true(res.count >= 2);
    assert_reproduces(&m, &res, &T, 1e-10);
    for (int k = 0; k < res.count; ++k) assert_near(ang_dist(res.sol[k].q[0], 0.0) * ang_dist(res.sol[k].q[0], TEST_PI), 0.0, 1e-12);
    const double seed[6] = {0.7, 0, 0, 0, 0.5, 0};
    opt.seed = seed;
    assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_OK);
    assert_reproduces(&m, &res, &T, 1e-10);
    int at_seed = 0;
    for (int k = 0; k < res.count; ++k) {
        const double d0 = ang_dist(res.sol[k].q[0], 0.7), d1 = ang_dist(res.sol[k].q[0], 0.7 + TEST_PI);
        assert_true(d0 < 1e-12 || d1 < 1e-12);
        if (d0 < 1e-12) ++at_seed;
    }
    assert_true(at_seed >= 1);
}

static void test_ik_unreachable(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    irb140_ik_result res;
    const double far[7] = {2.0, 0.3, 0.5, 0, 0, 1, 0};
    res.count = 5;
    assert_int_equal(irb140_ik_pose(&m, far, NULL, &res), IRB140_E_UNREACHABLE);
    assert_int_equal(res.count, 0);
    assert_int_equal(res.count_unfiltered, 0);
    irb140_ik_options opt = {0};
    opt.keep_out_of_limits = 1;
    assert_int_equal(irb140_ik_pose(&m, far, &opt, &res), IRB140_E_UNREACHABLE);
    assert_int_equal(res.count, 0);
    double q[6];
    const double seed[6] = {0};
    irb140_transform T;
    irb140_transform_from_pose(far, &T);
    assert_int_equal(irb140_ik_nearest(&m, &T, seed, q, NULL), IRB140_E_UNREACHABLE);

    /* the stretched arm moved 1 mm further out: unreachable (the back arm is farther still) */
    const double qs[6] = {0.3, 0.2, -TEST_PI / 2, 0.4, 0.5, 0.6};
    irb140_data d;
    assert_int_equal(irb140_fk(&m, &d, qs, &T), IRB140_OK);
    const double *o1 = d.frame[1].p, *wc = d.frame[4].p;
    double u[3], n = 0.0;
    for (int k = 0; k < 3; ++k) n += (wc[k] - o1[k]) * (wc[k] - o1[k]);
    for (int k = 0; k < 3; ++k) u[k] = (wc[k] - o1[k]) / sqrt(n);
    irb140_transform Tf = T;
    for (int k = 0; k < 3; ++k) Tf.p[k] += 1e-3 * u[k];
    assert_int_equal(irb140_ik(&m, &Tf, &opt, &res), IRB140_E_UNREACHABLE);
    assert_int_equal(res.count, 0);
    /* 1e-11 m further: within the tolerance (1e-9 × 0.81 m), clamped and flagged */
    for (int k = 0; k < 3; ++k) Tf.p[k] = T.p[k] + 1e-11 * u[k];
    assert_int_equal(irb140_ik(&m, &Tf, &opt, &res), IRB140_OK);
    assert_int_equal(res.count, 2);
    for (int k = 0; k < res.count; ++k) {
        assert_true(res.sol[k].singular & IRB140_SINGULAR_ELBOW);
        double pe, oe;
        fk_error(&m, res.sol[k].q, &Tf, &pe, &oe);
        assert_near(pe, 1e-11, 1e-13);
        assert_near(res.sol[k].position_error, pe, 1e-13);
    }
}

static void test_ik_joint_limits(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    test_rng rng;
    test_rng_seed(&rng, 7);
    int found = 0;
    for (int t = 0; t < 20000 && found < 20; ++t) {
        /* q2 or q3 beyond its range, the rest anywhere in range */
        double q[6];
        test_random_q(&rng, &m, 0.0, q);
        if (t & 1) q[1] = test_rng_uniform(&rng, 112 * TEST_DEG, 175 * TEST_DEG);
        else q[2] = test_rng_uniform(&rng, 52 * TEST_DEG, 130 * TEST_DEG);
        irb140_transform T;
        fk_transform(&m, q, &T);
        irb140_ik_result res;
        const int rc = irb140_ik(&m, &T, NULL, &res);
        assert_true(rc == IRB140_OK || rc == IRB140_E_JOINT_LIMIT);
        if (rc != IRB140_E_JOINT_LIMIT) {
            for (int k = 0; k < res.count; ++k) assert_int_equal(res.sol[k].within_limits, 1);
            continue;
        }
        ++found;
        assert_int_equal(res.count, 0);
        assert_true(res.count_unfiltered > 0);
        double qn[6];
        assert_int_equal(irb140_ik_nearest(&m, &T, q, qn, NULL), IRB140_E_JOINT_LIMIT);
        irb140_ik_options opt = {0};
        opt.keep_out_of_limits = 1;
        irb140_ik_result all;
        assert_int_equal(irb140_ik(&m, &T, &opt, &all), IRB140_OK);
        assert_int_equal(all.count, res.count_unfiltered);
        assert_reproduces(&m, &all, &T, 1e-10);
        for (int k = 0; k < all.count; ++k) {
            assert_int_equal(all.sol[k].within_limits, 0);
            int out = 0;
            for (int i = 0; i < 6; ++i)
                if (all.sol[k].q[i] < m.link[i].q_min || all.sol[k].q[i] > m.link[i].q_max) out = 1;
            assert_true(out);
        }
        if (fabs(sin(q[4])) > 1e-6) assert_true(find_solution(&all, q, 1e-8) >= 0);
    }
    print_message("poses reachable only outside the joint limits: %d\n", found);
    assert_true(found >= 5);
}

static void test_ik_nearest_and_polish(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    test_rng rng;
    test_rng_seed(&rng, 11);
    for (int t = 0; t < 2000; ++t) {
        double q[6], seed[6], dq[6], qn[6];
        test_random_q(&rng, &m, 0.01, q);
        test_random_vec(&rng, 6, 1e-3, dq);
        for (int i = 0; i < 6; ++i) seed[i] = q[i] + dq[i];
        irb140_transform T;
        fk_transform(&m, q, &T);
        irb140_ik_solution which;
        assert_int_equal(irb140_ik_nearest(&m, &T, seed, qn, &which), IRB140_OK);
        if (fabs(sin(q[4])) > 1e-6) {
            /* the 2π representatives nearest the seed: q itself, not only modulo 2π */
            test_assert_near_vec(qn, q, 6, 1e-9, "nearest");
            irb140_ik_solution lab;
            assert_int_equal(irb140_ik_configuration(&m, q, &lab), IRB140_OK);
            assert_labels_equal(&which, &lab);
        }
        test_assert_near_vec(which.q, qn, 6, 0.0, "which.q");
        assert_int_equal(which.within_limits, 1);
        assert_true(which.position_error <= 1e-12);
        assert_true(which.orientation_error <= 1e-12);
        double pe, oe;
        fk_error(&m, qn, &T, &pe, &oe);
        assert_true(pe <= 1e-12);
        assert_true(oe <= 1e-12);

        /* all solutions polished */
        irb140_ik_options opt = {0};
        opt.polish = 1;
        opt.keep_out_of_limits = 1;
        irb140_ik_result res;
        assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_OK);
        for (int k = 0; k < res.count; ++k) {
            assert_true(res.sol[k].position_error <= 1e-12);
            assert_true(res.sol[k].orientation_error <= 1e-12);
            fk_error(&m, res.sol[k].q, &T, &pe, &oe);
            assert_true(pe <= 1e-12);
            assert_true(oe <= 1e-12);
            /* the reported errors are those of the returned q */
            assert_true(fabs(pe - res.sol[k].position_error) <= 1e-15);
        }
    }
    /* nearest picks the configuration of the seed among 8 */
    const double qa[6] = {0.4, 0.3, -0.5, 1.0, 0.8, -0.6};
    irb140_transform T;
    fk_transform(&m, qa, &T);
    irb140_ik_result res;
    irb140_ik_options keep = {0};
    keep.keep_out_of_limits = 0;
    assert_int_equal(irb140_ik(&m, &T, &keep, &res), IRB140_OK);
    for (int k = 0; k < res.count; ++k) {
        double qn[6];
        irb140_ik_solution which;
        assert_int_equal(irb140_ik_nearest(&m, &T, res.sol[k].q, qn, &which), IRB140_OK);
        test_assert_near_vec(qn, res.sol[k].q, 6, 1e-9, "nearest to a solution");
        assert_int_equal(which.shoulder, res.sol[k].shoulder);
        assert_int_equal(which.elbow, res.sol[k].elbow);
        assert_int_equal(which.wrist, res.sol[k].wrist);
    }
}

/*
 * A coarse singular_tol makes the closed form snap near-singular poses onto the singular
 * family (wrist: q4 from the seed; shoulder: q1 from the seed), leaving a residual that
 * the solver reports exactly; the Newton polish removes the wrist's.
 */
static void test_ik_polish_after_snapping(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    const double qw[6] = {0.3, 0.2, -0.4, 0.5, 2e-3, 0.1}; /* |sin q5| < 1e-2 */
    irb140_transform T;
    fk_transform(&m, qw, &T);
    irb140_ik_options opt = {0};
    opt.singular_tol = 1e-2;
    irb140_ik_result res;
    assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_OK);
    assert_true(res.singular & IRB140_SINGULAR_WRIST);
    double worst = 0.0;
    for (int k = 0; k < res.count; ++k) {
        double pe, oe;
        fk_error(&m, res.sol[k].q, &T, &pe, &oe);
        /* the reported residual is the FK's */
        assert_near(res.sol[k].orientation_error, oe, 1e-12);
        assert_near(res.sol[k].position_error, pe, 1e-12);
        if (oe > worst) worst = oe;
    }
    assert_true(worst > 1e-4); /* the snap costs up to about |q5| */
    opt.polish = 1;
    assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_OK);
    for (int k = 0; k < res.count; ++k) {
        double pe, oe;
        fk_error(&m, res.sol[k].q, &T, &pe, &oe);
        assert_true(pe <= 1e-12 && oe <= 1e-12);
        assert_true(res.sol[k].position_error <= 1e-12 && res.sol[k].orientation_error <= 1e-12);
    }
    assert_true(find_solution(&res, qw, 1e-9) >= 0);

    /* shoulder: the wrist centre 0.2 mm from axis 1, tolerance 1e-3 × 0.81 m */
    irb140_transform Ts;
    const double quat[4] = {cos(0.4), 0.3 * sin(0.4), 0.5 * sin(0.4), sqrt(1 - 0.34) * sin(0.4)};
    irb140_rotation_from_quat(quat, Ts.R);
    const double dt = m.link[5].d;
    const double wc[3] = {1.5e-4, -1.3e-4, 0.6};
    for (int k = 0; k < 3; ++k) Ts.p[k] = wc[k] + dt * Ts.R[3 * k + 2];
    opt.singular_tol = 1e-3;
    opt.polish = 0;
    opt.keep_out_of_limits = 1;
    assert_int_equal(irb140_ik(&m, &Ts, &opt, &res), IRB140_OK);
    assert_true(res.singular & IRB140_SINGULAR_SHOULDER);
    for (int k = 0; k < res.count; ++k) {
        double pe, oe;
        fk_error(&m, res.sol[k].q, &Ts, &pe, &oe);
        assert_near(res.sol[k].position_error, pe, 1e-12);
        assert_true(pe > 1e-5 && pe < 2.1e-4);
    }
    /* The exact q1 (atan2 of the wrist centre, −41°) is far from the snapped 0: Newton
       cannot bridge that near the singularity; polish must at least not make it worse
       and must report the FK's errors. */
    opt.polish = 1;
    irb140_ik_result pol;
    assert_int_equal(irb140_ik(&m, &Ts, &opt, &pol), IRB140_OK);
    assert_int_equal(pol.count, res.count);
    for (int k = 0; k < pol.count; ++k) {
        double pe, oe;
        fk_error(&m, pol.sol[k].q, &Ts, &pe, &oe);
        assert_near(pol.sol[k].position_error, pe, 1e-12);
        assert_near(pol.sol[k].orientation_error, oe, 1e-12);
        assert_true(pe + oe <= res.sol[k].position_error + res.sol[k].orientation_error + 1e-15);
    }
}

static void test_ik_representatives(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    /* q4 = 3.0 rad (172°) has a twin 3.0 − 2π (−188°) inside ±200°; axis 6 spans ±400° */
    const double q[6] = {0.2, 0.1, -0.3, 3.0, 0.7, -0.9};
    irb140_transform T;
    fk_transform(&m, q, &T);
    double seed[6], qn[6];
    memcpy(seed, q, sizeof seed);
    seed[3] = q[3] - 2 * TEST_PI + 0.01;
    seed[5] = q[5] + 2 * TEST_PI + 0.01;
    assert_int_equal(irb140_ik_nearest(&m, &T, seed, qn, NULL), IRB140_OK);
    assert_near(qn[3], q[3] - 2 * TEST_PI, 1e-9);
    assert_near(qn[5], q[5] + 2 * TEST_PI, 1e-9);
    /* without a seed: the representatives nearest 0 */
    irb140_ik_result res;
    assert_int_equal(irb140_ik(&m, &T, NULL, &res), IRB140_OK);
    const int k = find_solution(&res, q, 1e-9);
    assert_true(k >= 0);
    assert_near(res.sol[k].q[3], q[3], 1e-9);
    assert_near(res.sol[k].q[5], q[5], 1e-9);
    /* a seed whose twin is out of range does not pull the angle out of range */
    const double q2[6] = {0.2, 0.1, -0.3, 0.5, 0.7, 0.9};
    fk_transform(&m, q2, &T);
    memcpy(seed, q2, sizeof seed);
    seed[3] = q2[3] - 2 * TEST_PI; /* −331° */
    irb140_ik_options opt = {0};
    opt.seed = seed;
    assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_OK);
    const int j2 = find_solution(&res, q2, 1e-9);
    assert_true(j2 >= 0);
    assert_near(res.sol[j2].q[3], q2[3], 1e-9);
    /* q1 = 180° exactly: the limit itself, inside */
    const double q3[6] = {TEST_PI, 0.1, -0.3, 0.5, 0.7, 0.9};
    fk_transform(&m, q3, &T);
    assert_int_equal(irb140_ik(&m, &T, NULL, &res), IRB140_OK);
    assert_true(find_solution(&res, q3, 1e-9) >= 0);
    for (int j = 0; j < res.count; ++j) {
        assert_true(res.sol[j].q[0] >= m.link[0].q_min && res.sol[j].q[0] <= m.link[0].q_max);
    }
}

static void test_ik_invalid(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    const double q[6] = {0.2, 0.1, -0.3, 0.5, 0.7, 0.9};
    irb140_transform T;
    fk_transform(&m, q, &T);
    irb140_ik_result res;
    irb140_ik_solution lab;
    double qn[6];

    assert_int_equal(irb140_ik(NULL, &T, NULL, &res), IRB140_E_INVAL);
    assert_int_equal(irb140_ik(&m, NULL, NULL, &res), IRB140_E_INVAL);
    assert_int_equal(irb140_ik(&m, &T, NULL, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_ik_nearest(&m, &T, NULL, qn, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_ik_configuration(&m, NULL, &lab), IRB140_E_INVAL);

    irb140_transform bad = T;
    bad.p[1] = NAN;
    assert_int_equal(irb140_ik(&m, &bad, NULL, &res), IRB140_E_NONFINITE);
    assert_int_equal(res.count, 0);
    bad = T;
    bad.R[4] = INFINITY;
    assert_int_equal(irb140_ik(&m, &bad, NULL, &res), IRB140_E_NONFINITE);
    double pose[7];
    irb140_pose_from_transform(&T, pose);
    pose[5] = NAN;
    assert_int_equal(irb140_ik_pose(&m, pose, NULL, &res), IRB140_E_NONFINITE);
    const double seed[6] = {0, 0, NAN, 0, 0, 0};
    irb140_ik_options opt = {0};
    opt.seed = seed;
    assert_int_equal(irb140_ik(&m, &T, &opt, &res), IRB140_E_NONFINITE);
    assert_int_equal(irb140_ik_nearest(&m, &T, seed, qn, NULL), IRB140_E_NONFINITE);
    const double qnan[6] = {0, INFINITY, 0, 0, 0, 0};
    assert_int_equal(irb140_ik_configuration(&m, qnan, &lab), IRB140_E_NONFINITE);

    /* not a rotation */
    bad = T;
    bad.R[0] *= 1.5;
    assert_int_equal(irb140_ik(&m, &bad, NULL, &res), IRB140_E_INVAL);
    bad = T;
    for (int k = 0; k < 3; ++k) bad.R[3 * k] = -bad.R[3 * k]; /* det −1 */
    assert_int_equal(irb140_ik(&m, &bad, NULL, &res), IRB140_E_INVAL);
    irb140_pose_from_transform(&T, pose);
    pose[3] = pose[4] = pose[5] = pose[6] = 0.0;
    assert_int_equal(irb140_ik_pose(&m, pose, NULL, &res), IRB140_E_INVAL);

    /* other DH structures */
    irb140_model o = m;
    o.link[2].alpha = 0.0;
    assert_int_equal(irb140_model_finalize(&o, NULL), IRB140_OK);
    assert_int_equal(irb140_ik(&o, &T, NULL, &res), IRB140_E_UNSUPPORTED);
    assert_int_equal(irb140_ik_configuration(&o, q, &lab), IRB140_E_UNSUPPORTED);
    assert_int_equal(irb140_ik_nearest(&o, &T, q, qn, NULL), IRB140_E_UNSUPPORTED);
    o = m;
    o.link[1].d = 0.05; /* shoulder offset d2: the wrist centre leaves the arm plane */
    assert_int_equal(irb140_model_finalize(&o, NULL), IRB140_OK);
    assert_int_equal(irb140_ik(&o, &T, NULL, &res), IRB140_E_UNSUPPORTED);
    o = m;
    o.link[4].a = 0.01; /* no longer a spherical wrist */
    assert_int_equal(irb140_model_finalize(&o, NULL), IRB140_OK);
    assert_int_equal(irb140_ik(&o, &T, NULL, &res), IRB140_E_UNSUPPORTED);
    o = m;
    o.dof = 5;
    assert_int_equal(irb140_model_finalize(&o, NULL), IRB140_OK);
    assert_int_equal(irb140_ik(&o, &T, NULL, &res), IRB140_E_UNSUPPORTED);
    o = m;
    o.finalized = 0;
    assert_int_equal(irb140_ik(&o, &T, NULL, &res), IRB140_E_INVAL);
}

static void test_ik_tool_length(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    m.tool_length = 0.1;
    assert_int_equal(irb140_model_finalize(&m, NULL), IRB140_OK);
    assert_int_equal(round_trip(&m, 2000, 3, 1e-8), 0);
    /* the home pose moves 0.1 m along the tool axis (x0 at q = 0) */
    const double q0[6] = {0};
    irb140_transform T;
    fk_transform(&m, q0, &T);
    assert_near(T.p[0], 0.615, 1e-12);
    irb140_ik_result res;
    assert_int_equal(irb140_ik(&m, &T, NULL, &res), IRB140_OK);
    assert_true(find_solution(&res, q0, 1e-12) >= 0);
}

static void test_ik_general_geometry(void **state)
{
    (void)state;
    /* An arm of the same structure with other numbers: elbow offset a3, a2 > 0, offsets. */
    irb140_model m;
    irb140_model_reference(&m);
    m.link[0].a = 0.12;
    m.link[0].d = 0.45;
    m.link[1].a = 0.30;
    m.link[2].a = 0.05;
    m.link[3].d = 0.42;
    m.link[5].d = 0.08;
    const double off[6] = {0.1, 0.5, -0.3, 0.2, 0.15, -0.25};
    for (int i = 0; i < 6; ++i) m.link[i].theta_offset = off[i];
    m.tool_length = 0.03;
    assert_int_equal(irb140_model_finalize(&m, NULL), IRB140_OK);
    round_trip(&m, 3000, 5, 1e-8);
    /* negative a1 and a3 */
    m.link[0].a = -0.05;
    m.link[2].a = -0.04;
    assert_int_equal(irb140_model_finalize(&m, NULL), IRB140_OK);
    round_trip(&m, 3000, 6, 1e-8);
}

static void test_ik_configuration_labels(void **state)
{
    (void)state;
    irb140_model m;
    irb140_model_reference(&m);
    irb140_ik_solution lab;
    double q[6];
    for (int i = 0; i < 6; ++i) q[i] = thesis_rs[1].q_deg[i] * TEST_DEG;
    assert_int_equal(irb140_ik_configuration(&m, q, &lab), IRB140_OK);
    /* test 2 reaches over the top: wrist centre behind axis 1, elbow down */
    assert_int_equal(lab.shoulder, -1);
    assert_int_equal(lab.elbow, -1);
    assert_int_equal(lab.wrist, 1);
    assert_int_equal(lab.cf1, -1); /* floor(−79.56/90) */
    assert_int_equal(lab.cf4, 0);
    assert_int_equal(lab.cf6, -1);
    assert_int_equal(lab.within_limits, 1);
    assert_int_equal(lab.singular, 0);
    for (int i = 0; i < 6; ++i) q[i] = thesis_rs[0].q_deg[i] * TEST_DEG;
    assert_int_equal(irb140_ik_configuration(&m, q, &lab), IRB140_OK);
    assert_int_equal(lab.shoulder, 1);
    assert_int_equal(lab.elbow, 1);
    assert_int_equal(lab.wrist, 1);
    q[4] = -q[4];
    q[5] = 7.0; /* 401°: outside the ±400° range */
    assert_int_equal(irb140_ik_configuration(&m, q, &lab), IRB140_OK);
    assert_int_equal(lab.wrist, -1);
    assert_int_equal(lab.cf6, 4);
    assert_int_equal(lab.within_limits, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ik_random_round_trip),
        cmocka_unit_test(test_ik_thesis_robotstudio_configs),
        cmocka_unit_test(test_ik_home_singular),
        cmocka_unit_test(test_ik_elbow_singular),
        cmocka_unit_test(test_ik_shoulder_singular),
        cmocka_unit_test(test_ik_unreachable),
        cmocka_unit_test(test_ik_joint_limits),
        cmocka_unit_test(test_ik_nearest_and_polish),
        cmocka_unit_test(test_ik_polish_after_snapping),
        cmocka_unit_test(test_ik_representatives),
        cmocka_unit_test(test_ik_invalid),
        cmocka_unit_test(test_ik_tool_length),
        cmocka_unit_test(test_ik_general_geometry),
        cmocka_unit_test(test_ik_configuration_labels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
