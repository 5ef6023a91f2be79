/*
 * The robot's constraint rows along one segment (timing.h): q, q', q'' of the path at each
 * grid point from the trajectory (ṡ = 1, s̈ = 0), the torque coefficients a, b, c from RNEA
 * and the gravity vector, and the velocity bound on x = ṡ².
 */
#include <string.h>
#include "timing/timing_internal.h"
#include "irb140/dynamics/dynamics.h"

#define X_CAP 1e12 /* 1/s², x bound where no joint moves along the path (keeps sums finite) */

/* a = M q', b = M q'' + C(q, q') q', c = G + coulomb·sign(q') at one grid point. */
static int torque_terms(const irb140_model *m, irb140_data *d, const double *q, const double *dq,
                        const double *ddq, double *a, double *b, double *c)
{
    static const double zero[IRB140_MAX_DOF] = {0};
    irb140_rnea_options o;
    memset(&o, 0, sizeof o);
    o.no_gravity = 1;
    o.no_friction = 1;
    int rc = irb140_rnea_ext(m, d, q, zero, dq, &o, a);
    if (!rc) rc = irb140_rnea_ext(m, d, q, dq, ddq, &o, b);
    if (!rc) rc = irb140_gravity(m, d, q, c);
    if (rc) return rc;
    for (int j = 0; j < m->dof; ++j) c[j] += m->link[j].coulomb * ((dq[j] > 0.0) - (dq[j] < 0.0));
    return IRB140_OK;
}

/* Rows and x bound of one grid point from q, q', q'' (limits scaled by `scale`). */
static int grid_rows(const irb140_model *m, irb140_data *d, const double *q, const double *dq,
                     const double *ddq, double scale, irb140_topp_row *row, double *x_max)
{
    double a[IRB140_MAX_DOF], b[IRB140_MAX_DOF], c[IRB140_MAX_DOF];
    int rc = torque_terms(m, d, q, dq, ddq, a, b, c);
    if (rc) return rc;
    double xm = X_CAP;
    for (int j = 0; j < m->dof; ++j) {
        const double v = scale * m->link[j].qd_max;
        if (fabs(dq[j]) * sqrt(X_CAP) > v) xm = fmin(xm, v * v / (dq[j] * dq[j]));
    }
    *x_max = xm;
    for (int j = 0; j < m->dof; ++j) {
        const irb140_link *l = &m->link[j];
        const double A = scale * l->qdd_max;
        /* viscous friction at the velocity bound, taken off the torque limit (timing.h) */
        const double T = scale * l->tau_max - fabs(l->viscous * dq[j]) * sqrt(xm);
        row[j] = (irb140_topp_row){dq[j], ddq[j], -A, A};
        row[IRB140_MAX_DOF + j] = (irb140_topp_row){a[j], b[j], -T - c[j], T - c[j]};
    }
    for (int j = m->dof; j < IRB140_MAX_DOF; ++j) /* unused joints: rows that hold always */
        row[j] = row[IRB140_MAX_DOF + j] = (irb140_topp_row){0.0, 0.0, -1.0, 1.0};
    return IRB140_OK;
}

int irb140_timing_path_rows(const irb140_model *m, irb140_data *d, const irb140_trajectory *tr,
                            int k, int n, double scale, irb140_topp_row *row, double *x_max,
                            double *path)
{
    if (!m || !d || !tr || !row || !x_max || n < 1 || !(scale > 0.0)) return IRB140_E_INVAL;
    const int dof = m->dof;
    irb140_trajectory_cursor cur;
    irb140_trajectory_cursor_reset(&cur);
    for (int i = 0; i <= n; ++i) {
        irb140_trajectory_point p;
        int rc = irb140_trajectory_path_sample(tr, m, d, k, (double)i / n, 1.0, 0.0, &cur, &p);
        if (rc) return rc;
        rc = grid_rows(m, d, p.q, p.qd, p.qdd, scale, row + (size_t)i * IRB140_TIMING_ROWS, &x_max[i]);
        if (rc) return rc;
        if (path) {
            double *g = path + (size_t)i * 3 * dof;
            memcpy(g, p.q, (size_t)dof * sizeof *g);
            memcpy(g + dof, p.qd, (size_t)dof * sizeof *g);
            memcpy(g + 2 * dof, p.qdd, (size_t)dof * sizeof *g);
        }
    }
    return IRB140_OK;
}
