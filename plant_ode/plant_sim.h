/* Arm + drives advanced in control periods of fixed inner steps; the ground-truth record. */
#ifndef IRB140_PLANT_SIM_H
#define IRB140_PLANT_SIM_H

#include <stdio.h>
#include "plant_arm.h"
#include "plant_drives.h"

/* How a control period is integrated (docs/plant.md). */
typedef enum plant_integrator {
    PLANT_EULER = 0,      /* `substeps` dWorldSteps of inner_dt: first order              */
    PLANT_RICHARDSON = 1  /* the same and 2·substeps of inner_dt/2 from the same start,
                             combined 2·x_{h/2} − x_h in joint space: second order, 3× the steps */
} plant_integrator;

typedef struct plant_sim {
    irb140_model model;       /* rigid-body model, drive terms zeroed (the drives add them) */
    plant_arm *arm;
    plant_drives drives;
    double inner_dt;          /* s, ODE step                        */
    int substeps;             /* inner steps per control period     */
    plant_integrator integrator;
    unsigned long long fallbacks; /* Richardson periods that kept the fine run (stop, brake) */
    double t;                 /* s, simulated time                  */
    double q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF];
} plant_sim;

/* model: finalized; q0/qd0 (qd0 may be NULL). period = substeps * inner_dt. 0 or IRB140_E_NOMEM. */
int plant_sim_init(plant_sim *s, const irb140_model *model, const irb140_drive_profile *profile,
                   const double *q0, const double *qd0, double inner_dt, int substeps,
                   unsigned long long seed);
void plant_sim_free(plant_sim *s);
/* Integrator by name ("euler", "richardson"); -1 if unknown. */
int plant_integrator_of_name(const char *name);
const char *plant_integrator_name(plant_integrator k);
void plant_sim_set_integrator(plant_sim *s, plant_integrator k);
/* Advance one control period. */
void plant_sim_period(plant_sim *s);
/* Put every drive into OPERATION ENABLED directly (tests and the bench). */
void plant_sim_enable_all(plant_sim *s);

/* Ground truth: one line per period (format in docs/plant.md). */
void plant_truth_header(FILE *f, const plant_sim *s);
void plant_truth_row(FILE *f, const plant_sim *s);

#endif
