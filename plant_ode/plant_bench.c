/* irb140-plant --bench (plant_bench.h). */
#include <math.h>
#include <stdio.h>
#include "cli.h"
#include "plant_axis.h"
#include "plant_bench.h"

int plant_bench_run(plant_loop *p)
{
    plant_sim_enable_all(&p->sim);
    const int periods = (int)(p->opt.bench * p->opt.rate + 0.5);
    irb140_data d;
    double g[IRB140_MAX_DOF];
    const double t0 = cli_monotonic_s();
    for (int k = 0; k < periods; ++k) {
        irb140_gravity(&p->sim.model, &d, p->sim.q, g); /* a controller's work per period */
        for (int i = 0; i < p->sim.model.dof; ++i)
            p->sim.drives.i_cmd[i] = irb140_drive_current_of_torque(&p->sim.drives.profile.joint[i], g[i]);
        plant_loop_advance(p);
    }
    const double wall = cli_monotonic_s() - t0;
    printf("irb140-plant bench: profile %s, %.0f Hz control, %d inner steps of %.3g ms, %s: "
           "%.3f s simulated in %.3f s wall, real-time factor %.1f\n",
           p->opt.profile, p->opt.rate, p->sim.substeps, p->sim.inner_dt * 1e3,
           plant_integrator_name(p->sim.integrator), p->sim.t, wall,
           p->sim.t / wall);
    return 0;
}

/* Joint i's CSP target at time t: a 0.1 rad, 0.5 Hz sine about the start. */
static double sine_target(const double *q0, int i, double t) { return q0[i] + 0.1 * sin(3.14159265358979323846 * t + i); }

int plant_bench402_run(plant_loop *p)
{
    static plant_axis ax[IRB140_MAX_DOF];
    plant_sim *s = &p->sim;
    const int n = s->model.dof, periods = (int)(p->opt.bench * p->opt.rate + 0.5);
    const double T = 1.0 / p->opt.rate;
    double q0[IRB140_MAX_DOF], worst = 0;
    for (int i = 0; i < n; ++i) {
        plant_axis_init(&ax[i], &s->drives, i, &s->model.link[i], T);
        q0[i] = s->q[i] - 0.1 * sin(i); /* the sine starts at the pose */
        ax[i].o.mode = IRB140_402_MODE_CSP;
        static const uint16_t enable[3] = {0x06, 0x07, 0x0F};
        for (int k = 0; k < 3; ++k) ax[i].o.controlword = enable[k], plant_axis_controlword(&ax[i]);
    }
    const unsigned long long ticks0 = s->drives.loop_ticks;
    const double t0 = cli_monotonic_s();
    for (int k = 0; k < periods; ++k) {
        for (int i = 0; i < n; ++i) {
            int32_t c = 0;
            irb140_drive_encoder_of_position(ax[i].p, sine_target(q0, i, (k + 1) * T), &c);
            ax[i].o.target_position = c;
            plant_axis_command(&ax[i], s->q[i], s->qd[i]);
        }
        plant_sim_period(s);
        if (p->truth) plant_truth_row(p->truth, s); /* --truth: to compare configurations */
        for (int i = 0; i < n; ++i) {
            plant_axis_feedback(&ax[i], s->q[i], s->qd[i]);
            if (k > periods / 10) worst = fmax(worst, fabs(s->q[i] - sine_target(q0, i, (k + 1) * T)));
        }
    }
    const double wall = cli_monotonic_s() - t0;
    const double rate = (double)(s->drives.loop_ticks - ticks0) / (s->t * n);  /* Richardson: the fine run's (the drives' state is restored before it) */
    printf("irb140-plant bench (CiA 402, CSP): profile %s, %.0f Hz SYNC, drive loops %.0f Hz, %d ODE steps of %.4g ms (%s), "
           "%s: %.3f s simulated in %.3f s wall, real-time factor %.1f, max |q - target| %.3g rad\n",
           p->opt.profile, p->opt.rate, rate, s->substeps, s->inner_dt * 1e3,
           fabs(s->inner_dt - s->drives.loop_dt[0]) < 1e-12 ? "one ODE step per drive period"
           : s->inner_dt > s->drives.loop_dt[0] ? "loops sub-stepped on the motor side" : "several ODE steps per drive period",
           plant_integrator_name(s->integrator), s->t, wall, s->t / wall, worst);
    return 0;
}
