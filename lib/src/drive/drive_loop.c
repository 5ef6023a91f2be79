/* The drive's cascaded loops (drive_loop.h). */
#include <math.h>
#include "irb140/drive/drive_loop.h"

void irb140_drive_loop_reset(irb140_drive_loop *l)
{
    l->integral = 0.0;
    l->t = 0.0;
    l->limited = 0;
}

/* The velocity reference: interpolated position + P, or the velocity target. */
static double velocity_reference(const irb140_drive_loop_gains *g, const irb140_drive_setpoint *s, double t, double q)
{
    if (s->halted) return 0.0;
    if (s->mode == IRB140_LOOP_VELOCITY) return s->v + s->v_off;
    const double T = s->period;
    const double frac = T > 0 && t < T ? t / T : 1.0;
    const double ff = T > 0 && t < T ? (s->q1 - s->q0) / T : 0.0;
    return ff + s->v_off + g->kp * (s->q0 + (s->q1 - s->q0) * frac - q);
}

double irb140_drive_loop_step(const irb140_drive_loop_gains *g, const irb140_drive_setpoint *s,
                              irb140_drive_loop *l, double q, double qd, double dt)
{
    const double e = velocity_reference(g, s, l->t, q) - qd;
    const double ff = s->halted ? 0.0 : s->tau_off;
    double tau = g->kv * e + l->integral + ff;
    const int clamped = fabs(tau) > g->tau_max;
    /* conditional integration: not while the clamp holds and e drives deeper into it */
    if (g->ti > 0 && !(clamped && e * tau > 0)) {
        l->integral += g->kv / g->ti * e * dt;
        l->integral = fmax(-g->tau_max, fmin(g->tau_max, l->integral));
    }
    l->limited = clamped;
    if (clamped) tau = copysign(g->tau_max, tau);
    l->t += dt;
    return tau;
}
