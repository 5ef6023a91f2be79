/* Control periods of fixed inner steps: drive torques -> ODE step -> joint state. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "plant_sim.h"

int plant_sim_init(plant_sim *s, const irb140_model *model, const irb140_drive_profile *profile,
                   const double *q0, const double *qd0, double inner_dt, int substeps,
                   unsigned long long seed)
{
    memset(s, 0, sizeof *s);
    s->model = *model;
    for (int i = 0; i < s->model.dof; ++i)
        s->model.link[i].armature = s->model.link[i].viscous = s->model.link[i].coulomb = 0.0;
    irb140_model_finalize(&s->model, NULL);
    s->inner_dt = inner_dt;
    s->substeps = substeps;
    s->arm = plant_arm_create(&s->model, q0, qd0);
    if (!s->arm) return IRB140_E_NOMEM;
    plant_drives_init(&s->drives, &s->model, profile, seed);
    plant_arm_state(s->arm, s->q, s->qd);
    if (qd0) memcpy(s->qd, qd0, sizeof(double) * (size_t)s->model.dof);
    for (int i = 0; i < s->model.dof; ++i)
        plant_arm_brake(s->arm, i, s->drives.brake[i] ? s->drives.brake_torque[i] : 0.0);
    return 0;
}

void plant_sim_free(plant_sim *s)
{
    plant_arm_destroy(s->arm);
    s->arm = NULL;
}

int plant_integrator_of_name(const char *name)
{
    if (!strcmp(name, "euler")) return PLANT_EULER;
    if (!strcmp(name, "richardson")) return PLANT_RICHARDSON;
    return -1;
}

void plant_sim_set_integrator(plant_sim *s, plant_integrator k)
{
    s->integrator = k;
    /* Richardson projects the joints exactly every period; ERP's velocity corrections
       (different at h and h/2) would not extrapolate, so it is off. */
    plant_arm_set_erp(s->arm, k == PLANT_RICHARDSON ? 0.0 : 0.2);
}

const char *plant_integrator_name(plant_integrator k) { return k == PLANT_RICHARDSON ? "richardson" : "euler"; }

static int loops_on(const plant_drives *d)
{
    for (int i = 0; i < d->dof; ++i)
        if (d->loop_on[i]) return 1;
    return 0;
}

/* n dWorldSteps of h from the arm's current state; s->qd follows per step, and s->q too when
   a drive runs its own position loop (plant_drives.h: the loops read q every drive period). */
static void euler_steps(plant_sim *s, int n, double h)
{
    double tau[IRB140_MAX_DOF];
    for (int k = 0; k < n; ++k) {
        for (int i = 0; i < s->model.dof; ++i)
            if (!s->drives.brake[i] && s->drives.armature[i] > 0)
                plant_arm_armature(s->arm, i, s->drives.armature[i], h);
        plant_drives_torques(&s->drives, s->q, s->qd, h, tau);
        plant_arm_step(s->arm, tau, h);
        if (loops_on(&s->drives)) plant_arm_state(s->arm, s->q, s->qd);
        else plant_arm_velocities(s->arm, s->qd);
    }
}

/*
 * Extrapolation assumes a smooth error expansion in h. Not so across a joint stop (the
 * coarse and the fine run hit it at different times) or a holding brake (bounded motor
 * rows): there the fine run is kept.
 */
static int nonsmooth(const plant_sim *s, const double *q0, const double *qd0)
{
    const double T = s->inner_dt * s->substeps;
    double reach = 0;
    for (int i = 0; i < s->model.dof; ++i) {
        if (s->drives.brake[i]) return 1;
        reach = fmax(reach, fmax(fabs(qd0[i]), fabs(s->qd[i])) * T);
    }
    const double margin = 2.0 * reach + 1e-4;
    return plant_arm_near_stop(s->arm, q0, margin) || plant_arm_near_stop(s->arm, s->q, margin);
}

void plant_sim_period(plant_sim *s)
{
    const int n = s->model.dof;
    for (int i = 0; i < n; ++i)
        plant_arm_brake(s->arm, i, s->drives.brake[i] ? s->drives.brake_torque[i] : 0.0);
    if (s->integrator == PLANT_RICHARDSON) {
        /* Local extrapolation over the period: Euler's error is c·h + O(h²), so
           2·x(h/2) − x(h) cancels the first-order term. Both runs start from the same
           joint state and drive state; the drive outputs reported are the fine run's. */
        plant_arm_snapshot start, coarse, fine;
        double q0[IRB140_MAX_DOF], qd0[IRB140_MAX_DOF];
        static plant_drives d0; /* the drives' state (loops included) at the start; one sim per process */
        plant_arm_save(s->arm, &start);
        memcpy(q0, s->q, sizeof q0);
        memcpy(qd0, s->qd, sizeof qd0);
        d0 = s->drives;
        euler_steps(s, s->substeps, s->inner_dt);
        plant_arm_save(s->arm, &coarse);
        plant_arm_restore(s->arm, &start);
        memcpy(s->q, q0, sizeof q0);
        memcpy(s->qd, qd0, sizeof qd0);
        s->drives = d0;
        euler_steps(s, 2 * s->substeps, 0.5 * s->inner_dt);
        plant_arm_state(s->arm, s->q, s->qd);
        if (!nonsmooth(s, q0, qd0)) {
            plant_arm_save(s->arm, &fine);
            plant_arm_extrapolate(s->arm, &fine, &coarse);
            plant_arm_project(s->arm, s->q);
            plant_arm_state(s->arm, s->q, s->qd);
        } else {
            ++s->fallbacks;  /* keep the fine run: first order through the event */
            plant_arm_project(s->arm, s->q);
        }
    } else {
        euler_steps(s, s->substeps, s->inner_dt);
        plant_arm_state(s->arm, s->q, s->qd);
    }
    s->t += s->inner_dt * s->substeps;
}

void plant_sim_enable_all(plant_sim *s)
{
    for (int i = 0; i < s->model.dof; ++i) s->drives.sm[i].state = IRB140_DS_OPERATION_ENABLED;
    plant_drives_update(&s->drives);
}

void plant_truth_header(FILE *f, const plant_sim *s)
{
    fprintf(f, "# irb140-plant ground truth, format 1: one row per control period, whitespace-separated\n");
    fprintf(f, "# t[s]");
    static const char *const groups[] = {"q[rad]", "qd[rad/s]", "tau_motor[Nm]", "tau_applied[Nm]",
                                         "current[A]", "friction[Nm]"};
    for (int g = 0; g < 6; ++g)
        for (int i = 0; i < s->model.dof; ++i) fprintf(f, " %s%d", groups[g], i + 1);
    fprintf(f, " brakes\n");
}

void plant_truth_row(FILE *f, const plant_sim *s)
{
    const plant_drives *d = &s->drives;
    const int n = s->model.dof;
    fprintf(f, "%.6f", s->t);
    for (int i = 0; i < n; ++i) fprintf(f, " %.17g", s->q[i]);
    for (int i = 0; i < n; ++i) fprintf(f, " %.17g", s->qd[i]);
    for (int i = 0; i < n; ++i) fprintf(f, " %.17g", d->tau_motor[i]);
    for (int i = 0; i < n; ++i) fprintf(f, " %.17g", d->tau_applied[i]);
    for (int i = 0; i < n; ++i) fprintf(f, " %.17g", d->dv[i].current);
    for (int i = 0; i < n; ++i) fprintf(f, " %.17g", d->friction[i]);
    unsigned mask = 0;
    for (int i = 0; i < n; ++i) mask |= (unsigned)d->brake[i] << i;
    fprintf(f, " %u\n", mask);
}
