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

/* Joint angles (unwrapped, multi-turn) and velocities. */
void plant_arm_state(const plant_arm *arm, double *q, double *qd);

/* Holding brake of joint i: hold with up to `torque` N·m (0 releases). */
void plant_arm_brake(plant_arm *arm, int joint, double torque);

/*
 * Reflected rotor inertia A (kg·m²) of joint i for the next step of dt, applied implicitly:
 * the hinge motor targets the current joint velocity with CFM = dt/A and unbounded force,
 * i.e. a damper of kd = A/dt on the velocity change, τ = −A·(q̇_new − q̇)/dt = −A·q̈.
 */
void plant_arm_armature(plant_arm *arm, int joint, double armature, double dt);

/* Whether joint i got an ODE stop. */
int plant_arm_has_stop(const plant_arm *arm, int joint);

/* One-time ODE initialisation/teardown for the process. */
void plant_ode_init(void);
void plant_ode_close(void);

#endif
