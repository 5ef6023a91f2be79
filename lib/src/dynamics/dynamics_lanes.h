/*
 * dynamics layer, internal: the joint rotation helpers of dynamics_internal.h in lane form
 * (core/lanes_internal.h), for the batched RNEA, CRBA and ABA. A joint rotation
 * E = Rx(α_{i-1})·Rz(θ_i) is kept as its four numbers: cos θ, sin θ (lanes, per state) and
 * cos α, sin α (the model's); each helper has the operations of its single-form namesake in
 * the same order, so the batched forms round as the single forms do.
 */
#ifndef IRB140_DYNAMICS_LANES_H
#define IRB140_DYNAMICS_LANES_H

#include "dynamics/dynamics_internal.h"
#include "model/batch_internal.h"

#if IRB140_HAVE_LANES
typedef struct lanes_rot {
    lanes ct, st;  /* cos θ_i, sin θ_i of the 4 states */
    double ca, sa; /* cos α_{i-1}, sin α_{i-1}        */
} lanes_rot;

/* E_i of every joint for the block's q (irb140_internal_joint_rotations). */
IRB140_INLINE void lanes_joint_rotations(const irb140_model *m, const lanes *q, lanes_rot *E)
{
    for (int i = 0; i < m->dof; ++i) {
        lanes_sincos(q[i] + m->link[i].theta_offset, &E[i].st, &E[i].ct);
        E[i].ca = m->derived.parent_ca[i];
        E[i].sa = m->derived.parent_sa[i];
    }
}

/* out = E v (joint_rot_mul) */
IRB140_INLINE void lanes_rot_mul(const lanes_rot *E, const lanes v[3], lanes out[3])
{
    const lanes ct = E->ct, st = E->st;
    const double ca = E->ca, sa = E->sa;
    const lanes x = ct * v[0] - st * v[1], w = st * v[0] + ct * v[1];
    const lanes y = ca * w - sa * v[2], z = sa * w + ca * v[2];
    out[0] = x; out[1] = y; out[2] = z;
}

/* out = Eᵀ v (joint_rot_tmul) */
IRB140_INLINE void lanes_rot_tmul(const lanes_rot *E, const lanes v[3], lanes out[3])
{
    const lanes ct = E->ct, st = E->st;
    const double ca = E->ca, sa = E->sa;
    const lanes u1 = ca * v[1] + sa * v[2], u2 = -sa * v[1] + ca * v[2];
    const lanes x = ct * v[0] + st * u1, y = -st * v[0] + ct * u1;
    out[0] = x; out[1] = y; out[2] = u2;
}

/* out = E S Eᵀ, S symmetric {xx,yy,zz,yz,xz,xy} (joint_rot_sym) */
IRB140_INLINE void lanes_rot_sym(const lanes_rot *E, const lanes S[6], lanes out[6])
{
    const lanes ct = E->ct, st = E->st;
    const double ca = E->ca, sa = E->sa;
    const lanes xx = S[0], yy = S[1], zz = S[2], yz = S[3], xz = S[4], xy = S[5];
    const lanes c2 = ct * ct, s2 = st * st, cs = ct * st;
    const lanes axx = c2 * xx - 2.0 * cs * xy + s2 * yy;
    const lanes ayy = s2 * xx + 2.0 * cs * xy + c2 * yy;
    const lanes axy = cs * (xx - yy) + (c2 - s2) * xy;
    const lanes axz = ct * xz - st * yz;
    const lanes ayz = st * xz + ct * yz;
    const double a2 = ca * ca, b2 = sa * sa, ab = ca * sa;
    out[0] = axx;
    out[1] = a2 * ayy - 2.0 * ab * ayz + b2 * zz;
    out[2] = b2 * ayy + 2.0 * ab * ayz + a2 * zz;
    out[3] = ab * (ayy - zz) + (a2 - b2) * ayz;
    out[4] = sa * axy + ca * axz;
    out[5] = ca * axy - sa * axz;
}

/* The model's 3-vector as lanes. */
IRB140_INLINE void lanes_v3_of(const double v[3], lanes out[3])
{
    for (int k = 0; k < 3; ++k) out[k] = lanes_of(v[k]);
}
#endif

#endif
