/*
 * Recursive Newton–Euler inverse dynamics, in the joint frames B_i of model.h.
 *
 * Forward pass (vectors in B_i, joint axis z, r_i = (a_{i-1}, 0, d_{i-1}) the origin of B_i in B_{i-1}):
 *   ω_i  = E_iᵀ ω_{i-1} + q̇_i z
 *   ω̇_i  = E_iᵀ ω̇_{i-1} + q̈_i z + (E_iᵀ ω_{i-1}) × q̇_i z
 *   a_i  = E_iᵀ (a_{i-1} + ω̇_{i-1} × r_i + ω_{i-1} × (ω_{i-1} × r_i)),   a_0 = −g
 * Body wrench about B_i's origin (h = m c, I about the origin):
 *   f_i = m a_i + ω̇_i × h + ω_i × (ω_i × h),   n_i = I ω̇_i + ω_i × (I ω_i) + h × a_i
 * Backward pass: f_{i-1} += E_i f_i,  n_{i-1} += E_i n_i + r_i × E_i f_i,  τ_i = n_i·z.
 */
#include "dynamics/dynamics_internal.h"

void irb140_internal_joint_rotations(const irb140_model *m, irb140_data *data, const double *q)
{
    const irb140_model_derived *d = &m->derived;
    const int n = m->dof;
    /* two joints per irb140_sincos2 (one SSE2 instruction for both angles) */
    for (int i = 0; i < n; i += 2) {
        const irb140_pair th = {q[i] + m->link[i].theta_offset,
                                i + 1 < n ? q[i + 1] + m->link[i + 1].theta_offset : 0.0};
        irb140_pair st, ct;
        irb140_sincos2(th, &st, &ct);
        joint_rotation(d->parent_ca[i], d->parent_sa[i], ct[0], st[0], data->E[i]);
        if (i + 1 < n) joint_rotation(d->parent_ca[i + 1], d->parent_sa[i + 1], ct[1], st[1], data->E[i + 1]);
    }
}

void irb140_internal_forward_pass(const irb140_model *m, irb140_data *data, const double *qd,
                                  const double *qdd, const double a0[3])
{
    const irb140_model_derived *d = &m->derived;
    double wp[3] = {0, 0, 0}, dwp[3] = {0, 0, 0}, ap[3];
    v3_copy(a0, ap);
    for (int i = 0; i < m->dof; ++i) {
        const double *E = data->E[i];
        const double r[3] = {d->parent_a[i], 0.0, d->parent_d[i]};
        double t[3], u[3], acc[3];
        /* parent origin acceleration carried to this origin, still in parent axes */
        v3_cross(dwp, r, t);
        v3_cross(wp, r, u);
        v3_cross(wp, u, acc);
        for (int k = 0; k < 3; ++k) acc[k] += ap[k] + t[k];
        joint_rot_tmul(E, acc, data->a[i]);

        double w_in[3], dw_in[3];
        joint_rot_tmul(E, wp, w_in);
        joint_rot_tmul(E, dwp, dw_in);
        const double qdi = qd ? qd[i] : 0.0;
        const double qddi = qdd ? qdd[i] : 0.0;
        double *w = data->w[i], *dw = data->dw[i];
        w[0] = w_in[0];
        w[1] = w_in[1];
        w[2] = w_in[2] + qdi;
        /* (E_iᵀ ω_{i-1}) × (q̇ z) = q̇ (w_y, −w_x, 0) */
        dw[0] = dw_in[0] + qdi * w_in[1];
        dw[1] = dw_in[1] - qdi * w_in[0];
        dw[2] = dw_in[2] + qddi;
        v3_copy(w, wp);
        v3_copy(dw, dwp);
        v3_copy(data->a[i], ap);
    }
}

/* Net wrench of body i about B_i's origin from its motion. */
static void body_wrench(const irb140_model *m, irb140_data *data, int i)
{
    const double *h = m->derived.h[i], *I = m->derived.inertia[i];
    const double mass = m->derived.mass[i];
    const double *w = data->w[i], *dw = data->dw[i], *a = data->a[i];
    double t[3], u[3], Iw[3];
    v3_cross(dw, h, t);
    v3_cross(w, h, u);
    double wwh[3];
    v3_cross(w, u, wwh);
    for (int k = 0; k < 3; ++k) data->f[i][k] = mass * a[k] + t[k] + wwh[k];
    sym3_mul_v(I, dw, data->n[i]);
    sym3_mul_v(I, w, Iw);
    v3_cross(w, Iw, t);
    v3_cross(h, a, u);
    for (int k = 0; k < 3; ++k) data->n[i][k] += t[k] + u[k];
}

/* Subtract an external wrench [f; m] (in {S_0}, at the TCP) from the last body's wrench. */
static void apply_tool_wrench(const irb140_model *m, irb140_data *data, const double wrench[6])
{
    const int n = m->dof;
    /* Orientation of B_n in {S_0}: E_1 ··· E_n. */
    double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int i = 0; i < n; ++i) m3_mul(R, data->E[i], R);
    double f[3], mo[3];
    m3t_mul_v(R, wrench, f);
    m3t_mul_v(R, wrench + 3, mo);
    /* TCP in B_n: {S_n}'s origin (a_n, 0, d_n) plus tool_length along z_n = (0, −sα_n, cα_n). */
    const double L = m->tool_length;
    const double p[3] = {m->link[n - 1].a, -m->derived.sa[n - 1] * L,
                         m->link[n - 1].d + m->derived.ca[n - 1] * L};
    double pxf[3];
    v3_cross(p, f, pxf);
    for (int k = 0; k < 3; ++k) {
        data->f[n - 1][k] -= f[k];
        data->n[n - 1][k] -= mo[k] + pxf[k];
    }
}

int irb140_rnea_ext(const irb140_model *m, irb140_data *data, const double *q, const double *qd,
                    const double *qdd, const irb140_rnea_options *opt, double *tau)
{
    IRB140_CHECK_MODEL(m, data);
    if (!q || !qd || !qdd || !tau) return IRB140_E_INVAL;
    const int n = m->dof;
    if (!all_finite(q, n) || !all_finite(qd, n) || !all_finite(qdd, n)) return IRB140_E_NONFINITE;
    const double *g = m->gravity;
    const double zero[3] = {0, 0, 0};
    if (opt) {
        if (opt->gravity) {
            if (!all_finite(opt->gravity, 3)) return IRB140_E_NONFINITE;
            g = opt->gravity;
        }
        if (opt->no_gravity) g = zero;
        if (opt->wrench && !all_finite(opt->wrench, 6)) return IRB140_E_NONFINITE;
    }
    const double a0[3] = {-g[0], -g[1], -g[2]};
    irb140_internal_joint_rotations(m, data, q);
    irb140_internal_rnea(m, data, qd, qdd, a0, opt ? opt->wrench : 0, !(opt && opt->no_friction),
                         !(opt && opt->no_armature), tau);
    return IRB140_OK;
}

void irb140_internal_rnea(const irb140_model *m, irb140_data *data, const double *qd,
                          const double *qdd, const double a0[3], const double *wrench,
                          int friction, int armature, double *tau)
{
    const int n = m->dof;
    irb140_internal_forward_pass(m, data, qd, qdd, a0);
    for (int i = 0; i < n; ++i) body_wrench(m, data, i);
    if (wrench) apply_tool_wrench(m, data, wrench);

    const irb140_model_derived *d = &m->derived;
    for (int i = n - 1; i >= 0; --i) {
        tau[i] = data->n[i][2];
        if (i > 0) {
            const double r[3] = {d->parent_a[i], 0.0, d->parent_d[i]};
            double fp[3], np[3], rxf[3];
            joint_rot_mul(data->E[i], data->f[i], fp);
            joint_rot_mul(data->E[i], data->n[i], np);
            v3_cross(r, fp, rxf);
            for (int k = 0; k < 3; ++k) {
                data->f[i - 1][k] += fp[k];
                data->n[i - 1][k] += np[k] + rxf[k];
            }
        }
    }
    for (int i = 0; i < n; ++i) {
        const irb140_link *l = &m->link[i];
        if (armature) tau[i] += l->armature * qdd[i];
        if (friction) tau[i] += l->viscous * qd[i] + l->coulomb * ((qd[i] > 0.0) - (qd[i] < 0.0));
    }
}

int irb140_rnea(const irb140_model *m, irb140_data *data, const double *q, const double *qd,
                const double *qdd, double *tau)
{
    return irb140_rnea_ext(m, data, q, qd, qdd, 0, tau);
}

int irb140_coriolis(const irb140_model *m, irb140_data *data, const double *q, const double *qd,
                    double *c)
{
    static const double zeros[IRB140_MAX_DOF] = {0};
    const irb140_rnea_options opt = {0, 0, 1, 1, 1};
    return irb140_rnea_ext(m, data, q, qd, zeros, &opt, c);
}

int irb140_friction_sign(const irb140_model *m, const double *qd, double *f)
{
    if (!m || !qd || !f || !m->finalized) return IRB140_E_INVAL;
    if (!all_finite(qd, m->dof)) return IRB140_E_NONFINITE;
    for (int i = 0; i < m->dof; ++i)
        f[i] = m->link[i].viscous * qd[i] + m->link[i].coulomb * ((qd[i] > 0.0) - (qd[i] < 0.0));
    return IRB140_OK;
}
