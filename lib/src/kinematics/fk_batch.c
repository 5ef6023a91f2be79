/*
 * Forward kinematics of N states, 4 at a time (irb140/model/batch.h): the lane form of
 * irb140_fk() (fk.c), the same chain T_i = T_{i-1} · Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i) and
 * tool = T_n · Tz(tool_length), each operation applied to 4 states at once.
 */
#include "kinematics/kinematics_internal.h"
#include "model/batch_internal.h"

/* State k by the single form (the batch's SINGLE path, and its irregular states). */
static int fk_one(const irb140_model *m, size_t k, const double *q, irb140_transform *tool)
{
    irb140_data data;
    return irb140_fk(m, &data, q + k * (size_t)m->dof, &tool[k]);
}

#if IRB140_HAVE_LANES
/* The tool frames of one block: T[0..8] = R, T[9..11] = p, as irb140_transform. */
IRB140_INLINE void fk_block(const irb140_model *m, const lanes *q, lanes T[12])
{
    /* every joint's sin and cos first (off the chain's path), as in fk.c */
    lanes sn[IRB140_MAX_DOF], cs[IRB140_MAX_DOF];
    for (int i = 0; i < m->dof; ++i) lanes_sincos(q[i] + m->link[i].theta_offset, &sn[i], &cs[i]);
    const double ca0 = m->derived.ca[0], sa0 = m->derived.sa[0], a0 = m->link[0].a;
    /* frame 1 from the identity, as in fk.c */
    lanes R[9] = {cs[0], ca0 * -sn[0], -sa0 * -sn[0], sn[0], ca0 * cs[0], -sa0 * cs[0], lanes_of(0.0),
                  lanes_of(sa0), lanes_of(ca0)};
    lanes p[3] = {a0 * cs[0], a0 * sn[0], lanes_of(m->link[0].d)};
    for (int i = 1; i < m->dof; ++i) {
        const irb140_link *l = &m->link[i];
        const lanes st = sn[i], ct = cs[i];
        const double ca = m->derived.ca[i], sa = m->derived.sa[i];
        /* R_{i+1} = R_i·Rz(θ)·Rx(α), row by row as in fk.c's fk_step */
        for (int r = 0; r < 3; ++r) {
            const lanes x = R[3 * r], y = R[3 * r + 1], z = R[3 * r + 2];
            const lanes yr = -st * x + ct * y;
            R[3 * r] = ct * x + st * y;
            R[3 * r + 1] = ca * yr + sa * z;
            R[3 * r + 2] = -sa * yr + ca * z;
            p[r] = p[r] + l->d * z + l->a * R[3 * r];
        }
    }
    for (int k = 0; k < 9; ++k) T[k] = R[k];
    for (int r = 0; r < 3; ++r) T[9 + r] = p[r] + m->tool_length * R[3 * r + 2];
}

IRB140_INLINE int fk_blocks(const irb140_model *m, size_t n, const double *q,
                            irb140_transform *tool, int *status)
{
    int rc = IRB140_OK;
    for (size_t first = 0; first < n; first += IRB140_LANES) {
        lanes ql[IRB140_MAX_DOF], T[12];
        lanes *const dst[1] = {ql};
        const int regular = irb140_internal_batch_load(m, &q, 1, first, n, dst);
        fk_block(m, ql, T);
        lanes_store(T, first, n, 12, 12, regular, tool[0].R);
        for (int l = 0; l < IRB140_LANES && first + l < n; ++l)
            irb140_internal_batch_status(status, first + l,
                                         regular >> l & 1 ? IRB140_OK : fk_one(m, first + l, q, tool), &rc);
    }
    return rc;
}

static int fk_generic(const irb140_model *m, size_t n, const double *q, irb140_transform *tool,
                      int *status)
{
    return fk_blocks(m, n, q, tool, status);
}

IRB140_TARGET_AVX2 static int fk_avx2(const irb140_model *m, size_t n, const double *q,
                                      irb140_transform *tool, int *status)
{
    return fk_blocks(m, n, q, tool, status);
}
#endif

int irb140_fk_batch(const irb140_model *m, irb140_batch_data *work, size_t n, const double *q,
                    irb140_transform *tool, int *status)
{
    if (!m || !work || !m->finalized) return IRB140_E_INVAL;
    if (n == 0) return IRB140_OK;
    if (!q || !tool) return IRB140_E_INVAL;
    const int kernel = irb140_internal_batch_kernel(work);
#if IRB140_HAVE_LANES
    if (kernel == IRB140_BATCH_AVX2) return fk_avx2(m, n, q, tool, status);
    if (kernel == IRB140_BATCH_GENERIC) return fk_generic(m, n, q, tool, status);
#endif
    (void)kernel;
    int rc = IRB140_OK;
    for (size_t k = 0; k < n; ++k) irb140_internal_batch_status(status, k, fk_one(m, k, q, tool), &rc);
    return rc;
}
