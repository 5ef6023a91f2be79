/*
 * Dynamics cross-checks between independent algorithms and physical laws:
 * RNEA = M q̈ + C q̇ + G (+ F), CRBA against RNEA columns, forward dynamics (Cholesky and ABA)
 * inverting RNEA, skew symmetry of Ṁ − 2C, energy balance of a simulated motion, regressor
 * identity, external wrench = Jᵀ w, the 2-link closed form of the reference.
 */
#include <string.h>
#include "testutil.h"

#define N 6
#define STATES 200

typedef struct variant {
    const char *name;
    double tool_length;
    double payload_mass;
    double armature;
    double viscous;
    double coulomb;
} variant;

/* The reference model, then with a tool and payload, then with drive terms. */
static const variant variants[] = {
    {"reference", 0.0, 0.0, 0.0, 0.0, 0.0},
    {"tool+payload", 0.12, 4.5, 0.0, 0.0, 0.0},
    {"drive terms", 0.0, 0.0, 0.35, 2.0, 1.5},
};

static void build_variant(const variant *v, irb140_model *m)
{
    irb140_model_reference(m);
    m->tool_length = v->tool_length;
    if (v->payload_mass > 0.0) {
        m->payload.mass = v->payload_mass;
        const double com[3] = {0.02, -0.01, 0.08};
        const double I[6] = {0.012, 0.011, 0.008, 0.0005, -0.0003, 0.0002};
        memcpy(m->payload.com, com, sizeof com);
        memcpy(m->payload.inertia, I, sizeof I);
    }
    for (int i = 0; i < N; ++i) {
        m->link[i].armature = v->armature / (i + 1);
        m->link[i].viscous = v->viscous / (i + 1);
        m->link[i].coulomb = v->coulomb / (i + 1);
    }
    assert_int_equal(irb140_model_finalize(m, NULL), IRB140_OK);
}

static void random_state(test_rng *r, const irb140_model *m, double *q, double *qd, double *qdd)
{
    test_random_q(r, m, 0.0, q);
    test_random_vec(r, m->dof, 2.0, qd);
    test_random_vec(r, m->dof, 5.0, qdd);
}

static double norm_inf(const double *x, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i) s = fmax(s, fabs(x[i]));
    return s;
}

static void test_rnea_equals_mass_coriolis_gravity(void **state)
{
    (void)state;
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; ++v) {
        irb140_model m;
        irb140_data d;
        build_variant(&variants[v], &m);
        test_rng r;
        test_rng_seed(&r, 11 + v);
        for (int s = 0; s < STATES; ++s) {
            double q[N], qd[N], qdd[N], tau[N], M[N * N], c[N], g[N], f[N], sum[N];
            random_state(&r, &m, q, qd, qdd);
            assert_int_equal(irb140_rnea(&m, &d, q, qd, qdd, tau), 0);
            assert_int_equal(irb140_crba(&m, &d, q, M), 0);
            assert_int_equal(irb140_coriolis(&m, &d, q, qd, c), 0);
            assert_int_equal(irb140_gravity(&m, &d, q, g), 0);
            assert_int_equal(irb140_friction_sign(&m, qd, f), 0);
            for (int i = 0; i < N; ++i) {
                sum[i] = c[i] + g[i] + f[i];
                for (int j = 0; j < N; ++j) sum[i] += M[i * N + j] * qdd[j];
            }
            test_assert_near_vec(tau, sum, N, 1e-10 * (1.0 + norm_inf(tau, N)), variants[v].name);
        }
    }
}

/* Column j of M is the torque for q̈ = e_j with no gravity, no velocity: CRBA vs RNEA. */
static void test_crba_against_rnea_columns(void **state)
{
    (void)state;
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; ++v) {
        irb140_model m;
        irb140_data d;
        build_variant(&variants[v], &m);
        test_rng r;
        test_rng_seed(&r, 21 + v);
        const irb140_rnea_options opt = {.no_gravity = 1};
        for (int s = 0; s < STATES; ++s) {
            double q[N], M[N * N], zero[N] = {0};
            test_random_q(&r, &m, 0.0, q);
            assert_int_equal(irb140_crba(&m, &d, q, M), 0);
            for (int j = 0; j < N; ++j) {
                double e[N] = {0}, col[N], Mcol[N];
                e[j] = 1.0;
                assert_int_equal(irb140_rnea_ext(&m, &d, q, zero, e, &opt, col), 0);
                for (int i = 0; i < N; ++i) Mcol[i] = M[i * N + j];
                test_assert_near_vec(Mcol, col, N, 1e-12, "M column");
            }
            for (int i = 0; i < N; ++i)
                for (int j = 0; j < N; ++j) assert_true(M[i * N + j] == M[j * N + i]);
        }
    }
}

static void test_forward_dynamics_inverts_rnea(void **state)
{
    (void)state;
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; ++v) {
        irb140_model m;
        irb140_data d;
        build_variant(&variants[v], &m);
        test_rng r;
        test_rng_seed(&r, 31 + v);
        for (int s = 0; s < STATES; ++s) {
            double q[N], qd[N], qdd[N], tau[N], out_chol[N], out_aba[N];
            random_state(&r, &m, q, qd, qdd);
            assert_int_equal(irb140_rnea(&m, &d, q, qd, qdd, tau), 0);
            assert_int_equal(irb140_forward_dynamics(&m, &d, q, qd, tau, out_chol), 0);
            assert_int_equal(irb140_aba(&m, &d, q, qd, tau, out_aba), 0);
            /* the wrist's small inertias amplify rounding in q̈: compare relative to q̈'s size */
            test_assert_near_vec(out_chol, qdd, N, 1e-8, "cholesky(rnea(qdd))");
            test_assert_near_vec(out_aba, qdd, N, 1e-8, "aba(rnea(qdd))");
            test_assert_near_vec(out_aba, out_chol, N, 1e-8, "aba vs cholesky");
        }
    }
}

/*
 * Ṁ − 2C is skew-symmetric for the Christoffel C: xᵀ Ṁ x = 2 xᵀ C(q, q̇) x for every x.
 * C(q, q̇) x is the symmetric bilinear form of the Coriolis vector c(q, u) = C(q, u) u,
 * recovered by polarisation: C(q, q̇) x = (c(q̇ + x) − c(q̇ − x)) / 4. Ṁ = ∂M/∂q · q̇ by
 * central differences (in the test only).
 */
static void test_mdot_minus_2c_skew(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    test_rng r;
    test_rng_seed(&r, 41);
    for (int s = 0; s < 100; ++s) {
        double q[N], qd[N], x[N];
        test_random_q(&r, &m, 0.1, q);
        test_random_vec(&r, N, 2.0, qd);
        test_random_vec(&r, N, 1.0, x);
        const double h = 1e-6;
        double qp[N], qm[N], Mp[N * N], Mm[N * N];
        for (int i = 0; i < N; ++i) {
            qp[i] = q[i] + h * qd[i];
            qm[i] = q[i] - h * qd[i];
        }
        irb140_crba(&m, &d, qp, Mp);
        irb140_crba(&m, &d, qm, Mm);
        double up[N], um[N], cp[N], cm[N];
        for (int i = 0; i < N; ++i) {
            up[i] = qd[i] + x[i];
            um[i] = qd[i] - x[i];
        }
        irb140_coriolis(&m, &d, q, up, cp);
        irb140_coriolis(&m, &d, q, um, cm);
        double xMdx = 0.0, xCx = 0.0, scale = 0.0;
        for (int i = 0; i < N; ++i) {
            for (int j = 0; j < N; ++j) xMdx += x[i] * (Mp[i * N + j] - Mm[i * N + j]) / (2 * h) * x[j];
            xCx += x[i] * (cp[i] - cm[i]) / 4.0;
            scale += fabs(x[i] * cp[i]) + fabs(x[i] * cm[i]);
        }
        assert_near(xMdx, 2.0 * xCx, 1e-6 * (1.0 + scale));
    }
}

/* Kinetic energy from body velocities equals ½ q̇ᵀ M q̇ (two independent computations). */
static void test_kinetic_energy_matches_mass_matrix(void **state)
{
    (void)state;
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; ++v) {
        irb140_model m;
        irb140_data d;
        build_variant(&variants[v], &m);
        test_rng r;
        test_rng_seed(&r, 51 + v);
        for (int s = 0; s < STATES; ++s) {
            double q[N], qd[N], qdd[N], M[N * N], T, V;
            random_state(&r, &m, q, qd, qdd);
            irb140_crba(&m, &d, q, M);
            assert_int_equal(irb140_energy(&m, &d, q, qd, &T, &V), 0);
            double qMq = 0.0;
            for (int i = 0; i < N; ++i)
                for (int j = 0; j < N; ++j) qMq += qd[i] * M[i * N + j] * qd[j];
            assert_near(T, 0.5 * qMq, 1e-12 * (1.0 + T));
            /* G = ∂V/∂q by central differences */
            double g[N];
            irb140_gravity(&m, &d, q, g);
            for (int i = 0; i < N; ++i) {
                double qp[N], qm[N], Vp, Vm;
                memcpy(qp, q, sizeof q);
                memcpy(qm, q, sizeof q);
                qp[i] += 1e-6;
                qm[i] -= 1e-6;
                irb140_energy(&m, &d, qp, qd, NULL, &Vp);
                irb140_energy(&m, &d, qm, qd, NULL, &Vm);
                assert_near(g[i], (Vp - Vm) / 2e-6, 1e-6);
            }
        }
    }
}

/* RK4 step of the forward dynamics with constant τ. */
static void rk4_step(const irb140_model *m, irb140_data *d, double *q, double *qd, const double *tau, double dt)
{
    double k1q[N], k1v[N], k2q[N], k2v[N], k3q[N], k3v[N], k4q[N], k4v[N], qt[N], vt[N];
    memcpy(k1q, qd, sizeof k1q);
    irb140_forward_dynamics(m, d, q, qd, tau, k1v);
    for (int i = 0; i < N; ++i) { qt[i] = q[i] + 0.5 * dt * k1q[i]; vt[i] = qd[i] + 0.5 * dt * k1v[i]; }
    memcpy(k2q, vt, sizeof k2q);
    irb140_forward_dynamics(m, d, qt, vt, tau, k2v);
    for (int i = 0; i < N; ++i) { qt[i] = q[i] + 0.5 * dt * k2q[i]; vt[i] = qd[i] + 0.5 * dt * k2v[i]; }
    memcpy(k3q, vt, sizeof k3q);
    irb140_forward_dynamics(m, d, qt, vt, tau, k3v);
    for (int i = 0; i < N; ++i) { qt[i] = q[i] + dt * k3q[i]; vt[i] = qd[i] + dt * k3v[i]; }
    memcpy(k4q, vt, sizeof k4q);
    irb140_forward_dynamics(m, d, qt, vt, tau, k4v);
    for (int i = 0; i < N; ++i) {
        q[i] += dt / 6.0 * (k1q[i] + 2 * k2q[i] + 2 * k3q[i] + k4q[i]);
        qd[i] += dt / 6.0 * (k1v[i] + 2 * k2v[i] + 2 * k3v[i] + k4v[i]);
    }
}

/*
 * d/dt(T + V) = τ·q̇: along a motion under piecewise-constant torques, the energy gained
 * equals the work done, and with τ = 0 the energy is conserved (up to RK4's error).
 */
static void test_energy_balance_along_motion(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    for (int with_torque = 0; with_torque < 2; ++with_torque) {
        double q[N] = {0.1, -0.3, 0.4, 0.5, -0.6, 0.2}, qd[N] = {0.5, -0.4, 0.3, 1.0, -1.0, 2.0};
        double T0, V0, T, V, work = 0.0;
        irb140_energy(&m, &d, q, qd, &T0, &V0);
        const double dt = 1e-4;
        for (int k = 0; k < 5000; ++k) {
            double tau[N] = {0};
            if (with_torque)
                for (int i = 0; i < N; ++i) tau[i] = (i < 3 ? 20.0 : 0.5) * sin(3.0 * k * dt + i);
            /* work over the step by Simpson's rule on τ·q̇ (τ constant over the step) */
            double qs[N], vs[N], p0 = 0.0, pm = 0.0, p1 = 0.0;
            memcpy(qs, q, sizeof q);
            memcpy(vs, qd, sizeof qd);
            for (int i = 0; i < N; ++i) p0 += tau[i] * qd[i];
            rk4_step(&m, &d, qs, vs, tau, dt / 2);
            for (int i = 0; i < N; ++i) pm += tau[i] * vs[i];
            rk4_step(&m, &d, qs, vs, tau, dt / 2);
            for (int i = 0; i < N; ++i) p1 += tau[i] * vs[i];
            work += dt / 6.0 * (p0 + 4 * pm + p1);
            memcpy(q, qs, sizeof q);
            memcpy(qd, vs, sizeof qd);
        }
        irb140_energy(&m, &d, q, qd, &T, &V);
        const double gained = (T + V) - (T0 + V0);
        assert_near(gained, work, 1e-6 * (1.0 + fabs(T0) + fabs(V0)));
        if (!with_torque) assert_true(fabs(work) == 0.0);
    }
}

static void test_regressor_identity(void **state)
{
    (void)state;
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; ++v) {
        irb140_model m;
        irb140_data d;
        build_variant(&variants[v], &m);
        test_rng r;
        test_rng_seed(&r, 61 + v);
        double pi[IRB140_REGRESSOR_MAX_COLS];
        assert_int_equal(irb140_model_parameters(&m, pi), 0);
        /* the mass entries are the link masses (payload on the last link) */
        assert_near(pi[0], m.link[0].body.mass, 0.0);
        assert_near(pi[50], m.link[5].body.mass + m.payload.mass, 1e-15);
        const int cols = IRB140_REGRESSOR_COLS(N);
        for (int s = 0; s < STATES; ++s) {
            double q[N], qd[N], qdd[N], tau[N], Y[N * IRB140_REGRESSOR_MAX_COLS], Ypi[N];
            random_state(&r, &m, q, qd, qdd);
            irb140_rnea(&m, &d, q, qd, qdd, tau);
            assert_int_equal(irb140_regressor(&m, &d, q, qd, qdd, Y), 0);
            for (int i = 0; i < N; ++i) {
                Ypi[i] = 0.0;
                for (int c = 0; c < cols; ++c) Ypi[i] += Y[i * cols + c] * pi[c];
            }
            test_assert_near_vec(Ypi, tau, N, 1e-10 * (1.0 + norm_inf(tau, N)), "Y*pi");
            /* link i's parameters cannot act on joints beyond i: Y is block upper-triangular */
            for (int j = 0; j < N; ++j)
                for (int i = 0; i < j; ++i)
                    for (int p = 0; p < IRB140_LINK_PARAMS; ++p)
                        assert_true(Y[j * cols + IRB140_LINK_PARAMS * i + p] == 0.0);
        }
    }
}

/* A wrench w on the tool adds −Jᵀ w to the required torques (Jacobian vs RNEA). */
static void test_external_wrench_is_jacobian_transpose(void **state)
{
    (void)state;
    for (size_t v = 0; v < 2; ++v) {
        irb140_model m;
        irb140_data d;
        build_variant(&variants[v], &m);
        test_rng r;
        test_rng_seed(&r, 71 + v);
        for (int s = 0; s < STATES; ++s) {
            double q[N], qd[N], qdd[N], w[6], tau0[N], tau1[N], J[6 * N], JTw[N];
            random_state(&r, &m, q, qd, qdd);
            test_random_vec(&r, 6, 50.0, w);
            const irb140_rnea_options opt = {.wrench = w};
            irb140_rnea(&m, &d, q, qd, qdd, tau0);
            irb140_rnea_ext(&m, &d, q, qd, qdd, &opt, tau1);
            irb140_jacobian(&m, &d, q, J);
            for (int i = 0; i < N; ++i) {
                JTw[i] = 0.0;
                for (int k = 0; k < 6; ++k) JTw[i] += J[k * N + i] * w[k];
                tau1[i] -= tau0[i] - JTw[i];
            }
            const double zero[N] = {0};
            test_assert_near_vec(tau1, zero, N, 1e-10, "rnea(w) - (rnea - J^T w)");
        }
    }
}

/* The payload is a rigid body on the flange, by two laws the lumping into link n's inertia does
 * not use: its weight m·g at its COM p_c = p + R c (flange pose from FK) is an external wrench,
 *   G_with = G_without − Jᵀ [m g; (R c) × m g]   (J: the flange Jacobian, tool_length 0);
 * its kinetic energy ½ m |v_c|² + ½ ωᵀ (R I_c Rᵀ) ω adds to M
 *   M_with − M_without = m J_cᵀ J_c + J_ωᵀ R I_c Rᵀ J_ω,   J_c = J_v − [R c]× J_ω. */
static void test_payload_is_a_body_on_the_flange(void **state)
{
    (void)state;
    irb140_model m0, m1;
    irb140_data d;
    build_variant(&variants[0], &m0);
    m1 = m0;
    const irb140_inertial P = {3.0, {0.04, 0.02, 0.10}, {0.012, 0.010, 0.008, 0.0005, 0.0, 0.001}};
    m1.payload = P;
    assert_int_equal(irb140_model_finalize(&m1, NULL), IRB140_OK);
    double Ic[9];
    irb140_inertia_to_matrix(P.inertia, Ic);
    test_rng r;
    test_rng_seed(&r, 97);
    for (int s = 0; s < STATES; ++s) {
        double q[N], qd[N], qdd[N], J[6 * N], g0[N], g1[N], M0[N * N], M1[N * N];
        random_state(&r, &m0, q, qd, qdd);
        irb140_fk(&m0, &d, q, NULL);
        const irb140_transform F = *irb140_flange(&m0, &d);
        irb140_jacobian(&m0, &d, q, J);
        irb140_gravity(&m0, &d, q, g0);
        irb140_gravity(&m1, &d, q, g1);
        irb140_crba(&m0, &d, q, M0);
        irb140_crba(&m1, &d, q, M1);
        double rc[3], f[3], mo[3], RI[9] = {0}, I0[9] = {0};
        for (int a = 0; a < 3; ++a) {
            rc[a] = F.R[3 * a] * P.com[0] + F.R[3 * a + 1] * P.com[1] + F.R[3 * a + 2] * P.com[2];
            f[a] = P.mass * m0.gravity[a];
        }
        mo[0] = rc[1] * f[2] - rc[2] * f[1];
        mo[1] = rc[2] * f[0] - rc[0] * f[2];
        mo[2] = rc[0] * f[1] - rc[1] * f[0];
        for (int a = 0; a < 3; ++a) /* I0 = R Ic Rᵀ */
            for (int b = 0; b < 3; ++b)
                for (int k = 0; k < 3; ++k) RI[3 * a + b] += F.R[3 * a + k] * Ic[3 * k + b];
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                for (int k = 0; k < 3; ++k) I0[3 * a + b] += RI[3 * a + k] * F.R[3 * b + k];
        double gw[N], Jc[3 * N], dM[N * N];
        for (int i = 0; i < N; ++i) {
            const double *w = &J[3 * N]; /* rows 3..5: ω */
            gw[i] = g0[i];
            for (int a = 0; a < 3; ++a) gw[i] -= J[a * N + i] * f[a] + J[(3 + a) * N + i] * mo[a];
            /* J_c = J_v + J_ω × ... : v_c = v + ω × (R c) = v − (R c) × ω */
            Jc[0 * N + i] = J[0 * N + i] + w[1 * N + i] * rc[2] - w[2 * N + i] * rc[1];
            Jc[1 * N + i] = J[1 * N + i] + w[2 * N + i] * rc[0] - w[0 * N + i] * rc[2];
            Jc[2 * N + i] = J[2 * N + i] + w[0 * N + i] * rc[1] - w[1 * N + i] * rc[0];
        }
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) {
                double v = 0.0;
                for (int a = 0; a < 3; ++a) v += P.mass * Jc[a * N + i] * Jc[a * N + j];
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) v += J[(3 + a) * N + i] * I0[3 * a + b] * J[(3 + b) * N + j];
                dM[i * N + j] = M1[i * N + j] - M0[i * N + j] - v;
            }
        const double zero[N * N] = {0};
        test_assert_near_vec(g1, gw, N, 1e-10, "G with payload vs G - J^T (weight of the payload)");
        test_assert_near_vec(dM, zero, N * N, 1e-12, "M with payload - M - kinetic energy of the payload");
    }
}

/* Gravity along any direction: G(g) is linear in g, and a custom vector is honoured. */
static void test_gravity_vector(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    test_rng r;
    test_rng_seed(&r, 81);
    for (int s = 0; s < 50; ++s) {
        double q[N], zero[N] = {0}, gx[N], gy[N], gz[N], gsum[N], gv[3], expect[N];
        test_random_q(&r, &m, 0.0, q);
        test_random_vec(&r, 3, 10.0, gv);
        const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
        irb140_rnea_options o = {0};
        o.gravity = ex; irb140_rnea_ext(&m, &d, q, zero, zero, &o, gx);
        o.gravity = ey; irb140_rnea_ext(&m, &d, q, zero, zero, &o, gy);
        o.gravity = ez; irb140_rnea_ext(&m, &d, q, zero, zero, &o, gz);
        o.gravity = gv; irb140_rnea_ext(&m, &d, q, zero, zero, &o, gsum);
        for (int i = 0; i < N; ++i) expect[i] = gv[0] * gx[i] + gv[1] * gy[i] + gv[2] * gz[i];
        test_assert_near_vec(gsum, expect, N, 1e-10, "G linear in g");
        /* the model's own gravity is −g0 z */
        double g[N];
        irb140_gravity(&m, &d, q, g);
        for (int i = 0; i < N; ++i) expect[i] = -IRB140_G0 * gz[i];
        test_assert_near_vec(g, expect, N, 1e-10, "G of the model");
    }
}

/* The 2-link arm of the reference (Kelly & Santibáñez ex. 11.2) against its closed form. */
static void test_two_link_closed_form(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_error err;
    assert_int_equal(irb140_model_load(IRB140_MODELS_DIR "/two_link.yaml", &m, &err), 0);
    assert_int_equal(m.dof, 2);
    const double l1 = 0.45, lc1 = 0.091, lc2 = 0.048, m1 = 23.902, m2 = 3.880;
    const double I1 = 1.266, I2 = 0.093, g = 9.80665;
    test_rng r;
    test_rng_seed(&r, 91);
    for (int s = 0; s < 500; ++s) {
        double q[2], qd[2], qdd[2];
        test_random_vec(&r, 2, TEST_PI, q);
        test_random_vec(&r, 2, 3.0, qd);
        test_random_vec(&r, 2, 10.0, qdd);
        const double c2 = cos(q[1]), s2 = sin(q[1]);
        const double M11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I1 + I2;
        const double M12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2, M22 = m2 * lc2 * lc2 + I2;
        const double Cqd[2] = {-m2 * l1 * lc2 * s2 * (2 * qd[0] * qd[1] + qd[1] * qd[1]),
                               m2 * l1 * lc2 * s2 * qd[0] * qd[0]};
        const double G[2] = {(m1 * lc1 + m2 * l1) * g * sin(q[0]) + m2 * lc2 * g * sin(q[0] + q[1]),
                             m2 * lc2 * g * sin(q[0] + q[1])};
        const double Mref[4] = {M11, M12, M12, M22};
        double M[4], c[2], gq[2], tau[2];
        irb140_crba(&m, &d, q, M);
        irb140_coriolis(&m, &d, q, qd, c);
        irb140_gravity(&m, &d, q, gq);
        irb140_rnea(&m, &d, q, qd, qdd, tau);
        test_assert_near_vec(M, Mref, 4, 1e-12, "M");
        test_assert_near_vec(c, Cqd, 2, 1e-12, "C qd");
        test_assert_near_vec(gq, G, 2, 1e-12, "G");
        const double tref[2] = {M11 * qdd[0] + M12 * qdd[1] + Cqd[0] + G[0],
                                M12 * qdd[0] + M22 * qdd[1] + Cqd[1] + G[1]};
        test_assert_near_vec(tau, tref, 2, 1e-12, "tau");
    }
}

/* NaN/Inf in any input: a clear code and the output left as it was. */
static void test_nonfinite_inputs(void **state)
{
    (void)state;
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    const double bad[2] = {NAN, INFINITY};
    for (int b = 0; b < 2; ++b)
        for (int which = 0; which < 3; ++which)
            for (int j = 0; j < N; ++j) {
                double q[N] = {0}, qd[N] = {0}, qdd[N] = {0}, out[N], M[N * N];
                double *arg = which == 0 ? q : which == 1 ? qd : qdd;
                arg[j] = bad[b];
                for (int i = 0; i < N; ++i) out[i] = 12345.0;
                assert_int_equal(irb140_rnea(&m, &d, q, qd, qdd, out), IRB140_E_NONFINITE);
                assert_int_equal(irb140_aba(&m, &d, q, qd, qdd, out), IRB140_E_NONFINITE);
                assert_int_equal(irb140_forward_dynamics(&m, &d, q, qd, qdd, out), IRB140_E_NONFINITE);
                for (int i = 0; i < N; ++i) assert_true(out[i] == 12345.0);
                if (which == 0) {
                    assert_int_equal(irb140_crba(&m, &d, q, M), IRB140_E_NONFINITE);
                    assert_int_equal(irb140_gravity(&m, &d, q, out), IRB140_E_NONFINITE);
                }
            }
    double q[N] = {0};
    assert_int_equal(irb140_rnea(NULL, &d, q, q, q, q), IRB140_E_INVAL);
    irb140_model unfinished = m;
    unfinished.finalized = 0;
    assert_int_equal(irb140_rnea(&unfinished, &d, q, q, q, q), IRB140_E_INVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rnea_equals_mass_coriolis_gravity),
        cmocka_unit_test(test_crba_against_rnea_columns),
        cmocka_unit_test(test_forward_dynamics_inverts_rnea),
        cmocka_unit_test(test_mdot_minus_2c_skew),
        cmocka_unit_test(test_kinetic_energy_matches_mass_matrix),
        cmocka_unit_test(test_energy_balance_along_motion),
        cmocka_unit_test(test_regressor_identity),
        cmocka_unit_test(test_external_wrench_is_jacobian_transpose),
        cmocka_unit_test(test_gravity_vector),
        cmocka_unit_test(test_payload_is_a_body_on_the_flange),
        cmocka_unit_test(test_two_link_closed_form),
        cmocka_unit_test(test_nonfinite_inputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
