/**
 * @file drive.h
 * @brief Model of one joint's drive: motor, current loop, gear, friction, encoder and
 *        current sensing. The plant simulates it; identification recovers its parameters.
 *
 * Sign and side conventions: q, q̇ are joint-side (rad, rad/s); the motor turns
 * gear_ratio times as far (θ_m = N·q). The motor current i (A, q-axis) gives the joint
 * torque τ_m = N·k_t·i (gear efficiency 1). The joint then sees
 *
 *     τ_joint = N·k_t·i − F(q̇) − N²·J_r·q̈,     F(q̇) = b·q̇ + F_c·tanh(q̇ / v_c)
 *
 * where N²·J_r is the rotor inertia reflected through the gear (the model's `armature`),
 * b the viscous and F_c the Coulomb friction at the joint, v_c a small smoothing velocity.
 * The current follows its command through a limit and a first-order lag:
 *
 *     i_ref = clamp(i_cmd, ±current_limit),   T_c·di/dt = i_ref − i
 *
 * Feedback: the encoder counts floor(θ_m·counts/2π) (motor side, multi-turn); the velocity
 * estimate round(θ̇_m·counts/2π) counts/s; the measured current is i plus seeded Gaussian
 * noise, quantised to current_lsb.
 *
 * The `ideal` profile (irb140_drive_profile_ideal()) is the thesis model: N = 1, k_t = 1,
 * no rotor inertia, no friction, no limit, no lag, no noise, so τ_joint = command.
 */
#ifndef IRB140_DRIVE_H
#define IRB140_DRIVE_H

#include <stdint.h>
#include "irb140/core/error.h"
#include "irb140/model/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct irb140_drive_params {
    double gear_ratio;            /**< N, motor rad per joint rad, > 0                    */
    double torque_constant;       /**< k_t, N·m/A at the motor, > 0                        */
    double rotor_inertia;         /**< J_r, kg·m² at the motor (rotor + brake), >= 0       */
    double viscous;               /**< b, N·m·s/rad at the joint, >= 0                     */
    double coulomb;               /**< F_c, N·m at the joint, >= 0                         */
    double coulomb_velocity;      /**< v_c, rad/s, > 0: smoothing of sign(q̇)               */
    double current_limit;         /**< A, |i_ref| limit; 0 = no limit                      */
    double current_time_constant; /**< T_c, s, first-order current loop; 0 = instantaneous */
    double encoder_counts;        /**< counts per motor revolution, integer >= 1           */
    double current_lsb;           /**< A, quantisation of the measured current; 0 = none   */
    double current_noise;         /**< A rms, Gaussian noise of the measured current       */
    /* the CiA 402 drive's own (plant_ode/plant_axis.h); 0 = the drive's defaults */
    double rated_torque;          /**< N·m at the motor: 0x6076, the unit (1/1000) of torques */
    double position_gain;         /**< 1/s: CSP velocity reference += K_p·(q_target − q)     */
    double velocity_gain;         /**< N·m·s/rad at the joint: PI velocity loop's K_v        */
    double velocity_integral_time; /**< s: the PI velocity loop's T_i (0 = no integral)    */
    double loop_rate;             /**< Hz: the drive's position/velocity loops (drive_loop.h), 0 = 8 kHz */
} irb140_drive_params;

#define IRB140_DRIVE_DEFAULT_LOOP_RATE 8000.0 /* Hz */

typedef struct irb140_drive_profile {
    char name[32];
    int dof;
    irb140_drive_params joint[IRB140_MAX_DOF];
} irb140_drive_profile;

/** Per-joint run-time state of the drive model. */
typedef struct irb140_drive_model_state {
    double current;   /**< A, actual motor current                    */
    int limited;      /**< the last command was clipped by the limit  */
    uint64_t rng;     /**< noise generator state                      */
} irb140_drive_model_state;

/** The ideal profile for `dof` joints (encoder 2^24 counts per revolution). */
void irb140_drive_profile_ideal(int dof, irb140_drive_profile *profile);

/** Check ranges; IRB140_E_MODEL with `err` naming joints[i].key. */
int irb140_drive_profile_validate(const irb140_drive_profile *profile, irb140_error *err);

/**
 * Load profile `name` from a drive file (format: docs/plant.md, "Drive file"). On error
 * `out` is untouched and `err` names the file, line, key and reason. Returns 0,
 * IRB140_E_IO, IRB140_E_PARSE or IRB140_E_MODEL.
 */
int irb140_drive_profile_load(const char *path, const char *name, irb140_drive_profile *out,
                              irb140_error *err);
/** As irb140_drive_profile_load(), from a buffer; `file` is used as the file name in errors. */
int irb140_drive_profile_load_string(const char *text, unsigned long length, const char *file,
                                     const char *name, irb140_drive_profile *out, irb140_error *err);

/** Copy the profile's joint-side terms into a model: armature = N²·J_r, viscous, coulomb. */
void irb140_drive_apply_to_model(const irb140_drive_profile *profile, irb140_model *model);

/** Reflected rotor inertia N²·J_r, kg·m². */
double irb140_drive_armature(const irb140_drive_params *p);
/** Friction torque F(q̇) at the joint (opposing motion when subtracted), N·m. */
double irb140_drive_friction_tanh(const irb140_drive_params *p, double qd);
/** Joint torque of a motor current, N·k_t·i, N·m. */
double irb140_drive_torque_of_current(const irb140_drive_params *p, double current);
/** Motor current for a joint torque, τ/(N·k_t), A. */
double irb140_drive_current_of_torque(const irb140_drive_params *p, double torque);

/** Reset the state: current 0, noise seeded with `seed` (0 is a valid seed). */
void irb140_drive_model_state_init(irb140_drive_model_state *s, uint64_t seed);
/** Advance the current loop by dt seconds toward command i_cmd (A). */
void irb140_drive_current_step(const irb140_drive_params *p, irb140_drive_model_state *s,
                               double i_cmd, double dt);
/** Measured current: actual + noise, quantised. Advances the noise generator. */
double irb140_drive_current_measured(const irb140_drive_params *p, irb140_drive_model_state *s);

/** Encoder counts of joint angle q; IRB140_E_RANGE when outside int32 (never wrapped). */
int irb140_drive_encoder_of_position(const irb140_drive_params *p, double q, int32_t *counts);
/** Velocity estimate in counts/s of joint velocity qd; IRB140_E_RANGE outside ±1e8. */
int irb140_drive_encoder_of_velocity(const irb140_drive_params *p, double qd, int32_t *counts_per_s);
/** Joint angle (rad) of encoder counts (the middle of the count's interval). */
double irb140_drive_position_of_encoder(const irb140_drive_params *p, int32_t counts);
/** Joint velocity (rad/s) of counts/s. */
double irb140_drive_velocity_of_encoder(const irb140_drive_params *p, int32_t counts_per_s);

#ifdef __cplusplus
}
#endif
#endif
