/*
 * The trajectory check of an existing trajectory: every segment marched again from its start
 * (the march and its limits are in trajectory_sampling.c, shared with the build).
 */
#include <string.h>
#include "trajectory/trajectory_internal.h"

int irb140_trajectory_check(const irb140_model *m, irb140_data *d, irb140_trajectory *tr,
                            double dt, double lscale, irb140_trajectory_violation *viol, irb140_error *err)
{
    irb140_trajectory_violation vlocal;
    irb140_trajectory_violation *v = viol ? viol : &vlocal;
    if (!m || !d || !tr || !m->finalized || tr->count <= 0 || tr->dof != m->dof) return IRB140_E_INVAL;
    if (!(dt > 0.0)) dt = 1e-3;
    if (!(lscale > 0.0)) lscale = 1.0;
    tr->checked = 0;
    double q[IRB140_MAX_DOF];
    memcpy(q, tr->seg[0].q0, sizeof q);
    for (int k = 0; k < tr->count; ++k) {
        int rc = irb140_internal_march(tr, k, m, d, dt, lscale, q, q, v);
        if (rc) {
            irb140_internal_violation_error(v, err);
            return rc;
        }
    }
    tr->checked = tr->pending == 0; /* a pending move's timing is not checked (trajectory.h) */
    return IRB140_OK;
}
