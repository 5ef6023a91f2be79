/* The arm in ODE: six rigid bodies and hinge joints built from an irb140_model. */
#ifndef IRB140_PLANT_ARM_H
#define IRB140_PLANT_ARM_H

#include "irb140/irb140.h"

typedef struct plant_arm plant_arm;

/*
 * Build the arm at configuration q0 with joint velocities qd0 (may be NULL): world frame =
 * base frame {S_0} (z up), gravity from the model, base fixed to the world, body i at
 * link i's COM with its axes those of {S_i}, hinge i on z_{i-1} through o_{i-1}. Joint
 * limits become ODE stops where the range relative to q0 lies inside (-pi, pi) (ODE's hinge
 * angle wraps beyond that); other limits are left to the drives' position-limit check.
 * The payload is merged into the last body. Returns NULL on allocation failure.
 */
plant_arm *plant_arm_create(const irb140_model *model, const double *q0, const double *qd0);
void plant_arm_destroy(plant_arm *arm);

/* Apply joint torques tau (N·m, on link i about z_{i-1}) and advance by dt with dWorldStep. */
void plant_arm_step(plant_arm *arm, const double *tau, double dt);

/* Joint velocities only (cheap; per inner step). */
void plant_arm_velocities(const plant_arm *arm, double *qd);

/* Joint angles (unwrapped, multi-turn) and velocities (q or qd may be NULL). Unwrapping
 * needs a call at least every half turn of any joint (the plant calls it every period). */
void plant_arm_state(plant_arm *arm, double *q, double *qd);

/* Remove ODE's joint drift: bodies moved exactly onto the configuration of their joint
 * angles (returned in q, unwrapped), body velocities kept. */
void plant_arm_project(plant_arm *arm, double *q);

/* The world's ERP (joint-error reduction per step; joint stops keep 0.2). */
void plant_arm_set_erp(plant_arm *arm, double erp);

/* The arm's full ODE state: body poses and velocities in maximal coordinates (more than
 * (q, q̇): after a dWorldStep the body velocities are tangent to the constraint manifold at
 * the previous pose, which is how ODE's stepper carries the Coriolis terms), and the
 * angle unwrapping. */
typedef struct plant_arm_snapshot {
    double pos[IRB140_MAX_DOF][3], quat[IRB140_MAX_DOF][4];
    double vel[IRB140_MAX_DOF][3], avel[IRB140_MAX_DOF][3];
    double prev_angle[IRB140_MAX_DOF], unwrapped[IRB140_MAX_DOF];
} plant_arm_snapshot;

void plant_arm_save(const plant_arm *arm, plant_arm_snapshot *snap);
void plant_arm_restore(plant_arm *arm, const plant_arm_snapshot *snap);
/* The arm's state becomes 2·fine − coarse (quaternions renormalised; the unwrapping is
 * the fine state's). Richardson extrapolation in maximal coordinates. */
void plant_arm_extrapolate(plant_arm *arm, const plant_arm_snapshot *fine, const plant_arm_snapshot *coarse);

/* Put the bodies exactly at configuration q with joint velocities qd (the library's FK;
 * on the constraint manifold, no joint error left for ERP). The model passed to
 * plant_arm_create() must still exist. */
void plant_arm_set_state(plant_arm *arm, const double *q, const double *qd);

/* Holding brake of joint i: hold with up to `torque` N·m (0 releases). */
void plant_arm_brake(plant_arm *arm, int joint, double torque);

/*
 * Reflected rotor inertia A (kg·m²) of joint i for the next step of dt, applied implicitly:
 * the hinge motor targets the current joint velocity with CFM = dt/A and unbounded force,
 * i.e. a damper of kd = A/dt on the velocity change, τ = −A·(q̇_new − q̇)/dt = −A·q̈.
 */
void plant_arm_armature(plant_arm *arm, int joint, double armature, double dt);

/* Whether some joint at angle q[i] is within margin (rad) of its ODE stop. */
int plant_arm_near_stop(const plant_arm *arm, const double *q, double margin);

/* Whether joint i got an ODE stop. */
int plant_arm_has_stop(const plant_arm *arm, int joint);

/* One-time ODE initialisation/teardown for the process. */
void plant_ode_init(void);
void plant_ode_close(void);

#endif
