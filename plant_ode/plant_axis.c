/* One joint drive as a CiA 402 servo drive (plant_axis.h). */
#include <math.h>
#include <string.h>
#include "irb140/drive/drive_protocol.h"
#include "plant_axis.h"

#define TWO_PI 6.28318530717958647692

/* 0x60C2 = value · 10^index s for the period (value 1..255). */
static void interpolation_period(irb140_cia402_objects *o, double period)
{
    int index = 0;
    double v = period;
    /* the smallest index whose value is whole (1 ms: 1 · 10^-3), at most 255 */
    while (v * 10.0 <= 255.0 && (v < 1.0 || fabs(v - nearbyint(v)) > 1e-6 * v)) v *= 10.0, --index;
    while (v > 255.0) v /= 10.0, ++index;
    o->interpolation_value = (uint8_t)lround(v);
    o->interpolation_index = (int8_t)index;
}

static void scaling(plant_axis *a)
{
    irb140_cia402_objects *o = &a->o;
    const double n = a->p->gear_ratio;
    o->encoder_increments = (uint32_t)a->p->encoder_counts;
    o->encoder_revolutions = 1;
    const int whole = n == floor(n);
    o->gear_motor_revolutions = (uint32_t)lround(whole ? n : n * 1000.0);
    o->gear_shaft_revolutions = whole ? 1u : 1000u;
    o->rated_torque = (uint32_t)lround(a->p->rated_torque * 1000.0);
    o->rated_current = (uint32_t)lround(a->p->rated_torque / a->p->torque_constant * 1000.0);
}

void plant_axis_init(plant_axis *a, plant_drives *d, int joint, const irb140_link *link, double period)
{
    memset(a, 0, sizeof *a);
    irb140_cia402_objects_init(&a->o);
    a->d = d;
    a->joint = joint;
    a->p = &d->profile.joint[joint];
    a->q_min = link->q_min, a->q_max = link->q_max;
    a->period = period;
    a->kp = a->p->position_gain > 0 ? a->p->position_gain : PLANT_AXIS_DEFAULT_POSITION_GAIN;
    a->kv = a->p->velocity_gain;
    a->ti = a->p->velocity_integral_time;
    scaling(a);
    /* 0x6072: the model's torque limit, so that the drive never clips what the arm can take */
    const double max = link->tau_max / (a->p->gear_ratio * a->p->rated_torque) * 1e3;
    a->o.max_torque = (uint16_t)fmin(32767.0, fmax(1.0, floor(max)));
    interpolation_period(&a->o, period);
    a->o.statusword = irb140_drive_sm_statusword(&d->sm[joint]) | IRB140_402_SW_REMOTE;
}

double plant_axis_rad_of_inc(const plant_axis *a, double inc)
{
    return inc * TWO_PI / (a->p->encoder_counts * a->p->gear_ratio);
}

double plant_axis_joint_torque_of_permille(const plant_axis *a, double permille)
{
    return a->p->gear_ratio * permille * 1e-3 * a->p->rated_torque;
}

static irb140_drive_sm *sm_of(plant_axis *a) { return &a->d->sm[a->joint]; }

void plant_axis_controlword(plant_axis *a)
{
    irb140_drive_sm *sm = sm_of(a);
    const irb140_drive_state before = sm->state;
    /* CiA 402 transition 16 (QUICK STOP ACTIVE -> OPERATION ENABLED on enable operation) exists
       only for 0x605A = 5..8; with 0..4 the drive stops and goes to SWITCH ON DISABLED. The
       control word is applied every period: without this a quick stop on the master's
       heartbeat loss (0x6007 = 3) would be undone at once by the last RPDO's 0x000F. */
    if (before == IRB140_DS_QUICK_STOP_ACTIVE && a->o.quick_stop_option <= 4 &&
        irb140_drive_command_of(a->o.controlword, sm->last_controlword) == IRB140_DC_ENABLE_OPERATION)
        return;
    irb140_drive_sm_control(sm, a->o.controlword & IRB140_CW_VALID_MASK); /* illegal: state kept */
    if (sm->state == IRB140_DS_OPERATION_ENABLED && before != IRB140_DS_OPERATION_ENABLED) {
        plant_drives_set_loop(a->d, a->joint, 0, NULL, NULL); /* enabling starts the loops afresh */
        a->have_prev = 0;
    }
    if (before == IRB140_DS_FAULT && sm->state != IRB140_DS_FAULT) a->heartbeat_lost = 0;
    plant_drives_update(a->d);
}

/* The mode in effect: 0x6060 when supported, else the last one (0x6061 shows it). */
static int mode_now(plant_axis *a)
{
    const int m = a->o.mode;
    if (m == IRB140_402_MODE_CSP || m == IRB140_402_MODE_CSV || m == IRB140_402_MODE_CST) a->o.mode_display = (int8_t)m;
    return a->o.mode_display;
}

static double interpolation_s(const irb140_cia402_objects *o)
{
    return o->interpolation_value * pow(10.0, o->interpolation_index);
}

static double clamp_torque(plant_axis *a, double tau)
{
    const double max = plant_axis_joint_torque_of_permille(a, a->o.max_torque);
    a->limited = fabs(tau) > max;
    return a->limited ? copysign(max, tau) : tau;
}

/* CSP/CSV/halt: this SYNC's setpoint to the drive's loop (drive_loop.h), joint side. A CSP
   target is the position for the next SYNC: the loop interpolates from the previous target
   (where the axis should be now) to it over 0x60C2. */
static void loop_setpoint(plant_axis *a, int mode, int halted)
{
    const double target = plant_axis_rad_of_inc(a, a->o.target_position);
    irb140_drive_setpoint sp = {.mode = mode == IRB140_402_MODE_CSV ? IRB140_LOOP_VELOCITY : IRB140_LOOP_POSITION,
                                .halted = halted,
                                .q0 = a->have_prev ? a->prev_target : target,
                                .q1 = target,
                                .v = plant_axis_rad_of_inc(a, a->o.target_velocity),
                                .v_off = plant_axis_rad_of_inc(a, a->o.velocity_offset),
                                .tau_off = plant_axis_joint_torque_of_permille(a, a->o.torque_offset),
                                .period = interpolation_s(&a->o)};
    if (mode == IRB140_402_MODE_CSP && !halted) a->prev_target = target, a->have_prev = 1;
    else a->have_prev = 0;
    if (halted) sp.mode = IRB140_LOOP_VELOCITY;
    const irb140_drive_loop_gains g = {a->kp, a->kv, a->ti, plant_axis_joint_torque_of_permille(a, a->o.max_torque)};
    plant_drives_set_loop(a->d, a->joint, 1, &g, &sp);
}

uint16_t plant_axis_command(plant_axis *a, double q, double qd)
{
    (void)q, (void)qd; /* the loops read the state at their own rate */
    plant_drives *d = a->d;
    if (!irb140_drive_sm_torque_enabled(sm_of(a))) {
        d->i_cmd[a->joint] = 0;
        a->have_prev = 0;
        plant_drives_set_loop(d, a->joint, 0, NULL, NULL);
        return 0;
    }
    const int mode = mode_now(a);
    const int halted = (a->o.controlword & IRB140_402_CW_HALT) != 0;
    a->limited = d->loop_on[a->joint] && d->loop[a->joint].limited;
    if (mode != IRB140_402_MODE_CST || halted) {
        loop_setpoint(a, mode, halted);
        return 0;
    }
    plant_drives_set_loop(d, a->joint, 0, NULL, NULL);
    a->have_prev = 0;
    const double tau = clamp_torque(a, plant_axis_joint_torque_of_permille(a, (double)a->o.target_torque + a->o.torque_offset));
    const double i = irb140_drive_current_of_torque(a->p, tau);
    if (a->p->current_limit > 0 && fabs(i) > 2.0 * a->p->current_limit) {
        plant_drives_fault(d, a->joint, IRB140_EMCY_OVER_CURRENT);
        return IRB140_EMCY_OVER_CURRENT;
    }
    d->i_cmd[a->joint] = i;
    return 0;
}

static int faulted(const irb140_drive_sm *sm)
{
    return sm->state == IRB140_DS_FAULT || sm->state == IRB140_DS_FAULT_REACTION_ACTIVE;
}

/* CSP following error: beyond 0x6065 for more than 0x6066 ms faults (0x8611). */
static uint16_t following_error(plant_axis *a, int32_t actual)
{
    const irb140_drive_sm *sm = sm_of(a);
    const int on = a->o.following_error_window != 0xFFFFFFFFu && a->o.mode_display == IRB140_402_MODE_CSP &&
                   sm->state == IRB140_DS_OPERATION_ENABLED;
    const double err = fabs((double)a->o.target_position - (double)actual);
    if (!on || err <= (double)a->o.following_error_window) { a->fe_time = 0; return 0; }
    a->fe_time += a->period;
    if (a->fe_time * 1e3 <= (double)a->o.following_error_timeout + 1e-9) return 0;
    plant_drives_fault(a->d, a->joint, IRB140_CO_EMCY_FOLLOWING_ERROR);
    return IRB140_CO_EMCY_FOLLOWING_ERROR;
}

static uint16_t statusword(plant_axis *a, double qd)
{
    const plant_drives *d = a->d;
    const irb140_drive_sm *sm = &d->sm[a->joint];
    uint16_t sw = irb140_drive_sm_statusword(sm) | IRB140_402_SW_REMOTE;
    const int enabled = sm->state == IRB140_DS_OPERATION_ENABLED;
    const int halted = (a->o.controlword & IRB140_402_CW_HALT) != 0;
    if (d->brake[a->joint]) sw |= IRB140_402_SW_BRAKE_ENGAGED;
    if (a->fe_time > 0) sw |= IRB140_402_SW_WARNING;
    if (halted && fabs(qd) < PLANT_AXIS_STOPPED) sw |= IRB140_402_SW_TARGET_REACHED;
    if (a->limited || a->position_limit || d->over_limit[a->joint]) sw |= IRB140_402_SW_INTERNAL_LIMIT;
    if (enabled && !halted) sw |= IRB140_402_SW_FOLLOWS_TARGET;
    if (a->fe_time > 0 && a->o.mode_display == IRB140_402_MODE_CSP) sw |= IRB140_402_SW_FOLLOWING_ERROR;
    if (sm->fault_code == IRB140_CO_EMCY_FOLLOWING_ERROR) sw |= IRB140_402_SW_FOLLOWING_ERROR;
    if (a->heartbeat_lost) sw |= IRB140_402_SW_SYNC_MISSED;
    return sw;
}

static void actual_values(plant_axis *a, double q, double qd)
{
    plant_drives *d = a->d;
    int32_t c = 0;
    if (irb140_drive_encoder_of_position(a->p, q, &c) == 0) a->o.position_actual = c;
    if (irb140_drive_encoder_of_velocity(a->p, qd, &c) == 0) a->o.velocity_actual = c;
    /* 6077h from the measured current, as a drive knows it: the actual one plus the sensor's
       noise and quantisation (drive.h); the ground truth keeps the actual */
    const double i_measured = irb140_drive_current_measured(a->p, &d->dv[a->joint]);
    const double pm = a->p->torque_constant * i_measured / a->p->rated_torque * 1e3; /* motor side */
    a->o.torque_actual = (int16_t)lround(fmax(-32767.0, fmin(32767.0, pm)));
    a->o.current_actual = a->o.torque_actual; /* 0x6075 is the rated torque's current */
}

uint16_t plant_axis_feedback(plant_axis *a, double q, double qd)
{
    irb140_drive_sm *sm = sm_of(a);
    uint16_t code = 0;
    mode_now(a); /* 0x6061 shows a new 0x6060 at once, enabled or not */
    actual_values(a, q, qd);
    a->position_limit = q < a->q_min || q > a->q_max;
    if (!faulted(sm) && a->position_limit) {
        plant_drives_fault(a->d, a->joint, IRB140_CO_EMCY_POSITION_LIMIT);
        code = IRB140_CO_EMCY_POSITION_LIMIT;
    }
    if (!code) code = following_error(a, a->o.position_actual);
    /* quick stop with 0x605A 0..3: stopped (the brake holds), then SWITCH ON DISABLED */
    if (sm->state == IRB140_DS_QUICK_STOP_ACTIVE && a->o.quick_stop_option <= 3 && fabs(qd) < PLANT_AXIS_STOPPED)
        sm->state = IRB140_DS_SWITCH_ON_DISABLED;
    plant_drives_update(a->d);
    a->o.error_code = sm->fault_code;
    a->o.statusword = statusword(a, qd);
    a->d->over_limit[a->joint] = 0;
    return code;
}

uint16_t plant_axis_connection_lost(plant_axis *a)
{
    irb140_drive_sm *sm = sm_of(a);
    a->heartbeat_lost = 1;
    uint16_t code = 0;
    switch (a->o.abort_connection_option) {
    case IRB140_402_ABORT_FAULT:
        plant_drives_fault(a->d, a->joint, IRB140_CO_EMCY_HEARTBEAT);
        code = IRB140_CO_EMCY_HEARTBEAT;
        break;
    case IRB140_402_ABORT_DISABLE_VOLTAGE:
        if (!faulted(sm)) sm->state = IRB140_DS_SWITCH_ON_DISABLED;
        break;
    case IRB140_402_ABORT_QUICK_STOP:
        if (sm->state == IRB140_DS_OPERATION_ENABLED) sm->state = IRB140_DS_QUICK_STOP_ACTIVE;
        break;
    default: break;
    }
    plant_drives_update(a->d);
    a->o.statusword = statusword(a, 0.0);
    return code;
}
