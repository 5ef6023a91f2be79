/*
 * Inverse dynamics of N states, 4 at a time (irb140/model/batch.h): the lane form of
 * irb140_rnea() (rnea.c) with the model's gravity, friction and armature, in the joint frames
 * B_i of model.h. Forward pass
 *   ω_i = E_iᵀ ω_{i-1} + q̇_i z,   ω̇_i = E_iᵀ ω̇_{i-1} + q̈_i z + (E_iᵀ ω_{i-1}) × q̇_i z,
 *   a_i = E_iᵀ (a_{i-1} + ω̇_{i-1} × r_i + ω_{i-1} × (ω_{i-1} × r_i)),   a_0 = −g;
 * body wrenches f_i = m a_i + ω̇_i × h + ω_i × (ω_i × h), n_i = I ω̇_i + ω_i × (I ω_i) + h × a_i;
 * backward pass f_{i-1} += E_i f_i, n_{i-1} += E_i n_i + r_i × E_i f_i, τ_i = n_i·z
 * + armature_i q̈_i + viscous_i q̇_i + coulomb_i sign(q̇_i).
 */
#include "dynamics/dynamics_lanes.h"

/* State k by the single form (the batch's SINGLE path, and its irregular states). */
static int rnea_one(const irb140_model *m, size_t k, const double *q, const double *qd,
                    const double *qdd, double *tau)
{
    irb140_data data;
    const size_t o = k * (size_t)m->dof;
    return irb140_rnea(m, &data, q + o, qd + o, qdd + o, tau + o);
}

#if IRB140_HAVE_LANES
/* The block's per-link quantities, in the workspace's scratch. */
typedef struct rnea_lanes {
    lanes_rot E[IRB140_MAX_DOF];
    lanes q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF], qdd[IRB140_MAX_DOF], tau[IRB140_MAX_DOF];
    lanes w[IRB140_MAX_DOF][3], dw[IRB140_MAX_DOF][3], a[IRB140_MAX_DOF][3];
    lanes f[IRB140_MAX_DOF][3], n[IRB140_MAX_DOF][3];
} rnea_lanes;
typedef char rnea_lanes_fits[sizeof(rnea_lanes) <= sizeof(((irb140_batch_data *)0)->scratch) ? 1 : -1];

/* Pass 1, base to tip: ω, ω̇ and the origin accelerations (irb140_internal_forward_pass). */
IRB140_INLINE void rnea_forward_pass(const irb140_model *m, rnea_lanes *b)
{
    const irb140_model_derived *d = &m->derived;
    const lanes zero = lanes_of(0.0);
    lanes wp[3] = {zero, zero, zero}, dwp[3] = {zero, zero, zero}, ap[3];
    for (int k = 0; k < 3; ++k) ap[k] = lanes_of(-m->gravity[k]);
    for (int i = 0; i < m->dof; ++i) {
        const lanes r[3] = {lanes_of(d->parent_a[i]), zero, lanes_of(d->parent_d[i])};
        lanes t[3], u[3], acc[3];
        lanes_cross(dwp, r, t);
        lanes_cross(wp, r, u);
        lanes_cross(wp, u, acc);
        for (int k = 0; k < 3; ++k) acc[k] += ap[k] + t[k];
        lanes_rot_tmul(&b->E[i], acc, b->a[i]);
        lanes w_in[3], dw_in[3];
        lanes_rot_tmul(&b->E[i], wp, w_in);
        lanes_rot_tmul(&b->E[i], dwp, dw_in);
        const lanes qdi = b->qd[i], qddi = b->qdd[i];
        lanes *w = b->w[i], *dw = b->dw[i];
        w[0] = w_in[0];
        w[1] = w_in[1];
        w[2] = w_in[2] + qdi;
        dw[0] = dw_in[0] + qdi * w_in[1];
        dw[1] = dw_in[1] - qdi * w_in[0];
        dw[2] = dw_in[2] + qddi;
        for (int k = 0; k < 3; ++k) {
            wp[k] = w[k];
            dwp[k] = dw[k];
            ap[k] = b->a[i][k];
        }
    }
}

/* Net wrench of body i about B_i's origin (rnea.c's body_wrench). */
IRB140_INLINE void rnea_body_wrench(const irb140_model *m, rnea_lanes *b, int i)
{
    const double *I = m->derived.inertia[i], mass = m->derived.mass[i];
    lanes h[3], t[3], u[3], Iw[3], wwh[3];
    lanes_v3_of(m->derived.h[i], h);
    const lanes *w = b->w[i], *dw = b->dw[i], *a = b->a[i];
    lanes_cross(dw, h, t);
    lanes_cross(w, h, u);
    lanes_cross(w, u, wwh);
    for (int k = 0; k < 3; ++k) b->f[i][k] = mass * a[k] + t[k] + wwh[k];
    lanes_sym3_mul_v(I, dw, b->n[i]);
    lanes_sym3_mul_v(I, w, Iw);
    lanes_cross(w, Iw, t);
    lanes_cross(h, a, u);
    for (int k = 0; k < 3; ++k) b->n[i][k] += t[k] + u[k];
}

/* Pass 2, tip to base: wrenches to the parents, τ, then armature and friction. */
IRB140_INLINE void rnea_backward_pass(const irb140_model *m, rnea_lanes *b)
{
    const irb140_model_derived *d = &m->derived;
    const lanes zero = lanes_of(0.0);
    for (int i = m->dof - 1; i >= 0; --i) {
        b->tau[i] = b->n[i][2];
        if (i == 0) break;
        const lanes r[3] = {lanes_of(d->parent_a[i]), zero, lanes_of(d->parent_d[i])};
        lanes fp[3], np[3], rxf[3];
        lanes_rot_mul(&b->E[i], b->f[i], fp);
        lanes_rot_mul(&b->E[i], b->n[i], np);
        lanes_cross(r, fp, rxf);
        for (int k = 0; k < 3; ++k) {
            b->f[i - 1][k] += fp[k];
            b->n[i - 1][k] += np[k] + rxf[k];
        }
    }
    for (int i = 0; i < m->dof; ++i) {
        const irb140_link *l = &m->link[i];
        const lanes qd = b->qd[i];
        const lanes sign = lanes_select(qd > zero, lanes_of(1.0),
                                        lanes_select(qd < zero, lanes_of(-1.0), zero));
        b->tau[i] += l->armature * b->qdd[i];
        b->tau[i] += l->viscous * qd + l->coulomb * sign;
    }
}

IRB140_INLINE int rnea_blocks(const irb140_model *m, rnea_lanes *b, size_t n, const double *q,
                              const double *qd, const double *qdd, double *tau, int *status)
{
    const int dof = m->dof;
    const double *const in[3] = {q, qd, qdd};
    lanes *const dst[3] = {b->q, b->qd, b->qdd};
    int rc = IRB140_OK;
    for (size_t first = 0; first < n; first += IRB140_LANES) {
        const int regular = irb140_internal_batch_load(m, in, 3, first, n, dst);
        lanes_joint_rotations(m, b->q, b->E);
        rnea_forward_pass(m, b);
        for (int i = 0; i < dof; ++i) rnea_body_wrench(m, b, i);
        rnea_backward_pass(m, b);
        lanes_store(b->tau, first, n, dof, dof, regular, tau);
        for (int l = 0; l < IRB140_LANES && first + l < n; ++l)
            irb140_internal_batch_status(
                status, first + l,
                regular >> l & 1 ? IRB140_OK : rnea_one(m, first + l, q, qd, qdd, tau), &rc);
    }
    return rc;
}

static int rnea_generic(const irb140_model *m, rnea_lanes *b, size_t n, const double *q,
                        const double *qd, const double *qdd, double *tau, int *status)
{
    return rnea_blocks(m, b, n, q, qd, qdd, tau, status);
}

IRB140_TARGET_AVX2 static int rnea_avx2(const irb140_model *m, rnea_lanes *b, size_t n,
                                        const double *q, const double *qd, const double *qdd,
                                        double *tau, int *status)
{
    return rnea_blocks(m, b, n, q, qd, qdd, tau, status);
}
#endif

int irb140_rnea_batch(const irb140_model *m, irb140_batch_data *work, size_t n, const double *q,
                      const double *qd, const double *qdd, double *tau, int *status)
{
    if (!m || !work || !m->finalized) return IRB140_E_INVAL;
    if (n == 0) return IRB140_OK;
    if (!q || !qd || !qdd || !tau) return IRB140_E_INVAL;
    const int kernel = irb140_internal_batch_kernel(work);
#if IRB140_HAVE_LANES
    rnea_lanes *b = (rnea_lanes *)(void *)work->scratch;
    if (kernel == IRB140_BATCH_AVX2) return rnea_avx2(m, b, n, q, qd, qdd, tau, status);
    if (kernel == IRB140_BATCH_GENERIC) return rnea_generic(m, b, n, q, qd, qdd, tau, status);
#endif
    (void)kernel;
    int rc = IRB140_OK;
    for (size_t k = 0; k < n; ++k)
        irb140_internal_batch_status(status, k, rnea_one(m, k, q, qd, qdd, tau), &rc);
    return rc;
}
