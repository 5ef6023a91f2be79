/*
 * Forward kinematics: T_i = T_{i-1} · A_i with A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i),
 * θ_i = q_i + theta_offset_i; tool = T_n · Tz(tool_length).
 *
 * The step R_i = R_{i-1}·Rz(θ)·Rx(α) acts on each row (x, y, z) of R_{i-1}: the columns
 * become x' = c x + s y, y' = c_α(−s x + c y) + s_α z, z' = −s_α(−s x + c y) + c_α z, and
 * the origin p_i = p_{i-1} + d z + a x': 14 flops a row, 42 a joint. From the identity,
 * frame 1 is R_1 = Rz(θ_1)·Rx(α_1) and p_1 = (a c, a s, d) directly (the same numbers, zero
 * signs aside). The chain stays in locals (registers); each frame is only stored.
 * fk_batch.c has the same operations for 4 states at once.
 */
#include "kinematics/kinematics_internal.h"

/*
 * The chain R, p in registers: rows 0 and 1 of R side by side in pairs (x = (R00, R10),
 * y = (R01, R11), z = (R02, R12), p01 = (p0, p1)), one SSE2 operation for both rows, and
 * row 2 alone; each row gets exactly the operations of the step above.
 */
#if !defined(__GNUC__) && !defined(__clang__)
#error "fk.c needs GCC's or Clang's vector extensions (any target: they fall back to scalar code)"
#endif
typedef irb140_pair fk_pair;
typedef struct fk_chain {
    fk_pair x, y, z, p01;
    double x2, y2, z2, p2;
} fk_chain;

/* R ← R·Rz(θ)·Rx(α), p ← p + d z + a x'. */
static inline void fk_step(fk_chain *c, double st, double ct, double ca, double sa, double d,
                           double a)
{
    const fk_pair yr = -st * c->x + ct * c->y;
    const fk_pair xn = ct * c->x + st * c->y;
    c->p01 = c->p01 + d * c->z + a * xn;
    c->y = ca * yr + sa * c->z;
    c->z = -sa * yr + ca * c->z;
    c->x = xn;
    const double yr2 = -st * c->x2 + ct * c->y2;
    const double xn2 = ct * c->x2 + st * c->y2;
    c->p2 = c->p2 + d * c->z2 + a * xn2;
    c->y2 = ca * yr2 + sa * c->z2;
    c->z2 = -sa * yr2 + ca * c->z2;
    c->x2 = xn2;
}

static inline void fk_store(const fk_chain *c, irb140_transform *F)
{
    F->R[0] = c->x[0]; F->R[1] = c->y[0]; F->R[2] = c->z[0];
    F->R[3] = c->x[1]; F->R[4] = c->y[1]; F->R[5] = c->z[1];
    F->R[6] = c->x2;   F->R[7] = c->y2;   F->R[8] = c->z2;
    F->p[0] = c->p01[0]; F->p[1] = c->p01[1]; F->p[2] = c->p2;
}

int irb140_fk(const irb140_model *m, irb140_data *data, const double *q, irb140_transform *tool)
{
    IRB140_CHECK_MODEL(m, data);
    if (!q) return IRB140_E_INVAL;
    const int n = m->dof;
    if (!all_finite(q, n)) return IRB140_E_NONFINITE;

    irb140_transform *F = data->frame;
    static const irb140_transform identity = {{1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}};
    F[0] = identity;
    /* every joint's sin and cos first, two joints per irb140_sincos2 (off the chain's path) */
    double st[IRB140_MAX_DOF + 1], ct[IRB140_MAX_DOF + 1];
    for (int i = 0; i < n; i += 2) {
        const irb140_pair th = {q[i] + m->link[i].theta_offset,
                                i + 1 < n ? q[i + 1] + m->link[i + 1].theta_offset : 0.0};
        irb140_pair s2, c2;
        irb140_sincos2(th, &s2, &c2);
        st[i] = s2[0]; st[i + 1] = s2[1];
        ct[i] = c2[0]; ct[i + 1] = c2[1];
    }
    /* frame 1 from the identity: R_1 = Rz(θ_1)·Rx(α_1), p_1 = (a c, a s, d) */
    const double ca = m->derived.ca[0], sa = m->derived.sa[0], a = m->link[0].a;
    fk_chain c = {{ct[0], st[0]}, {ca * -st[0], ca * ct[0]}, {-sa * -st[0], -sa * ct[0]},
                  {a * ct[0], a * st[0]}, 0.0, sa, ca, m->link[0].d};
    fk_store(&c, &F[1]);
    for (int i = 1; i < n; ++i) {
        const irb140_link *l = &m->link[i];
        fk_step(&c, st[i], ct[i], m->derived.ca[i], m->derived.sa[i], l->d, l->a);
        fk_store(&c, &F[i + 1]);
    }
    const double L = m->tool_length;
    data->tool = F[n];
    data->tool.p[0] = c.p01[0] + L * c.z[0];
    data->tool.p[1] = c.p01[1] + L * c.z[1];
    data->tool.p[2] = c.p2 + L * c.z2;
    if (tool) *tool = data->tool;
    return IRB140_OK;
}

const irb140_transform *irb140_flange(const irb140_model *m, const irb140_data *data)
{
    return (m && data) ? &data->frame[m->dof] : 0;
}

int irb140_fk_pose(const irb140_model *m, irb140_data *data, const double *q, double pose[7])
{
    if (!pose) return IRB140_E_INVAL;
    int rc = irb140_fk(m, data, q, 0);
    if (rc) return rc;
    irb140_pose_from_transform(&data->tool, pose);
    return IRB140_OK;
}

void irb140_transform_mul(const irb140_transform *A, const irb140_transform *B, irb140_transform *T)
{
    irb140_transform out;
    m3_mul(A->R, B->R, out.R);
    m3_mul_v(A->R, B->p, out.p);
    for (int k = 0; k < 3; ++k) out.p[k] += A->p[k];
    *T = out;
}
