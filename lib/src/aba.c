/*
 * Forward dynamics by Featherstone's articulated-body algorithm, in the joint frames B_i.
 * Spatial vectors are [angular; linear] about B_i's origin; joint i's motion subspace is
 * S = [z; 0]. X_i = ^iX_{i-1} = [Eᵀ 0; −Eᵀ[r]× Eᵀ] carries motion from B_{i-1} to B_i.
 * Gravity enters as the base acceleration a_0 = [0; −g]. Armature adds to D_i = Sᵀ I^A S,
 * friction is moved to the input: u_i = τ_i − F_i(q̇) − Sᵀ p^A_i.
 */
#include <string.h>
#include "internal.h"

typedef double mat6[36];

/* y = X x for the motion transform of (E, r) */
static void motion_to_child(const double E[9], const double r[3], const double x[6], double y[6])
{
    double t[3], u[3];
    m3t_mul_v(E, x, y);               /* ω' = Eᵀ ω */
    v3_cross(r, x, t);                /* r × ω */
    for (int k = 0; k < 3; ++k) u[k] = x[3 + k] - t[k];
    m3t_mul_v(E, u, y + 3);           /* v' = Eᵀ (v − r × ω) */
}

/* y = Xᵀ f : force in the child's frame to the parent's: n' = E n + r × E f, f' = E f */
static void force_to_parent(const double E[9], const double r[3], const double f[6], double y[6])
{
    double fp[3], np[3], t[3];
    m3_mul_v(E, f + 3, fp);
    m3_mul_v(E, f, np);
    v3_cross(r, fp, t);
    for (int k = 0; k < 3; ++k) {
        y[k] = np[k] + t[k];
        y[3 + k] = fp[k];
    }
}

/* motion cross product v ×m m */
static void crm(const double v[6], const double x[6], double y[6])
{
    double a[3], b[3];
    v3_cross(v, x, y);
    v3_cross(v, x + 3, a);
    v3_cross(v + 3, x, b);
    for (int k = 0; k < 3; ++k) y[3 + k] = a[k] + b[k];
}

/* force cross product v ×* f */
static void crf(const double v[6], const double f[6], double y[6])
{
    double a[3], b[3];
    v3_cross(v, f, a);
    v3_cross(v + 3, f + 3, b);
    for (int k = 0; k < 3; ++k) y[k] = a[k] + b[k];
    v3_cross(v, f + 3, y + 3);
}

static void mat6_mul_v(const double *A, const double x[6], double y[6])
{
    for (int r = 0; r < 6; ++r) {
        double s = 0.0;
        for (int c = 0; c < 6; ++c) s += A[6 * r + c] * x[c];
        y[r] = s;
    }
}

/* Spatial inertia [I, [h]×; [h]×ᵀ, m1] from (m, h, I about the origin). */
static void spatial_inertia(double mass, const double h[3], const double I6[6], double *S)
{
    double I[9];
    irb140_inertia_to_matrix(I6, I);
    memset(S, 0, sizeof(mat6));
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) S[6 * r + c] = I[3 * r + c];
    const double hx[9] = {0, -h[2], h[1], h[2], 0, -h[0], -h[1], h[0], 0};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            S[6 * r + 3 + c] = hx[3 * r + c];
            S[6 * (3 + r) + c] = hx[3 * c + r];
        }
    for (int k = 0; k < 3; ++k) S[6 * (3 + k) + 3 + k] = mass;
}

/* P += Xᵀ A X for the transform (E, r): done column by column with the vector maps. */
static void add_inertia_to_parent(const double E[9], const double r[3], const double *A, double *P)
{
    /* Columns of A X: A (X e_k); then rows via Xᵀ. Build X explicitly once. */
    double X[36], AX[36];
    for (int k = 0; k < 6; ++k) {
        double e[6] = {0, 0, 0, 0, 0, 0}, col[6];
        e[k] = 1.0;
        motion_to_child(E, r, e, col);
        for (int j = 0; j < 6; ++j) X[6 * j + k] = col[j];
    }
    for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) {
            double s = 0.0;
            for (int k = 0; k < 6; ++k) s += A[6 * a + k] * X[6 * k + b];
            AX[6 * a + b] = s;
        }
    for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) {
            double s = 0.0;
            for (int k = 0; k < 6; ++k) s += X[6 * k + a] * AX[6 * k + b];
            P[6 * a + b] += s;
        }
}

int irb140_aba(const irb140_model *m, irb140_data *data, const double *q, const double *qd,
               const double *tau, double *qdd)
{
    IRB140_CHECK_MODEL(m, data);
    if (!q || !qd || !tau || !qdd) return IRB140_E_INVAL;
    const int n = m->dof;
    if (!all_finite(q, n) || !all_finite(qd, n) || !all_finite(tau, n)) return IRB140_E_NONFINITE;
    const irb140_model_derived *d = &m->derived;
    irb140_internal_joint_rotations(m, data, q);

    double v[IRB140_MAX_DOF][6], c[IRB140_MAX_DOF][6], pA[IRB140_MAX_DOF][6];
    double U[IRB140_MAX_DOF][6], D[IRB140_MAX_DOF], u[IRB140_MAX_DOF];
    mat6 IA[IRB140_MAX_DOF];

    for (int i = 0; i < n; ++i) {
        const double r[3] = {d->parent_a[i], 0.0, d->parent_d[i]};
        double vp[6] = {0, 0, 0, 0, 0, 0};
        if (i > 0) motion_to_child(data->E[i], r, v[i - 1], vp);
        const double vj[6] = {0, 0, qd[i], 0, 0, 0};
        for (int k = 0; k < 6; ++k) v[i][k] = vp[k] + vj[k];
        crm(v[i], vj, c[i]);
        spatial_inertia(d->mass[i], d->h[i], d->inertia[i], IA[i]);
        double Iv[6];
        mat6_mul_v(IA[i], v[i], Iv);
        crf(v[i], Iv, pA[i]);
    }
    for (int i = n - 1; i >= 0; --i) {
        const irb140_link *l = &m->link[i];
        for (int k = 0; k < 6; ++k) U[i][k] = IA[i][6 * k + 2];
        D[i] = U[i][2] + l->armature;
        const double friction = l->viscous * qd[i] + l->coulomb * ((qd[i] > 0.0) - (qd[i] < 0.0));
        u[i] = tau[i] - friction - pA[i][2];
        if (!(D[i] > 0.0)) return IRB140_E_NOT_POSDEF;
        if (i > 0) {
            const double r[3] = {d->parent_a[i], 0.0, d->parent_d[i]};
            mat6 Ia;
            for (int a = 0; a < 6; ++a)
                for (int b = 0; b < 6; ++b) Ia[6 * a + b] = IA[i][6 * a + b] - U[i][a] * U[i][b] / D[i];
            double pa[6], Iac[6], f[6];
            mat6_mul_v(Ia, c[i], Iac);
            for (int k = 0; k < 6; ++k) pa[k] = pA[i][k] + Iac[k] + U[i][k] * u[i] / D[i];
            add_inertia_to_parent(data->E[i], r, Ia, IA[i - 1]);
            force_to_parent(data->E[i], r, pa, f);
            for (int k = 0; k < 6; ++k) pA[i - 1][k] += f[k];
        }
    }
    double a_prev[6] = {0, 0, 0, -m->gravity[0], -m->gravity[1], -m->gravity[2]};
    for (int i = 0; i < n; ++i) {
        const double r[3] = {d->parent_a[i], 0.0, d->parent_d[i]};
        double a[6];
        motion_to_child(data->E[i], r, a_prev, a);
        for (int k = 0; k < 6; ++k) a[k] += c[i][k];
        double Ua = 0.0;
        for (int k = 0; k < 6; ++k) Ua += U[i][k] * a[k];
        qdd[i] = (u[i] - Ua) / D[i];
        a[2] += qdd[i];
        for (int k = 0; k < 6; ++k) a_prev[k] = a[k];
    }
    return IRB140_OK;
}
