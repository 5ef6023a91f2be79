/*
 * CSP/CSV with the model's feed-forward (executive.h, rt_exec_params.feedforward): the drives
 * close the position and velocity loops at their own rate, so the torque offset 60B2h carries
 * no feedback, only what the reference needs (irb140/control/feedforward.h): the controller's
 * model's inverse dynamics, friction, and the lead for each drive's current-loop lag.
 *
 * The drives apply this cycle's RPDO over [t, t + dt] (the plant's period after the SYNC
 * that follows): τ is taken at its middle, the reference advanced by h = dt/2 to second order,
 *   q = q* + q̇*·h + q̈*·h²/2,  q̇ = q̇* + q̈*·h,  q̈ = q̈*,
 * one expression for every reference the executive follows (program, online move, hold).
 */
#include "exec_feedforward.h"

int rt_exec_feedforward(rt_executive *ex)
{
    const double h = 0.5 * ex->dt;
    irb140_reference mid;
    for (int i = 0; i < ex->model->dof; ++i) {
        mid.q[i] = ex->ref.q[i] + h * (ex->ref.qd[i] + 0.5 * h * ex->ref.qdd[i]);
        mid.qd[i] = ex->ref.qd[i] + h * ex->ref.qdd[i];
        mid.qdd[i] = ex->ref.qdd[i];
    }
    return irb140_feedforward_step(&ex->p.ff, &ex->ffst, ex->model, &ex->data, &mid, ex->dt, ex->tau);
}
