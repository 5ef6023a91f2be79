/* The six simulated drives: state machines, drive models, brakes, the torque they apply. */
#ifndef IRB140_PLANT_DRIVES_H
#define IRB140_PLANT_DRIVES_H

#include "irb140/irb140.h"
#include "irb140/drive/drive.h"
#include "irb140/drive/drive_protocol.h"
#include "irb140/drive/drive_loop.h"

typedef struct plant_drives {
    int dof;
    irb140_drive_profile profile;
    irb140_drive_sm sm[IRB140_MAX_DOF];
    irb140_drive_model_state dv[IRB140_MAX_DOF];
    double i_cmd[IRB140_MAX_DOF];       /* A, latched target current                   */
    double tau_motor[IRB140_MAX_DOF];   /* N·m, N·k_t·i at the joint, last inner step    */
    double friction[IRB140_MAX_DOF];    /* N·m, F(q̇), last inner step                   */
    double tau_applied[IRB140_MAX_DOF]; /* N·m, torque given to ODE (armature included) */
    double brake_torque[IRB140_MAX_DOF];
    int brake[IRB140_MAX_DOF];          /* holding brake engaged                         */
    int over_limit[IRB140_MAX_DOF];     /* current was limited in the last period        */
    double armature[IRB140_MAX_DOF];
    int use_armature;
    const irb140_model *model;          /* rigid-body model without drive terms           */
    irb140_data data;
    /* The CiA 402 drives' own loops (drive_loop.h) at T_d = 1/loop_rate, inside the ODE steps:
       when an ODE step h < T_d, the loop runs on the step that starts a drive period; when
       h >= T_d (T_d = h: one ODE step per drive period), it is sub-stepped n = h/T_d times on the motor side (sub_step_motor()). */
    int loop_on[IRB140_MAX_DOF];        /* the current command comes from the loop (CSP/CSV) */
    irb140_drive_loop_gains gains[IRB140_MAX_DOF];
    irb140_drive_setpoint setpoint[IRB140_MAX_DOF];
    irb140_drive_loop loop[IRB140_MAX_DOF];
    double loop_dt[IRB140_MAX_DOF];     /* s, T_d                                        */
    double loop_clock[IRB140_MAX_DOF];  /* s to the next drive period (h < T_d)           */
    double tau_rest[IRB140_MAX_DOF];    /* N·m: the rest of the arm's torque on the joint,
                                           from the last ODE step (motor-side sub-steps)  */
    double qd_start[IRB140_MAX_DOF], h_last; /* the last ODE step's start velocity and length */
    unsigned long long loop_ticks;      /* loop evaluations (all joints)                 */
} plant_drives;

void plant_drives_init(plant_drives *d, const irb140_model *model,
                       const irb140_drive_profile *profile, unsigned long long seed);
/* A command for joint i (0-based): control word through the state machine, current latched.
 * Returns the EMCY code of a fault it caused (over-current), or 0. */
uint16_t plant_drives_command(plant_drives *d, int i, const irb140_drive_command *cmd);
/* Torques for one inner step of dt at state (q, qd); advances the current loops. */
void plant_drives_torques(plant_drives *d, const double *q, const double *qd, double dt, double *tau);
/* A SYNC's setpoint for joint i's loop (on = 0: the latched current, CST): the drive period
   and the interpolation restart. */
void plant_drives_set_loop(plant_drives *d, int i, int on, const irb140_drive_loop_gains *g,
                           const irb140_drive_setpoint *sp);
/* Fault joint i (or all with i < 0) with an EMCY code; brakes engage. */
void plant_drives_fault(plant_drives *d, int i, uint16_t code);
/* After a period: finish fault reactions, update brakes from the states. */
void plant_drives_update(plant_drives *d);
/* Feedback of joint i at state (q, qd). Returns 0 or IRB140_E_RANGE (encoder overflow). */
int plant_drives_feedback(plant_drives *d, int i, double q, double qd, uint8_t counter,
                          irb140_drive_feedback *fb);

#endif
