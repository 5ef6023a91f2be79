/*
 * Simulated drives. Per inner step and joint: the current loop advances toward the latched
 * command (zero unless OPERATION ENABLED), the motor torque is N·k_t·i, friction F(q̇) is
 * subtracted. The reflected rotor inertia A = N²·J_r (the model's diagonal armature,
 * (M + A)·q̈ = τ − h) is applied by the arm's hinge motor implicitly (plant_arm_armature();
 * an explicit −A·q̈ from the previous step is unstable where A ≫ the link's own inertia, as
 * on the wrist). The drives' own loops (CSP/CSV) run at T_d inside the ODE steps (plant_drives.h).
 * Brakes: the same hinge motor with target velocity 0 and 3·tau_max of
 * holding torque, engaged in every state but OPERATION ENABLED.
 */
#include <math.h>
#include <string.h>
#include "plant_drives.h"

void plant_drives_init(plant_drives *d, const irb140_model *model,
                       const irb140_drive_profile *profile, unsigned long long seed)
{
    memset(d, 0, sizeof *d);
    d->dof = model->dof;
    d->profile = *profile;
    d->model = model;
    for (int i = 0; i < d->dof; ++i) {
        irb140_drive_sm_init(&d->sm[i]);
        irb140_drive_sm_boot(&d->sm[i]);
        irb140_drive_model_state_init(&d->dv[i], seed * 7919ull + (unsigned long long)i);
        d->brake[i] = 1;
        d->brake_torque[i] = 3.0 * model->link[i].tau_max;
        d->armature[i] = irb140_drive_armature(&profile->joint[i]);
        if (d->armature[i] > 0) d->use_armature = 1;
        const double rate = profile->joint[i].loop_rate > 0 ? profile->joint[i].loop_rate : IRB140_DRIVE_DEFAULT_LOOP_RATE;
        d->loop_dt[i] = 1.0 / rate;
    }
}

void plant_drives_set_loop(plant_drives *d, int i, int on, const irb140_drive_loop_gains *g,
                           const irb140_drive_setpoint *sp)
{
    if (on && !d->loop_on[i]) irb140_drive_loop_reset(&d->loop[i]);
    d->loop_on[i] = on;
    if (!on) return;
    d->gains[i] = *g;
    d->setpoint[i] = *sp;
    irb140_drive_loop_sync(&d->loop[i]);
    d->loop_clock[i] = 0.0;
}

uint16_t plant_drives_command(plant_drives *d, int i, const irb140_drive_command *cmd)
{
    irb140_drive_sm_control(&d->sm[i], cmd->controlword); /* illegal commands: state kept */
    const irb140_drive_params *p = &d->profile.joint[i];
    if (p->current_limit > 0 && fabs(cmd->current) > 2.0 * p->current_limit &&
        irb140_drive_sm_torque_enabled(&d->sm[i])) {
        plant_drives_fault(d, i, IRB140_EMCY_OVER_CURRENT);
        return IRB140_EMCY_OVER_CURRENT;
    }
    d->i_cmd[i] = cmd->current;
    plant_drives_update(d);
    return 0;
}

void plant_drives_fault(plant_drives *d, int i, uint16_t code)
{
    for (int k = 0; k < d->dof; ++k)
        if (i < 0 || k == i) {
            irb140_drive_sm_fault(&d->sm[k], code);
            d->brake[k] = 1;
            d->i_cmd[k] = 0;
        }
}

void plant_drives_update(plant_drives *d)
{
    for (int k = 0; k < d->dof; ++k) {
        irb140_drive_sm_fault_reaction_done(&d->sm[k]); /* brake engaged: reaction complete */
        d->brake[k] = !irb140_drive_sm_torque_enabled(&d->sm[k]);
    }
}

/* One evaluation of joint i's loop at (q, q̇) for dt: the current command; over-current
   (a command above twice the limit) faults the drive. */
static void loop_tick(plant_drives *d, int i, double q, double qd, double dt)
{
    const irb140_drive_params *p = &d->profile.joint[i];
    const double tau = irb140_drive_loop_step(&d->gains[i], &d->setpoint[i], &d->loop[i], q, qd, dt);
    const double cur = irb140_drive_current_of_torque(p, tau);
    ++d->loop_ticks;
    if (p->current_limit > 0 && fabs(cur) > 2.0 * p->current_limit) {
        plant_drives_fault(d, i, IRB140_EMCY_OVER_CURRENT);
        return;
    }
    d->i_cmd[i] = cur;
}

/* The current loop over dt toward the command; motor torque and friction at q̇. */
static double motor_minus_friction(plant_drives *d, int i, double qd, double dt)
{
    const irb140_drive_params *p = &d->profile.joint[i];
    const double cmd = irb140_drive_sm_torque_enabled(&d->sm[i]) ? d->i_cmd[i] : 0.0;
    irb140_drive_current_step(p, &d->dv[i], cmd, dt);
    d->over_limit[i] |= d->dv[i].limited;
    d->tau_motor[i] = irb140_drive_torque_of_current(p, d->dv[i].current);
    d->friction[i] = irb140_drive_friction_tanh(p, qd);
    return d->tau_motor[i] - d->friction[i];
}

/*
 * The loop sub-stepped n = h/T_d times inside one ODE step of h, on the motor side: the joint
 * as a single inertia J = M_ii(q) + A_i under its motor torque, friction and the rest of the
 * arm's torque τ_rest (held over the step, from the last step: τ_applied − J·Δq̇/h), semi-
 * implicit Euler; the ODE step gets the mean torque (the same impulse).
 */
static double sub_step_motor(plant_drives *d, int i, double q, double qd, double h, double J)
{
    const int n = (int)lround(h / d->loop_dt[i]);
    const double dt = h / n;
    double qs = q, vs = qd, sum = 0.0;
    for (int k = 0; k < n; ++k) {
        loop_tick(d, i, qs, vs, dt);
        const double tau = motor_minus_friction(d, i, vs, dt);
        sum += tau;
        vs += (tau - d->tau_rest[i]) / J * dt;
        qs += vs * dt;
    }
    return sum / n;
}

/* τ_rest from the last ODE step, for the motor-side sub-steps. */
static void rest_torques(plant_drives *d, const double *qd, const double *J)
{
    for (int i = 0; i < d->dof; ++i)
        d->tau_rest[i] = d->h_last > 0 ? d->tau_applied[i] - J[i] * (qd[i] - d->qd_start[i]) / d->h_last : d->tau_applied[i];
}

/* J_i = M_ii(q) + A_i when a loop is sub-stepped in this step, else 0. */
static int effective_inertias(plant_drives *d, const double *q, double h, double *J)
{
    int any = 0;
    for (int i = 0; i < d->dof; ++i) any |= d->loop_on[i] && h >= d->loop_dt[i] * (1 - 1e-9);
    if (!any) return 0;
    double M[IRB140_MAX_DOF * IRB140_MAX_DOF];
    irb140_crba(d->model, &d->data, q, M);
    for (int i = 0; i < d->dof; ++i) J[i] = M[i * d->dof + i] + d->armature[i];
    return 1;
}

void plant_drives_torques(plant_drives *d, const double *q, const double *qd, double dt, double *tau)
{
    double J[IRB140_MAX_DOF] = {0};
    if (effective_inertias(d, q, dt, J)) rest_torques(d, qd, J);
    for (int i = 0; i < d->dof; ++i) {
        const int loop = d->loop_on[i] && irb140_drive_sm_torque_enabled(&d->sm[i]);
        if (loop && dt >= d->loop_dt[i] * (1 - 1e-9)) {
            tau[i] = sub_step_motor(d, i, q[i], qd[i], dt, J[i]);
            continue;
        }
        /* a drive period starts within this step: tick at its start (exact when h divides T_d) */
        if (loop && d->loop_clock[i] < dt * (1 - 1e-9)) {
            loop_tick(d, i, q[i], qd[i], d->loop_dt[i]);
            d->loop_clock[i] += d->loop_dt[i];
        }
        if (loop) d->loop_clock[i] -= dt;
        tau[i] = motor_minus_friction(d, i, qd[i], dt);
    }
    memcpy(d->tau_applied, tau, sizeof(double) * (size_t)d->dof);
    memcpy(d->qd_start, qd, sizeof(double) * (size_t)d->dof);
    d->h_last = dt;
}

int plant_drives_feedback(plant_drives *d, int i, double q, double qd, uint8_t counter,
                          irb140_drive_feedback *fb)
{
    const irb140_drive_params *p = &d->profile.joint[i];
    memset(fb, 0, sizeof *fb);
    if (irb140_drive_encoder_of_position(p, q, &fb->position)) return IRB140_E_RANGE;
    if (irb140_drive_encoder_of_velocity(p, qd, &fb->velocity)) return IRB140_E_RANGE;
    double meas = irb140_drive_current_measured(p, &d->dv[i]);
    if (fabs(meas) > IRB140_CURRENT_MAX) meas = copysign(IRB140_CURRENT_MAX, meas); /* sensor saturates */
    fb->current = meas;
    fb->sync_counter = counter;
    uint16_t sw = irb140_drive_sm_statusword(&d->sm[i]) | IRB140_SW_REMOTE;
    if (d->brake[i]) sw |= IRB140_SW_BRAKE;
    if (d->over_limit[i]) sw |= IRB140_SW_INTERNAL_LIMIT;
    if (d->sm[i].fault_code == IRB140_EMCY_SYNC_LOST) sw |= IRB140_SW_SYNC_LOST;
    fb->statusword = sw;
    if (d->sm[i].fault_code) {
        fb->error_register = IRB140_ER_GENERIC;
        if (d->sm[i].fault_code == IRB140_EMCY_OVER_CURRENT) fb->error_register |= IRB140_ER_CURRENT;
        if (d->sm[i].fault_code == IRB140_EMCY_SYNC_LOST) fb->error_register |= IRB140_ER_COMMUNICATION;
    }
    d->over_limit[i] = 0;
    return 0;
}
