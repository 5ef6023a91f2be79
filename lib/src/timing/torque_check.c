/*
 * The torque check of a trajectory (timing.h): the reference sampled at a fixed step, the
 * torque it needs by RNEA (the model's gravity, friction and armature), against tau_max.
 */
#include <stdio.h>
#include <string.h>
#include "timing/timing_internal.h"
#include "irb140/dynamics/dynamics.h"

static int torque_violation(const irb140_trajectory *tr, int k, double t, int j, double value,
                            double bound, irb140_trajectory_violation *v, irb140_error *err)
{
    const irb140_segment *seg = &tr->seg[k];
    memset(v, 0, sizeof *v);
    v->code = IRB140_E_JOINT_LIMIT;
    v->segment = k;
    v->move = seg->move;
    v->line = seg->line;
    snprintf(v->name, sizeof v->name, "%s", seg->name);
    v->t = t;
    v->joint = j + 1;
    v->limit = "tau_max";
    v->value = value;
    v->bound = bound;
    if (err) {
        char key[32];
        snprintf(key, sizeof key, "moves[%d]", seg->move);
        irb140_internal_set_error(err, IRB140_E_JOINT_LIMIT, key,
                                  "'%s' (segment %d) at t = %.4f s: joint %d torque beyond tau_max: "
                                  "%.6g, limit tau_max = %.6g", seg->name, k, t, j + 1, value, bound);
        err->line = seg->line;
    }
    return IRB140_E_JOINT_LIMIT;
}

int irb140_timing_check_torque(const irb140_model *m, irb140_data *d, const irb140_trajectory *tr,
                               double dt, double scale, double *peak, irb140_trajectory_violation *viol,
                               irb140_error *err)
{
    irb140_trajectory_violation vlocal;
    irb140_trajectory_violation *v = viol ? viol : &vlocal;
    if (!m || !d || !tr || !m->finalized || tr->dof != m->dof) return IRB140_E_INVAL;
    if (!(dt > 0.0)) dt = 1e-3;
    if (!(scale > 0.0)) scale = 1.0;
    if (peak) memset(peak, 0, (size_t)m->dof * sizeof *peak);
    irb140_trajectory_cursor cur;
    irb140_trajectory_cursor_reset(&cur);
    for (int k = 0; k < tr->count; ++k) {
        const irb140_segment *seg = &tr->seg[k];
        const int steps = (int)ceil(seg->T / dt - 1e-9);
        for (int i = 0; i <= steps; ++i) {
            /* the segment's end: just before the next one starts (its own last value) */
            const double t = seg->t0 + (i < steps ? i * dt : seg->T * (1.0 - 1e-12));
            irb140_trajectory_point p;
            double tau[IRB140_MAX_DOF];
            int rc = irb140_trajectory_sample(tr, m, d, t, &cur, &p);
            if (!rc) rc = irb140_rnea(m, d, p.q, p.qd, p.qdd, tau);
            if (rc) return rc;
            for (int j = 0; j < m->dof; ++j) {
                if (peak) peak[j] = fmax(peak[j], fabs(tau[j]));
                if (fabs(tau[j]) > scale * m->link[j].tau_max)
                    return torque_violation(tr, k, t, j, tau[j], scale * m->link[j].tau_max, v, err);
            }
        }
    }
    return IRB140_OK;
}
