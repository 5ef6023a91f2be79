/*
 * Joint-space mass matrix by the composite rigid body algorithm, in the joint frames B_i.
 *
 * Composite inertia of bodies i..n about B_i's origin: (m, h, I). Moving it to the parent,
 * whose origin is at −r from this one (r = (a_{i-1}, 0, d_{i-1}) in B_{i-1}):
 *   h' = E h + m r,   I' = E I Eᵀ + 2(h_E·r)1 − r h_Eᵀ − h_E rᵀ + m(|r|²1 − r rᵀ),  h_E = E h.
 * Column j: the momentum of the composite for a unit rate of joint j, F = (I z, z × h),
 * carried to each ancestor i (f' = E f, n' = E n + r × f'); M_ij = n'·z.
 */
#include <string.h>
#include "internal.h"

int irb140_crba(const irb140_model *m, irb140_data *data, const double *q, double *M)
{
    IRB140_CHECK_MODEL(m, data);
    if (!q || !M) return IRB140_E_INVAL;
    const int n = m->dof;
    if (!all_finite(q, n)) return IRB140_E_NONFINITE;
    irb140_internal_joint_rotations(m, data, q);
    const irb140_model_derived *d = &m->derived;

    for (int i = 0; i < n; ++i) {
        data->Ic_m[i] = d->mass[i];
        v3_copy(d->h[i], data->Ic_h[i]);
        irb140_inertia_to_matrix(d->inertia[i], data->Ic_I[i]);
    }
    for (int j = n - 1; j >= 0; --j) {
        const double *I = data->Ic_I[j], *h = data->Ic_h[j];
        double nn[3] = {I[2], I[5], I[8]};
        double ff[3] = {-h[1], h[0], 0.0};
        M[j * n + j] = nn[2] + m->link[j].armature;
        for (int i = j; i > 0; --i) {
            const double *E = data->E[i];
            const double r[3] = {d->parent_a[i], 0.0, d->parent_d[i]};
            double fp[3], np[3], rxf[3];
            m3_mul_v(E, ff, fp);
            m3_mul_v(E, nn, np);
            v3_cross(r, fp, rxf);
            for (int k = 0; k < 3; ++k) {
                ff[k] = fp[k];
                nn[k] = np[k] + rxf[k];
            }
            M[(i - 1) * n + j] = M[j * n + (i - 1)] = nn[2];
        }
        if (j > 0) {
            /* add composite j into its parent */
            const double *E = data->E[j];
            const double r[3] = {d->parent_a[j], 0.0, d->parent_d[j]};
            const double mass = data->Ic_m[j];
            double hE[3], EI[9], IE[9];
            m3_mul_v(E, h, hE);
            /* E I Eᵀ */
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    EI[3 * a + b] = E[3 * a] * I[b] + E[3 * a + 1] * I[3 + b] + E[3 * a + 2] * I[6 + b];
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    IE[3 * a + b] = EI[3 * a] * E[3 * b] + EI[3 * a + 1] * E[3 * b + 1] + EI[3 * a + 2] * E[3 * b + 2];
            const double hr = v3_dot(hE, r), rr = v3_dot(r, r);
            double *Ip = data->Ic_I[j - 1], *hp = data->Ic_h[j - 1];
            for (int a = 0; a < 3; ++a) {
                for (int b = 0; b < 3; ++b) {
                    const double delta = (a == b) ? 1.0 : 0.0;
                    Ip[3 * a + b] += IE[3 * a + b] + 2.0 * hr * delta - r[a] * hE[b] - hE[a] * r[b] +
                                     mass * (rr * delta - r[a] * r[b]);
                }
                hp[a] += hE[a] + mass * r[a];
            }
            data->Ic_m[j - 1] += mass;
        }
    }
    return IRB140_OK;
}
