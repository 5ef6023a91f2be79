/*
 * Forward dynamics of N states, 4 at a time (irb140/model/batch.h): the lane form of
 * irb140_aba() (aba.c), Featherstone's articulated-body algorithm in the joint frames B_i,
 * with the same three passes and the same block form of the articulated inertias
 * I^A = [[A, B], [Bᵀ, C]] (aba.c's file comment gives the equations):
 *   1. base to tip: v_i = X_i v_{i-1} + S q̇_i, c_i = v_i × S q̇_i, I^A_i = I_i, p^A_i = v_i ×* I_i v_i;
 *   2. tip to base: U_i = I^A_i S, D_i = Sᵀ U_i + armature_i, u_i = τ_i − F_i(q̇) − Sᵀ p^A_i,
 *      I^A_{i-1} += Xᵀ (I^A − U Uᵀ/D) X, p^A_{i-1} += Xᵀ (p^A + I^a c + U u/D);
 *   3. base to tip from a_0 = [0; −g]: a'_i = X_i a_{i-1} + c_i, q̈_i = (u_i − U_iᵀ a'_i)/D_i.
 * A state with some D_i <= 0 gets IRB140_E_NOT_POSDEF, as from irb140_aba().
 */
#include "dynamics/dynamics_lanes.h"

/* State k by the single form (the batch's SINGLE path, and its irregular states). */
static int aba_one(const irb140_model *m, size_t k, const double *q, const double *qd,
                   const double *tau, double *qdd)
{
    irb140_data data;
    const size_t o = k * (size_t)m->dof;
    return irb140_aba(m, &data, q + o, qd + o, tau + o, qdd + o);
}

#if IRB140_HAVE_LANES
typedef struct aba_lanes {
    lanes_rot E[IRB140_MAX_DOF];
    lanes q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF], tau[IRB140_MAX_DOF], qdd[IRB140_MAX_DOF];
    lanes A[IRB140_MAX_DOF][6], B[IRB140_MAX_DOF][9], C[IRB140_MAX_DOF][6];
    lanes pn[IRB140_MAX_DOF][3], pf[IRB140_MAX_DOF][3];
    lanes cw[IRB140_MAX_DOF][2], cv[IRB140_MAX_DOF][2];
    lanes U[IRB140_MAX_DOF][6], Dinv[IRB140_MAX_DOF], u[IRB140_MAX_DOF];
} aba_lanes;
typedef char aba_lanes_fits[sizeof(aba_lanes) <= sizeof(((irb140_batch_data *)0)->scratch) ? 1 : -1];

/* out = E B Eᵀ for a general row-major 3×3 B (aba.c's joint_rot_gen). */
IRB140_INLINE void lanes_rot_gen(const lanes_rot *E, const lanes B[9], lanes out[9])
{
    lanes T[9];
    for (int c = 0; c < 3; ++c) {
        const lanes col[3] = {B[c], B[3 + c], B[6 + c]};
        lanes t[3];
        lanes_rot_mul(E, col, t);
        T[c] = t[0];
        T[3 + c] = t[1];
        T[6 + c] = t[2];
    }
    for (int r = 0; r < 3; ++r) lanes_rot_mul(E, T + 3 * r, out + 3 * r);
}

/* Symmetric {xx,yy,zz,yz,xz,xy} times (x, y, 0) (aba.c's sym3_mul_xy). */
IRB140_INLINE void lanes_sym3_mul_xy(const lanes S[6], lanes x, lanes y, lanes out[3])
{
    out[0] = S[0] * x + S[5] * y;
    out[1] = S[5] * x + S[1] * y;
    out[2] = S[4] * x + S[3] * y;
}

/* Pass 1 (aba_velocity_pass): velocities, c_i, rigid-body I^A_i and bias forces p^A_i. */
IRB140_INLINE void aba_lanes_velocity_pass(const irb140_model *m, aba_lanes *b)
{
    const irb140_model_derived *d = &m->derived;
    const lanes zero = lanes_of(0.0);
    lanes w[3] = {zero, zero, zero}, v[3] = {zero, zero, zero};
    for (int i = 0; i < m->dof; ++i) {
        const double ra = d->parent_a[i], rd = d->parent_d[i];
        const lanes rxw[3] = {-rd * w[1], rd * w[0] - ra * w[2], ra * w[1]};
        const lanes vs[3] = {v[0] - rxw[0], v[1] - rxw[1], v[2] - rxw[2]};
        lanes wn[3], vn[3];
        lanes_rot_tmul(&b->E[i], w, wn);
        lanes_rot_tmul(&b->E[i], vs, vn);
        const lanes qd = b->qd[i];
        wn[2] += qd;
        for (int k = 0; k < 3; ++k) { w[k] = wn[k]; v[k] = vn[k]; }
        b->cw[i][0] = qd * w[1];
        b->cw[i][1] = -qd * w[0];
        b->cv[i][0] = qd * v[1];
        b->cv[i][1] = -qd * v[0];

        const double mass = d->mass[i], *hs = d->h[i], *I = d->inertia[i];
        for (int k = 0; k < 6; ++k) b->A[i][k] = lanes_of(I[k]);
        const double Bs[9] = {0.0, -hs[2], hs[1], hs[2], 0.0, -hs[0], -hs[1], hs[0], 0.0};
        for (int k = 0; k < 9; ++k) b->B[i][k] = lanes_of(Bs[k]);
        for (int k = 0; k < 6; ++k) b->C[i][k] = lanes_of(k < 3 ? mass : 0.0);

        lanes h[3], Iw[3], hxv[3], wxh[3], nn[3], ff[3], t1[3], t2[3];
        lanes_v3_of(hs, h);
        lanes_sym3_mul_v(I, w, Iw);
        lanes_cross(h, v, hxv);
        lanes_cross(w, h, wxh);
        for (int k = 0; k < 3; ++k) {
            nn[k] = Iw[k] + hxv[k];
            ff[k] = mass * v[k] + wxh[k];
        }
        lanes_cross(w, nn, t1);
        lanes_cross(v, ff, t2);
        for (int k = 0; k < 3; ++k) b->pn[i][k] = t1[k] + t2[k];
        lanes_cross(w, ff, b->pf[i]);
    }
}

/* p^a = p^A + I^A c + U (u − Uᵀ c)/D of link i (aba_articulated_bias). */
IRB140_INLINE void aba_lanes_bias(const aba_lanes *b, int i, lanes pan[3], lanes paf[3])
{
    const lanes *Ai = b->A[i], *Bi = b->B[i], *Ci = b->C[i], *Ui = b->U[i];
    const lanes *c1 = b->cw[i], *c2 = b->cv[i];
    lanes t[3], s[3];
    lanes_sym3_mul_xy(Ai, c1[0], c1[1], t);
    s[0] = Bi[0] * c2[0] + Bi[1] * c2[1];
    s[1] = Bi[3] * c2[0] + Bi[4] * c2[1];
    s[2] = Bi[6] * c2[0] + Bi[7] * c2[1];
    for (int k = 0; k < 3; ++k) pan[k] = b->pn[i][k] + t[k] + s[k];
    lanes_sym3_mul_xy(Ci, c2[0], c2[1], t);
    for (int k = 0; k < 3; ++k) paf[k] = b->pf[i][k] + Bi[k] * c1[0] + Bi[3 + k] * c1[1] + t[k];
    const lanes Uc = Ui[0] * c1[0] + Ui[1] * c1[1] + Ui[3] * c2[0] + Ui[4] * c2[1];
    const lanes g = (b->u[i] - Uc) * b->Dinv[i];
    for (int k = 0; k < 3; ++k) {
        pan[k] += Ui[k] * g;
        paf[k] += Ui[3 + k] * g;
    }
}

/* I^a = I^A − U Uᵀ / D of link i (aba_articulated_inertia). */
IRB140_INLINE void aba_lanes_inertia(const aba_lanes *b, int i, lanes Aa[6], lanes Ba[9], lanes Ca[6])
{
    const lanes *Ai = b->A[i], *Bi = b->B[i], *Ci = b->C[i], *Ui = b->U[i], Dinv = b->Dinv[i];
    const lanes ua0 = Ui[0] * Dinv, ua1 = Ui[1] * Dinv, ua2 = Ui[2] * Dinv;
    const lanes ul0 = Ui[3] * Dinv, ul1 = Ui[4] * Dinv, ul2 = Ui[5] * Dinv;
    Aa[0] = Ai[0] - ua0 * Ui[0]; Aa[1] = Ai[1] - ua1 * Ui[1]; Aa[2] = Ai[2] - ua2 * Ui[2];
    Aa[3] = Ai[3] - ua1 * Ui[2]; Aa[4] = Ai[4] - ua0 * Ui[2]; Aa[5] = Ai[5] - ua0 * Ui[1];
    Ba[0] = Bi[0] - ua0 * Ui[3]; Ba[1] = Bi[1] - ua0 * Ui[4]; Ba[2] = Bi[2] - ua0 * Ui[5];
    Ba[3] = Bi[3] - ua1 * Ui[3]; Ba[4] = Bi[4] - ua1 * Ui[4]; Ba[5] = Bi[5] - ua1 * Ui[5];
    Ba[6] = Bi[6] - ua2 * Ui[3]; Ba[7] = Bi[7] - ua2 * Ui[4]; Ba[8] = Bi[8] - ua2 * Ui[5];
    Ca[0] = Ci[0] - ul0 * Ui[3]; Ca[1] = Ci[1] - ul1 * Ui[4]; Ca[2] = Ci[2] - ul2 * Ui[5];
    Ca[3] = Ci[3] - ul1 * Ui[5]; Ca[4] = Ci[4] - ul0 * Ui[5]; Ca[5] = Ci[5] - ul0 * Ui[4];
}

/* I^A_{i-1} += Xᵀ I^a_i X, p^A_{i-1} += Xᵀ p^a_i (aba_carry_to_parent: rotate, then shift by r). */
IRB140_INLINE void aba_lanes_carry(const irb140_model *m, aba_lanes *b, int i, const lanes Aa[6],
                                   const lanes Ba[9], const lanes Ca[6], const lanes pan[3],
                                   const lanes paf[3])
{
    const lanes_rot *E = &b->E[i];
    lanes Ar[6], Br[9], Cr[6], Bn[9];
    lanes_rot_sym(E, Aa, Ar);
    lanes_rot_gen(E, Ba, Br);
    lanes_rot_sym(E, Ca, Cr);
    const double ra = m->derived.parent_a[i], rd = m->derived.parent_d[i];
    const lanes cxx = Cr[0], cyy = Cr[1], czz = Cr[2], cyz = Cr[3], cxz = Cr[4], cxy = Cr[5];
    Bn[0] = Br[0] - rd * cxy;  Bn[1] = Br[1] - rd * cyy;  Bn[2] = Br[2] - rd * cyz;
    Bn[3] = Br[3] + rd * cxx - ra * cxz;
    Bn[4] = Br[4] + rd * cxy - ra * cyz;
    Bn[5] = Br[5] + rd * cxz - ra * czz;
    Bn[6] = Br[6] + ra * cxy;  Bn[7] = Br[7] + ra * cyy;  Bn[8] = Br[8] + ra * cyz;
    lanes *Ap = b->A[i - 1], *Bp = b->B[i - 1], *Cp = b->C[i - 1];
    Ap[0] += Ar[0] - rd * Br[1] - rd * Bn[1];
    Ap[1] += Ar[1] + rd * Br[3] - ra * Br[5] + rd * Bn[3] - ra * Bn[5];
    Ap[2] += Ar[2] + ra * Br[7] + ra * Bn[7];
    Ap[3] += Ar[3] + rd * Br[6] - ra * Br[8] + ra * Bn[4];
    Ap[4] += Ar[4] - rd * Br[7] + ra * Bn[1];
    Ap[5] += Ar[5] - rd * Br[4] + rd * Bn[0] - ra * Bn[2];
    for (int k = 0; k < 9; ++k) Bp[k] += Bn[k];
    for (int k = 0; k < 6; ++k) Cp[k] += Cr[k];
    lanes fp[3], np[3];
    lanes_rot_mul(E, paf, fp);
    lanes_rot_mul(E, pan, np);
    b->pn[i - 1][0] += np[0] - rd * fp[1];
    b->pn[i - 1][1] += np[1] + rd * fp[0] - ra * fp[2];
    b->pn[i - 1][2] += np[2] + ra * fp[1];
    for (int k = 0; k < 3; ++k) b->pf[i - 1][k] += fp[k];
}

/* Pass 2 (aba_inertia_pass); returns the mask of the lanes with some D_i <= 0. */
IRB140_INLINE lanes_i aba_lanes_inertia_pass(const irb140_model *m, aba_lanes *b)
{
    const lanes zero = lanes_of(0.0);
    lanes_i bad = {0, 0, 0, 0};
    for (int i = m->dof - 1; i >= 0; --i) {
        const irb140_link *l = &m->link[i];
        const lanes *Ai = b->A[i], *Bi = b->B[i];
        lanes *Ui = b->U[i];
        Ui[0] = Ai[4]; Ui[1] = Ai[3]; Ui[2] = Ai[2];
        Ui[3] = Bi[6]; Ui[4] = Bi[7]; Ui[5] = Bi[8];
        const lanes D = Ui[2] + l->armature;
        bad |= ~(D > zero);
        const lanes qd = b->qd[i];
        const lanes sign = lanes_select(qd > zero, lanes_of(1.0),
                                        lanes_select(qd < zero, lanes_of(-1.0), zero));
        const lanes friction = l->viscous * qd + l->coulomb * sign;
        b->u[i] = b->tau[i] - friction - b->pn[i][2];
        b->Dinv[i] = 1.0 / D;
        if (i == 0) break;
        lanes pan[3], paf[3], Aa[6], Ba[9], Ca[6];
        aba_lanes_bias(b, i, pan, paf);
        aba_lanes_inertia(b, i, Aa, Ba, Ca);
        aba_lanes_carry(m, b, i, Aa, Ba, Ca, pan, paf);
    }
    return bad;
}

/* Pass 3 (aba_acceleration_pass): q̈. */
IRB140_INLINE void aba_lanes_acceleration_pass(const irb140_model *m, aba_lanes *b)
{
    const irb140_model_derived *d = &m->derived;
    const lanes zero = lanes_of(0.0);
    lanes aw[3] = {zero, zero, zero}, al[3];
    for (int k = 0; k < 3; ++k) al[k] = lanes_of(-m->gravity[k]);
    for (int i = 0; i < m->dof; ++i) {
        const double ra = d->parent_a[i], rd = d->parent_d[i];
        const lanes rxw[3] = {-rd * aw[1], rd * aw[0] - ra * aw[2], ra * aw[1]};
        const lanes ls[3] = {al[0] - rxw[0], al[1] - rxw[1], al[2] - rxw[2]};
        lanes wn[3], ln[3];
        lanes_rot_tmul(&b->E[i], aw, wn);
        lanes_rot_tmul(&b->E[i], ls, ln);
        wn[0] += b->cw[i][0]; wn[1] += b->cw[i][1];
        ln[0] += b->cv[i][0]; ln[1] += b->cv[i][1];
        const lanes *Ui = b->U[i];
        const lanes Ua = Ui[0] * wn[0] + Ui[1] * wn[1] + Ui[2] * wn[2] +
                         Ui[3] * ln[0] + Ui[4] * ln[1] + Ui[5] * ln[2];
        b->qdd[i] = (b->u[i] - Ua) * b->Dinv[i];
        wn[2] += b->qdd[i];
        for (int k = 0; k < 3; ++k) { aw[k] = wn[k]; al[k] = ln[k]; }
    }
}

IRB140_INLINE int aba_blocks(const irb140_model *m, aba_lanes *b, size_t n, const double *q,
                             const double *qd, const double *tau, double *qdd, int *status)
{
    const int dof = m->dof;
    const double *const in[3] = {q, qd, tau};
    lanes *const dst[3] = {b->q, b->qd, b->tau};
    int rc = IRB140_OK;
    for (size_t first = 0; first < n; first += IRB140_LANES) {
        const int regular = irb140_internal_batch_load(m, in, 3, first, n, dst);
        lanes_joint_rotations(m, b->q, b->E);
        aba_lanes_velocity_pass(m, b);
        const lanes_i bad = aba_lanes_inertia_pass(m, b);
        aba_lanes_acceleration_pass(m, b);
        int stored = regular;
        for (int l = 0; l < IRB140_LANES; ++l)
            if (bad[l]) stored &= ~(1 << l); /* some D_i <= 0 */
        lanes_store(b->qdd, first, n, dof, dof, stored, qdd);
        for (int l = 0; l < IRB140_LANES && first + l < n; ++l) {
            const size_t k = first + l;
            const int code = stored >> l & 1 ? IRB140_OK
                             : regular >> l & 1 ? IRB140_E_NOT_POSDEF
                                                : aba_one(m, k, q, qd, tau, qdd);
            irb140_internal_batch_status(status, k, code, &rc);
        }
    }
    return rc;
}

static int aba_generic(const irb140_model *m, aba_lanes *b, size_t n, const double *q,
                       const double *qd, const double *tau, double *qdd, int *status)
{
    return aba_blocks(m, b, n, q, qd, tau, qdd, status);
}

IRB140_TARGET_AVX2 static int aba_avx2(const irb140_model *m, aba_lanes *b, size_t n,
                                       const double *q, const double *qd, const double *tau,
                                       double *qdd, int *status)
{
    return aba_blocks(m, b, n, q, qd, tau, qdd, status);
}
#endif

int irb140_aba_batch(const irb140_model *m, irb140_batch_data *work, size_t n, const double *q,
                     const double *qd, const double *tau, double *qdd, int *status)
{
    if (!m || !work || !m->finalized) return IRB140_E_INVAL;
    if (n == 0) return IRB140_OK;
    if (!q || !qd || !tau || !qdd) return IRB140_E_INVAL;
    const int kernel = irb140_internal_batch_kernel(work);
#if IRB140_HAVE_LANES
    aba_lanes *b = (aba_lanes *)(void *)work->scratch;
    if (kernel == IRB140_BATCH_AVX2) return aba_avx2(m, b, n, q, qd, tau, qdd, status);
    if (kernel == IRB140_BATCH_GENERIC) return aba_generic(m, b, n, q, qd, tau, qdd, status);
#endif
    (void)kernel;
    int rc = IRB140_OK;
    for (size_t k = 0; k < n; ++k)
        irb140_internal_batch_status(status, k, aba_one(m, k, q, qd, tau, qdd), &rc);
    return rc;
}
