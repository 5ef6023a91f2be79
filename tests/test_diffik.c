/*
 * Differential inverse kinematics: J·q̇ = twist and J·q̈ + J̇·q̇ = accel away from
 * singularities, a bounded damped q̇ near the wrist singularity, and the twist and
 * acceleration of a pose-vector trajectory against irb140_pose_derivatives().
 */
#include <string.h>
#include "testutil.h"

static void mat_vec(const double *A, const double *x, double *y)
{
    for (int r = 0; r < 6; ++r) {
        double s = 0.0;
        for (int c = 0; c < 6; ++c) s += A[6 * r + c] * x[c];
        y[r] = s;
    }
}

static double norm6(const double *x)
{
    double s = 0.0;
    for (int k = 0; k < 6; ++k) s += x[k] * x[k];
    return sqrt(s);
}

/*
 * Smallest eigenvalue of the symmetric 6×6 S, and its unit eigenvector in vec (may be
 * NULL), by cyclic Jacobi rotations (independent of Eigen).
 */
static double sym_min_eig(const double *S_in, double *vec)
{
    double S[36], V[36] = {0};
    memcpy(S, S_in, sizeof S);
    for (int k = 0; k < 6; ++k) V[7 * k] = 1.0;
    for (int sweep = 0; sweep < 50; ++sweep) {
        double off = 0.0;
        for (int p = 0; p < 6; ++p)
            for (int q = p + 1; q < 6; ++q) off += S[6 * p + q] * S[6 * p + q];
        if (off < 1e-30) break;
        for (int p = 0; p < 6; ++p)
            for (int q = p + 1; q < 6; ++q) {
                const double apq = S[6 * p + q];
                if (apq == 0.0) continue;
                const double theta = (S[6 * q + q] - S[6 * p + p]) / (2.0 * apq);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 6; ++k) { /* columns p, q of S and V */
                    const double a = S[6 * k + p], b = S[6 * k + q];
                    S[6 * k + p] = c * a - s * b;
                    S[6 * k + q] = s * a + c * b;
                    const double va = V[6 * k + p], vb = V[6 * k + q];
                    V[6 * k + p] = c * va - s * vb;
                    V[6 * k + q] = s * va + c * vb;
                }
                for (int k = 0; k < 6; ++k) { /* rows p, q */
                    const double a = S[6 * p + k], b = S[6 * q + k];
                    S[6 * p + k] = c * a - s * b;
                    S[6 * q + k] = s * a + c * b;
                }
            }
    }
    int imin = 0;
    for (int k = 1; k < 6; ++k)
        if (S[7 * k] < S[7 * imin]) imin = k;
    if (vec)
        for (int k = 0; k < 6; ++k) vec[k] = V[6 * k + imin];
    return S[7 * imin];
}

/* Smallest singular value of the 6×6 J via the eigenvalues of JᵀJ. */
static double sigma_min_of(const double *J)
{
    double S[36];
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) {
            double s = 0.0;
            for (int k = 0; k < 6; ++k) s += J[6 * k + r] * J[6 * k + c];
            S[6 * r + c] = s;
        }
    const double e = sym_min_eig(S, NULL);
    return sqrt(e > 0.0 ? e : 0.0);
}

/* x = A⁻¹ b by Gaussian elimination with partial pivoting (the undamped reference). */
static void solve_plain(const double *A_in, const double *b_in, double *x)
{
    double A[36], b[6];
    memcpy(A, A_in, sizeof A);
    memcpy(b, b_in, sizeof b);
    for (int c = 0; c < 6; ++c) {
        int p = c;
        for (int r = c + 1; r < 6; ++r)
            if (fabs(A[6 * r + c]) > fabs(A[6 * p + c])) p = r;
        for (int k = 0; k < 6; ++k) {
            const double t = A[6 * c + k];
            A[6 * c + k] = A[6 * p + k];
            A[6 * p + k] = t;
        }
        const double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < 6; ++r) {
            const double f = A[6 * r + c] / A[6 * c + c];
            for (int k = c; k < 6; ++k) A[6 * r + k] -= f * A[6 * c + k];
            b[r] -= f * b[c];
        }
    }
    for (int r = 5; r >= 0; --r) {
        double s = b[r];
        for (int k = r + 1; k < 6; ++k) s -= A[6 * r + k] * x[k];
        x[r] = s / A[6 * r + r];
    }
}

static void test_diffik_velocity_exact(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    test_rng rng;
    test_rng_seed(&rng, 21);
    int checked = 0;
    for (int t = 0; t < 2000; ++t) {
        double q[6], twist[6], qd[6], J[36], v[6], sigma;
        test_random_q(&rng, &m, 0.05, q);
        test_random_vec(&rng, 6, 1.0, twist);
        assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, NULL, qd, &sigma), IRB140_OK);
        assert_int_equal(irb140_jacobian(&m, &d, q, J), IRB140_OK);
        assert_near(sigma, sigma_min_of(J), 1e-8);
        if (sigma < 0.05) continue; /* damped there: J q̇ ≠ twist by design */
        ++checked;
        mat_vec(J, qd, v);
        test_assert_near_vec(v, twist, 6, 1e-10, "J qd");
        /* sigma_min may be NULL */
        double qd2[6];
        assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, NULL, qd2, NULL), IRB140_OK);
        test_assert_near_vec(qd2, qd, 6, 0.0, "qd without sigma");
    }
    print_message("undamped samples checked: %d of 2000\n", checked);
    assert_true(checked > 1000);
}

static void test_diffik_acceleration_exact(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    test_rng rng;
    test_rng_seed(&rng, 22);
    int checked = 0;
    for (int t = 0; t < 2000; ++t) {
        double q[6], qd[6], acc[6], qdd[6], J[36], Jdqd[6], v[6];
        test_random_q(&rng, &m, 0.05, q);
        test_random_vec(&rng, 6, 2.0, qd);
        test_random_vec(&rng, 6, 3.0, acc);
        assert_int_equal(irb140_jacobian(&m, &d, q, J), IRB140_OK);
        if (sigma_min_of(J) < 0.05) continue;
        ++checked;
        assert_int_equal(irb140_diffik_acceleration(&m, &d, q, qd, acc, NULL, qdd), IRB140_OK);
        assert_int_equal(irb140_jacobian(&m, &d, q, J), IRB140_OK);
        assert_int_equal(irb140_jacobian_dot_qd(&m, &d, q, qd, Jdqd), IRB140_OK);
        mat_vec(J, qdd, v);
        for (int k = 0; k < 6; ++k) v[k] += Jdqd[k];
        test_assert_near_vec(v, acc, 6, 1e-10, "J qdd + Jdot qd");
    }
    assert_true(checked > 1000);
}

static void test_diffik_damped_near_singularity(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    const double sigma_th = 0.05, lambda_max = 0.05;
    test_rng rng;
    test_rng_seed(&rng, 23);
    const double q5s[4] = {1e-3, 1e-4, 1e-6, 0.0};
    for (int t = 0; t < 200; ++t) {
        double q[6], twist[6];
        test_random_q(&rng, &m, 0.3, q);
        test_random_vec(&rng, 6, 1.0, twist);
        for (int j = 0; j < 4; ++j) {
            q[4] = q5s[j];
            double qd[6], J[36], sigma;
            assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, NULL, qd, &sigma), IRB140_OK);
            assert_int_equal(irb140_jacobian(&m, &d, q, J), IRB140_OK);
            const double sref = sigma_min_of(J);
            /* eigenvalues of JᵀJ resolve σ only to ~√ε·σ_max near 0 */
            assert_near(sigma, sref, 5e-8);
            assert_true(sigma < sigma_th);
            /* q̇ = Σ σ_i/(σ_i² + λ²)·v_i u_iᵀ twist and σ/(σ² + λ²) <= 1/(2λ) for every σ */
            const double r = sigma / sigma_th;
            const double lambda = sqrt((1.0 - r * r) * lambda_max * lambda_max);
            const double bound = norm6(twist) / (2.0 * lambda);
            assert_true(norm6(qd) <= bound * (1.0 + 1e-9));
            if (q5s[j] == 1e-4) {
                /* a twist with a part along the lost direction u_min (eigenvector of J Jᵀ):
                   the exact inverse is huge, >= |u_minᵀ twist| / σ_min */
                double JJt[36], u[6], tw[6], x[6], qdu[6];
                for (int a = 0; a < 6; ++a)
                    for (int b = 0; b < 6; ++b) {
                        double sum = 0.0;
                        for (int k = 0; k < 6; ++k) sum += J[6 * a + k] * J[6 * b + k];
                        JJt[6 * a + b] = sum;
                    }
                sym_min_eig(JJt, u);
                for (int k = 0; k < 6; ++k) tw[k] = u[k] + 0.3 * twist[k];
                solve_plain(J, tw, x);
                assert_int_equal(irb140_diffik_velocity(&m, &d, q, tw, NULL, qdu, NULL), IRB140_OK);
                const double bound_u = norm6(tw) / (2.0 * lambda);
                assert_true(norm6(qdu) <= bound_u * (1.0 + 1e-9));
                assert_true(norm6(x) > 50.0 * bound_u);
            }
        }
    }
    /* explicit, documented options give the same as the defaults */
    double q[6] = {0.3, 0.2, -0.4, 0.5, 1e-4, 0.1}, twist[6] = {0.1, -0.2, 0.3, 0.4, -0.5, 0.6};
    double qd1[6], qd2[6], qd3[6];
    irb140_dls_options opt = {0.05, 0.05};
    assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, NULL, qd1, NULL), IRB140_OK);
    assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, &opt, qd2, NULL), IRB140_OK);
    test_assert_near_vec(qd1, qd2, 6, 1e-15, "defaults");
    /* more damping, smaller q̇ */
    opt.lambda_max = 0.2;
    assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, &opt, qd3, NULL), IRB140_OK);
    assert_true(norm6(qd3) < norm6(qd1));
}

static void test_diffik_pose_rates(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    test_rng rng;
    test_rng_seed(&rng, 24);
    for (int t = 0; t < 2000; ++t) {
        double q[6], qd[6], qdd[6], pose[7], pose_d[7], pose_dd[7];
        test_random_q(&rng, &m, 0.0, q);
        test_random_vec(&rng, 6, 2.0, qd);
        test_random_vec(&rng, 6, 5.0, qdd);
        assert_int_equal(irb140_pose_derivatives(&m, &d, q, qd, qdd, NULL, pose, pose_d, pose_dd),
                         IRB140_OK);
        double J[36], Jdqd[6], twist_ref[6], acc_ref[6], twist[6], acc[6];
        assert_int_equal(irb140_jacobian(&m, &d, q, J), IRB140_OK);
        assert_int_equal(irb140_jacobian_dot_qd(&m, &d, q, qd, Jdqd), IRB140_OK);
        mat_vec(J, qd, twist_ref);
        mat_vec(J, qdd, acc_ref);
        for (int k = 0; k < 6; ++k) acc_ref[k] += Jdqd[k];
        irb140_twist_from_pose_rate(pose, pose_d, twist);
        irb140_accel_from_pose_acc(pose, pose_dd, acc);
        test_assert_near_vec(twist, twist_ref, 6, 1e-12, "twist");
        test_assert_near_vec(acc, acc_ref, 6, 1e-10, "accel");
        /* the other quaternion sign, with its derivatives, is the same motion */
        for (int k = 3; k < 7; ++k) {
            pose[k] = -pose[k];
            pose_d[k] = -pose_d[k];
            pose_dd[k] = -pose_dd[k];
        }
        irb140_twist_from_pose_rate(pose, pose_d, twist);
        irb140_accel_from_pose_acc(pose, pose_dd, acc);
        test_assert_near_vec(twist, twist_ref, 6, 1e-12, "twist, -quat");
        test_assert_near_vec(acc, acc_ref, 6, 1e-10, "accel, -quat");
        /* round trip: pose rate -> twist -> q̇ */
        double sigma, qd_back[6];
        irb140_twist_from_pose_rate(pose, pose_d, twist);
        assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, NULL, qd_back, &sigma), IRB140_OK);
        if (sigma >= 0.05) test_assert_near_vec(qd_back, qd, 6, 1e-8, "qd round trip");
    }
}

static void test_diffik_invalid(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    double q[6] = {0.3, 0.2, -0.4, 0.5, 0.6, 0.1}, twist[6] = {0.1, 0, 0, 0, 0, 0}, qd[6];
    assert_int_equal(irb140_diffik_velocity(NULL, &d, q, twist, NULL, qd, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_diffik_velocity(&m, NULL, q, twist, NULL, qd, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_diffik_velocity(&m, &d, q, NULL, NULL, qd, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, NULL, NULL, NULL), IRB140_E_INVAL);
    assert_int_equal(irb140_diffik_acceleration(&m, &d, q, NULL, twist, NULL, qd), IRB140_E_INVAL);
    irb140_dls_options bad = {-1.0, 0.0};
    assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, &bad, qd, NULL), IRB140_E_INVAL);
    twist[2] = NAN;
    assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, NULL, qd, NULL), IRB140_E_NONFINITE);
    assert_int_equal(irb140_diffik_acceleration(&m, &d, q, q, twist, NULL, qd), IRB140_E_NONFINITE);
    twist[2] = 0.0;
    q[1] = INFINITY;
    assert_int_equal(irb140_diffik_velocity(&m, &d, q, twist, NULL, qd, NULL), IRB140_E_NONFINITE);
    q[1] = 0.2;
    irb140_model five = m;
    five.dof = 5;
    assert_int_equal(irb140_model_finalize(&five, NULL), IRB140_OK);
    assert_int_equal(irb140_diffik_velocity(&five, &d, q, twist, NULL, qd, NULL), IRB140_E_UNSUPPORTED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_diffik_velocity_exact),
        cmocka_unit_test(test_diffik_acceleration_exact),
        cmocka_unit_test(test_diffik_damped_near_singularity),
        cmocka_unit_test(test_diffik_pose_rates),
        cmocka_unit_test(test_diffik_invalid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
