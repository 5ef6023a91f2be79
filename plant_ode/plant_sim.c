/* Control periods of fixed inner steps: drive torques -> ODE step -> joint state. */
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

void plant_sim_period(plant_sim *s)
{
    const int n = s->model.dof;
    for (int i = 0; i < n; ++i)
        plant_arm_brake(s->arm, i, s->drives.brake[i] ? s->drives.brake_torque[i] : 0.0);
    double tau[IRB140_MAX_DOF];
    for (int k = 0; k < s->substeps; ++k) {
        for (int i = 0; i < n; ++i)
            if (!s->drives.brake[i] && s->drives.armature[i] > 0)
                plant_arm_armature(s->arm, i, s->drives.armature[i], s->inner_dt);
        plant_drives_torques(&s->drives, s->q, s->qd, s->inner_dt, tau);
        plant_arm_step(s->arm, tau, s->inner_dt);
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
