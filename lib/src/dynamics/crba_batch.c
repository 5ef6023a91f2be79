/*
 * Mass matrices of N states, 4 at a time (irb140/model/batch.h): the lane form of
 * irb140_crba() (crba.c), the composite rigid body algorithm in the joint frames B_i.
 * Composite i..n about B_i's origin (m, h, I) moves to the parent as
 *   h' = E h + m r,   I' = E I Eᵀ + 2(h_E·r)1 − r h_Eᵀ − h_E rᵀ + m(|r|²1 − r rᵀ),  h_E = E h;
 * column j is the composite's momentum for q̇_j = 1, F = (I z, z × h), carried to each
 * ancestor (f' = E f, n' = E n + r × f'), M_ij = n'·z. The composite masses do not depend
 * on q: they stay scalars.
 */
#include "dynamics/dynamics_lanes.h"

/* State k by the single form (the batch's SINGLE path, and its irregular states). */
static int crba_one(const irb140_model *m, size_t k, const double *q, double *M)
{
    irb140_data data;
    const int n = m->dof;
    return irb140_crba(m, &data, q + k * (size_t)n, M + k * (size_t)(n * n));
}

#if IRB140_HAVE_LANES
typedef struct crba_lanes {
    lanes_rot E[IRB140_MAX_DOF];
    lanes q[IRB140_MAX_DOF];
    lanes h[IRB140_MAX_DOF][3], I[IRB140_MAX_DOF][6]; /* composite, {xx,yy,zz,yz,xz,xy} */
    lanes M[IRB140_MAX_DOF * IRB140_MAX_DOF];
} crba_lanes;
typedef char crba_lanes_fits[sizeof(crba_lanes) <= sizeof(((irb140_batch_data *)0)->scratch) ? 1 : -1];

/* Column j of M above the diagonal: the momentum of composite j carried up to joint 1. */
IRB140_INLINE void crba_column(const irb140_model *m, crba_lanes *b, int j)
{
    const irb140_model_derived *d = &m->derived;
    const int n = m->dof;
    const lanes *I = b->I[j], *h = b->h[j];
    lanes nn[3] = {I[4], I[3], I[2]};
    lanes ff[3] = {-h[1], h[0], lanes_of(0.0)};
    b->M[j * n + j] = nn[2] + m->link[j].armature;
    for (int i = j; i > 1; --i) {
        const double a = d->parent_a[i], dd = d->parent_d[i];
        lanes fp[3], np[3];
        lanes_rot_mul(&b->E[i], ff, fp);
        lanes_rot_mul(&b->E[i], nn, np);
        nn[0] = np[0] - dd * fp[1];
        nn[1] = np[1] + dd * fp[0] - a * fp[2];
        nn[2] = np[2] + a * fp[1];
        for (int k = 0; k < 3; ++k) ff[k] = fp[k];
        b->M[(i - 1) * n + j] = b->M[j * n + (i - 1)] = nn[2];
    }
    if (j > 0) {
        /* the last step up, to joint 1, needs only the z moment */
        const lanes_rot *E = &b->E[1];
        const lanes wf = E->st * ff[0] + E->ct * ff[1], wn = E->st * nn[0] + E->ct * nn[1];
        const lanes fy = E->ca * wf - E->sa * ff[2];
        b->M[j] = b->M[j * n] = E->sa * wn + E->ca * nn[2] + d->parent_a[1] * fy;
    }
}

/* Add composite j (mass `mass`) into its parent j − 1. */
IRB140_INLINE void crba_add_to_parent(const irb140_model *m, crba_lanes *b, int j, double mass)
{
    const double a = m->derived.parent_a[j], dd = m->derived.parent_d[j];
    lanes hE[3], IE[6];
    lanes_rot_mul(&b->E[j], b->h[j], hE);
    lanes_rot_sym(&b->E[j], b->I[j], IE);
    const lanes hr = hE[0] * a + hE[2] * dd;
    lanes *Ip = b->I[j - 1], *hp = b->h[j - 1];
    Ip[0] += IE[0] + 2.0 * hr - 2.0 * a * hE[0] + mass * dd * dd;
    Ip[1] += IE[1] + 2.0 * hr + mass * (a * a + dd * dd);
    Ip[2] += IE[2] + 2.0 * hr - 2.0 * dd * hE[2] + mass * a * a;
    Ip[3] += IE[3] - dd * hE[1];
    Ip[4] += IE[4] - a * hE[2] - dd * hE[0] - mass * a * dd;
    Ip[5] += IE[5] - a * hE[1];
    hp[0] += hE[0] + mass * a;
    hp[1] += hE[1];
    hp[2] += hE[2] + mass * dd;
}

IRB140_INLINE void crba_block(const irb140_model *m, crba_lanes *b)
{
    const irb140_model_derived *d = &m->derived;
    double mass[IRB140_MAX_DOF];
    for (int i = 0; i < m->dof; ++i) {
        mass[i] = d->mass[i];
        lanes_v3_of(d->h[i], b->h[i]);
        for (int k = 0; k < 6; ++k) b->I[i][k] = lanes_of(d->inertia[i][k]);
    }
    for (int j = m->dof - 1; j >= 0; --j) {
        crba_column(m, b, j);
        if (j == 0) break;
        crba_add_to_parent(m, b, j, mass[j]);
        mass[j - 1] += mass[j];
    }
}

IRB140_INLINE int crba_blocks(const irb140_model *m, crba_lanes *b, size_t n, const double *q,
                              double *M, int *status)
{
    const int dof = m->dof;
    lanes *const dst[1] = {b->q};
    int rc = IRB140_OK;
    for (size_t first = 0; first < n; first += IRB140_LANES) {
        const int regular = irb140_internal_batch_load(m, &q, 1, first, n, dst);
        lanes_joint_rotations(m, b->q, b->E);
        crba_block(m, b);
        lanes_store(b->M, first, n, dof * dof, dof * dof, regular, M);
        for (int l = 0; l < IRB140_LANES && first + l < n; ++l)
            irb140_internal_batch_status(status, first + l,
                                         regular >> l & 1 ? IRB140_OK : crba_one(m, first + l, q, M), &rc);
    }
    return rc;
}

static int crba_generic(const irb140_model *m, crba_lanes *b, size_t n, const double *q,
                        double *M, int *status)
{
    return crba_blocks(m, b, n, q, M, status);
}

IRB140_TARGET_AVX2 static int crba_avx2(const irb140_model *m, crba_lanes *b, size_t n,
                                        const double *q, double *M, int *status)
{
    return crba_blocks(m, b, n, q, M, status);
}
#endif

int irb140_crba_batch(const irb140_model *m, irb140_batch_data *work, size_t n, const double *q,
                      double *M, int *status)
{
    if (!m || !work || !m->finalized) return IRB140_E_INVAL;
    if (n == 0) return IRB140_OK;
    if (!q || !M) return IRB140_E_INVAL;
    const int kernel = irb140_internal_batch_kernel(work);
#if IRB140_HAVE_LANES
    crba_lanes *b = (crba_lanes *)(void *)work->scratch;
    if (kernel == IRB140_BATCH_AVX2) return crba_avx2(m, b, n, q, M, status);
    if (kernel == IRB140_BATCH_GENERIC) return crba_generic(m, b, n, q, M, status);
#endif
    (void)kernel;
    int rc = IRB140_OK;
    for (size_t k = 0; k < n; ++k) irb140_internal_batch_status(status, k, crba_one(m, k, q, M), &rc);
    return rc;
}
