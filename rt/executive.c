#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include "executive.h"
#include "exec_feedforward.h"

void rt_exec_params_default(rt_exec_params *p)
{
    memset(p, 0, sizeof *p);
    p->rate_hz = 1000.0;
    p->feedback_fraction = 0.5;
    p->lockstep_timeout_us = 200000;
    p->missing_limit = 3;
    p->enable_timeout_cycles = 500;
    p->start_tolerance = 0.05;
    p->velocity_fault_scale = 1.2;
    p->move_to_start_speed = 0.2;
    p->move_accel = 0.25;
    p->move_jerk = 10.0;
    p->telemetry_every = 1;
}

static int64_t realtime_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* Statistics of a new run of the program: one row per move. */
static int account_reset(rt_executive *ex)
{
    const int moves = ex->traj->count > 0 ? ex->traj->seg[ex->traj->count - 1].move + 1 : 0;
    memset(ex->move_stalls, 0, sizeof ex->move_stalls);
    return irb140_account_init(&ex->account, ex->model->dof, &ex->run_stats, ex->move_stats,
                               moves < RT_EXEC_MAX_MOVES ? moves : RT_EXEC_MAX_MOVES);
}

int rt_exec_init(rt_executive *ex, const irb140_model *model, const irb140_trajectory *traj,
              const irb140_controller_config cfg_by_type[4], int controller, const rt_exec_params *p,
              rt_drive_bus *bus, rt_spsc_ring *commands, rt_spsc_ring *replies, rt_spsc_ring *records)
{
    if (controller < IRB140_CTRL_CTC || controller > IRB140_CTRL_PDG) return IRB140_E_INVAL;
    if (!(p->rate_hz > 0.0) || !traj || !traj->checked) return IRB140_E_INVAL;
    memset(ex, 0, sizeof *ex);
    ex->model = model;
    ex->recorded_state = -1;
    ex->traj = traj;
    for (int k = 0; k < 4; ++k) ex->cfg[k] = cfg_by_type[k];
    ex->controller = controller;
    ex->p = *p;
    ex->dt = 1.0 / p->rate_hz;
    ex->bus = bus;
    bus->ref_q = ex->target_q; /* CSP drives take the position of the next SYNC, CSV this cycle's velocity */
    bus->ref_qd = ex->ref.qd;
    ex->commands = commands;
    ex->replies = replies;
    ex->records = records;
    irb140_trajectory_cursor_reset(&ex->cursor);
    irb140_trajectory_cursor_reset(&ex->target_cursor);
    rt_lifecycle_init(&ex->lc);
    rt_lifecycle_apply(&ex->lc, RT_LC_EV_CONFIGURED, NULL, NULL);
    return account_reset(ex);
}

static void reply(rt_executive *ex, const rt_exec_command *cmd, int accepted, const char *reason)
{
    rt_exec_reply r;
    memset(&r, 0, sizeof r);
    r.seq = cmd->seq;
    r.kind = cmd->kind;
    r.accepted = accepted;
    if (reason) snprintf(r.reason, sizeof r.reason, "%s", reason);
    if (accepted)
        ex->commands_accepted++;
    else
        ex->commands_rejected++;
    if (ex->replies) rt_spsc_ring_push(ex->replies, &r);
}

static void enter_fault(rt_executive *ex, const char *reason)
{
    rt_lifecycle_apply(&ex->lc, RT_LC_EV_FAULT, reason, NULL);
    ex->online = ex->move_to_start = 0;
}

/* The state the controller sees this cycle. A drive whose feedback is missing this cycle has its last
   state carried forward by its velocity: the stale position alone would read as a tracking
   error of q̇·dt per missed cycle, and the controller would answer it with a kick of Kp·q̇·dt. */
static void measured(const rt_executive *ex, double *q, double *qd)
{
    for (int i = 0; i < ex->model->dof; ++i) {
        const rt_drive_bus_joint *j = &ex->bus->joint[i];
        q[i] = j->q;
        qd[i] = j->qd;
        if (j->ever && j->position_age > 0) q[i] += j->qd * ex->dt * (double)j->position_age;
    }
}

static void hold_here(rt_executive *ex)
{
    double q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF];
    measured(ex, q, qd);
    memset(&ex->hold, 0, sizeof ex->hold);
    memcpy(ex->hold.q, q, sizeof q);
}

/* Drives whose state is known: they have reported, and not been silent for the missing limit.
   A frame late by a cycle or two leaves the last state standing, as the safety check does. */
static int drives_reporting(const rt_executive *ex)
{
    int n = 0;
    for (int i = 0; i < ex->model->dof; ++i)
        if (ex->bus->joint[i].ever && ex->bus->joint[i].missing < ex->p.missing_limit) ++n;
    return n;
}

static void do_start(rt_executive *ex, const rt_exec_command *cmd)
{
    const char *why = NULL;
    if (ex->lc.state != RT_LC_ACTIVE) {
        rt_lifecycle probe = ex->lc; /* the lifecycle says why START is illegal here */
        rt_lifecycle_apply(&probe, RT_LC_EV_START, NULL, &why);
        reply(ex, cmd, 0, why);
        return;
    }
    if (ex->enabling || ex->online) {
        reply(ex, cmd, 0, ex->enabling ? "drives are still being enabled"
                          : ex->move_to_start ? "a move to the start is running" : "a joint move is running");
        return;
    }
    const double *q0 = ex->traj->seg[0].q0;
    double q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF];
    measured(ex, q, qd);
    for (int i = 0; i < ex->model->dof; ++i) {
        double d = fabs(q[i] - q0[i]);
        if (d > ex->p.start_tolerance) {
            char msg[160];
            snprintf(msg, sizeof msg,
                     "joint %d is %ld mrad from the program's start (tolerance %ld mrad): send MOVE_TO_START first",
                     i + 1, (long)(d * 1000.0), (long)(ex->p.start_tolerance * 1000.0));
            reply(ex, cmd, 0, msg);
            return;
        }
    }
    if (rt_lifecycle_apply(&ex->lc, RT_LC_EV_START, NULL, &why) != 0) {
        reply(ex, cmd, 0, why);
        return;
    }
    ex->prog_cycles = 0;
    ex->t_prog = 0.0;
    irb140_trajectory_cursor_reset(&ex->cursor);
    irb140_trajectory_cursor_reset(&ex->target_cursor);
    account_reset(ex);
    reply(ex, cmd, 1, NULL);
}

/* The reference state this cycle would command: the running online move's, the program's
   (at t_prog), or the hold. A new online move starts from it, so it continues smoothly. */
static int reference_now(rt_executive *ex, double *q, double *qd, double *qdd)
{
    const int n = ex->model->dof;
    if (ex->online) {
        irb140_online_move_eval(&ex->om, (double)ex->om_cycles * ex->dt, q, qd, qdd);
    } else if (ex->lc.running) {
        const int rc = irb140_trajectory_sample(ex->traj, ex->model, &ex->data, ex->t_prog, &ex->cursor, &ex->sample);
        if (rc) return rc;
        memcpy(q, ex->sample.q, (size_t)n * sizeof *q);
        memcpy(qd, ex->sample.qd, (size_t)n * sizeof *qd);
        memcpy(qdd, ex->sample.qdd, (size_t)n * sizeof *qdd);
    } else {
        memcpy(q, ex->hold.q, (size_t)n * sizeof *q);
        memcpy(qd, ex->hold.qd, (size_t)n * sizeof *qd);
        memcpy(qdd, ex->hold.qdd, (size_t)n * sizeof *qdd);
    }
    return 0;
}

/*
 * Plan the online move from the reference state to target (NULL: a stop to rest). Limits:
 * move_to_start_speed·qd_max, move_accel·qdd_max, move_jerk·a_max, widened to take in a
 * start state beyond them (a program at full speed must still be able to stop): the move
 * then never exceeds the larger of the limit and the start.
 */
static int plan_online(rt_executive *ex, const double *target, char *why, size_t size)
{
    const int n = ex->model->dof;
    double q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF], qdd[IRB140_MAX_DOF];
    irb140_online_limits lim[IRB140_MAX_DOF];
    irb140_online_move next; /* the running move stays until this one is accepted */
    int rc = reference_now(ex, q, qd, qdd);
    for (int i = 0; i < n && rc == 0; ++i) {
        const irb140_link *l = &ex->model->link[i];
        lim[i].a_max = fmax(ex->p.move_accel * l->qdd_max, fabs(qdd[i]) * (1.0 + 1e-9));
        lim[i].j_max = ex->p.move_jerk * lim[i].a_max;
        const double vr = fabs(qd[i] + qdd[i] * fabs(qdd[i]) / (2.0 * lim[i].j_max));
        lim[i].v_max = fmax(ex->p.move_to_start_speed * l->qd_max, fmax(fabs(qd[i]), vr) * (1.0 + 1e-9));
    }
    irb140_error err;
    memset(&err, 0, sizeof err);
    if (rc == 0)
        rc = target ? irb140_online_move_plan(&next, n, q, qd, qdd, target, lim, &err)
                    : irb140_online_move_stop(&next, n, q, qd, qdd, lim, &err);
    if (rc) {
        snprintf(why, size, "joint move refused: %.16s: %.110s", err.key,
                 err.message[0] ? err.message : irb140_strerror(rc));
        return rc;
    }
    for (int i = 0; i < n; ++i) { /* a moving start may overshoot its target: stay in range */
        double lo, hi;
        irb140_online_move_range(&next, i, &lo, &hi);
        if (lo < ex->model->link[i].q_min || hi > ex->model->link[i].q_max) {
            snprintf(why, size, "joint move refused: joint %d would reach [%ld, %ld] mrad, outside [%ld, %ld] mrad",
                     i + 1, (long)(lo * 1000), (long)(hi * 1000), (long)(ex->model->link[i].q_min * 1000),
                     (long)(ex->model->link[i].q_max * 1000));
            return IRB140_E_JOINT_LIMIT;
        }
    }
    ex->om = next;
    ex->online = 1;
    ex->om_cycles = 0;
    return 0;
}

/* MOVE_TO_START and MOVE_JOINTS: an online move to the start or to cmd->q, from the current
   reference state (a running online move is retargeted). */
static void do_move(rt_executive *ex, const rt_exec_command *cmd)
{
    if (ex->lc.state != RT_LC_ACTIVE || ex->lc.running || ex->enabling) {
        reply(ex, cmd, 0, ex->lc.running ? "a program is running" : "not active with the drives enabled");
        return;
    }
    const int to_start = cmd->kind == RT_EXEC_CMD_MOVE_TO_START;
    char why[160];
    if (plan_online(ex, to_start ? ex->traj->seg[0].q0 : cmd->q, why, sizeof why) != 0) {
        reply(ex, cmd, 0, why);
        return;
    }
    ex->move_to_start = to_start;
    if (to_start) {
        ex->moves_to_start++;
        ex->mts_duration = ex->om.T;
    }
    reply(ex, cmd, 1, NULL);
}

/* STOP: a running program or online move decelerates, jerk-limited, to rest; a hold stays. */
static void do_stop(rt_executive *ex, const rt_exec_command *cmd)
{
    if (ex->lc.state != RT_LC_ACTIVE || ex->enabling) {
        reply(ex, cmd, 0, "not active with the drives enabled");
        return;
    }
    char why[160];
    if ((ex->online || ex->lc.running) && plan_online(ex, NULL, why, sizeof why) != 0) {
        reply(ex, cmd, 0, why);
        return;
    }
    if (ex->lc.running) rt_lifecycle_apply(&ex->lc, RT_LC_EV_PROGRAM_DONE, NULL, NULL);
    ex->move_to_start = 0;
    reply(ex, cmd, 1, NULL);
}

void rt_exec_apply_command(rt_executive *ex, const rt_exec_command *cmd)
{
    const char *why = NULL;
    double q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF];
    measured(ex, q, qd);
    switch (cmd->kind) {
    case RT_EXEC_CMD_ACTIVATE:
        if (ex->lc.state == RT_LC_INACTIVE && drives_reporting(ex) < ex->model->dof) {
            reply(ex, cmd, 0, "not every drive has sent feedback: the state is unknown");
            return;
        }
        if (rt_lifecycle_apply(&ex->lc, RT_LC_EV_ACTIVATE, NULL, &why) != 0) break;
        hold_here(ex);
        ex->enabling = 1;
        irb140_controller_init(&ex->cfg[ex->controller], &ex->cst, ex->model, &ex->data, q, qd, &ex->hold);
        irb140_feedforward_reset(&ex->ffst);
        reply(ex, cmd, 1, NULL);
        return;
    case RT_EXEC_CMD_DEACTIVATE:
        if (rt_lifecycle_apply(&ex->lc, RT_LC_EV_DEACTIVATE, NULL, &why) != 0) break;
        ex->enabling = 0;
        ex->online = ex->move_to_start = 0;
        reply(ex, cmd, 1, NULL);
        return;
    case RT_EXEC_CMD_START:
        do_start(ex, cmd);
        return;
    case RT_EXEC_CMD_MOVE_TO_START:
    case RT_EXEC_CMD_MOVE_JOINTS:
        do_move(ex, cmd);
        return;
    case RT_EXEC_CMD_STOP:
        do_stop(ex, cmd);
        return;
    case RT_EXEC_CMD_SWITCH_CONTROLLER:
    case RT_EXEC_CMD_SET_GAINS: {
        const int type = cmd->controller;
        if (type < IRB140_CTRL_CTC || type > IRB140_CTRL_PDG) {
            why = "unknown controller";
            break;
        }
        if (cmd->kind == RT_EXEC_CMD_SET_GAINS) ex->cfg[type] = cmd->cfg;
        if (ex->lc.state == RT_LC_ACTIVE && (type != ex->controller || cmd->kind == RT_EXEC_CMD_SET_GAINS))
            irb140_controller_switch(&ex->cfg[type], &ex->cst, ex->model, &ex->data, q, qd, &ex->ref);
        if (cmd->kind == RT_EXEC_CMD_SWITCH_CONTROLLER || type == ex->controller) ex->controller = type;
        reply(ex, cmd, 1, NULL);
        return;
    }
    case RT_EXEC_CMD_QUICK_STOP:
        if (rt_lifecycle_apply(&ex->lc, RT_LC_EV_QUICK_STOP, "quick stop commanded", &why) != 0) break;
        ex->online = ex->move_to_start = 0;
        reply(ex, cmd, 1, NULL);
        return;
    case RT_EXEC_CMD_RESET:
        if (rt_lifecycle_apply(&ex->lc, RT_LC_EV_RESET, NULL, &why) != 0) break;
        for (int i = 0; i < ex->model->dof; ++i) ex->bus->joint[i].emcy_code = 0;
        reply(ex, cmd, 1, NULL);
        return;
    default:
        why = "unknown command";
        break;
    }
    reply(ex, cmd, 0, why);
}

void rt_exec_skip_cycles(rt_executive *ex, int64_t cycles)
{
    if (ex->lc.state == RT_LC_ACTIVE && ex->lc.running) {
        ex->prog_cycles += cycles;
        ex->t_prog = (double)ex->prog_cycles * ex->dt;
    }
    if (ex->online) ex->om_cycles += cycles;
}

void rt_exec_request_disable(rt_executive *ex)
{
    if (ex->lc.state == RT_LC_ACTIVE) rt_lifecycle_apply(&ex->lc, RT_LC_EV_DEACTIVATE, NULL, NULL);
    ex->enabling = 0;
    ex->online = ex->move_to_start = 0;
}

/* The documented safety checks; returns 0 or writes a reason and returns 1. */
static int safety_violation(rt_executive *ex, char *why, size_t size)
{
    const irb140_model *m = ex->model;
    if (ex->bus->comm_fault[0]) { /* the CANopen master's: EMCY, heartbeat, error-passive, bus-off (node or bus named) */
        snprintf(why, size, "%s", ex->bus->comm_fault);
        return 1;
    }
    if (ex->bus->count.bus_off) {
        snprintf(why, size, "CAN bus-off");
        return 1;
    }
    for (int i = 0; i < m->dof; ++i) {
        const rt_drive_bus_joint *j = &ex->bus->joint[i];
        if (j->missing >= ex->p.missing_limit) {
            snprintf(why, size, "drive %d: no feedback for %d consecutive cycles", i + 1, j->missing);
            return 1;
        }
        if (j->emcy_new) {
            snprintf(why, size, "drive %d: emergency 0x%04x (%s)", i + 1, j->emcy_code,
                     irb140_drive_emcy_name(j->emcy_code));
            return 1;
        }
        irb140_drive_state s = irb140_drive_state_of_statusword(j->statusword);
        if (j->ever && (s == IRB140_DS_FAULT || s == IRB140_DS_FAULT_REACTION_ACTIVE)) {
            snprintf(why, size, "drive %d in %s", i + 1, irb140_drive_state_name(s));
            return 1;
        }
        if (!isfinite(j->q) || j->q < m->link[i].q_min || j->q > m->link[i].q_max) {
            snprintf(why, size, "joint %d at %ld mrad is past its range [%ld, %ld] mrad", i + 1,
                     isfinite(j->q) ? (long)(j->q * 1000) : 0L, (long)(m->link[i].q_min * 1000),
                     (long)(m->link[i].q_max * 1000));
            return 1;
        }
        if (!isfinite(j->qd) || fabs(j->qd) > ex->p.velocity_fault_scale * m->link[i].qd_max) {
            snprintf(why, size, "joint %d velocity %ld mrad/s exceeds %ld mrad/s", i + 1,
                     isfinite(j->qd) ? (long)(j->qd * 1000) : 0L,
                     (long)(ex->p.velocity_fault_scale * m->link[i].qd_max * 1000));
            return 1;
        }
    }
    return 0;
}

/* The online move at om_cycles·dt; at its end its target is held. */
static void online_reference(rt_executive *ex)
{
    const double t = (double)ex->om_cycles * ex->dt;
    irb140_online_move_eval(&ex->om, t, ex->ref.q, ex->ref.qd, ex->ref.qdd);
    ex->om_cycles++;
    if ((double)ex->om_cycles * ex->dt > ex->om.T + 0.5 * ex->dt) {
        ex->online = ex->move_to_start = 0;
        memset(&ex->hold, 0, sizeof ex->hold);
        memcpy(ex->hold.q, ex->om.pf, (size_t)ex->model->dof * sizeof ex->hold.q[0]);
    }
}

/* The position for the next SYNC, dt on: the program's (at most its end), the online move's
   (its next cycle, already counted), else the held one. */
static int next_target(rt_executive *ex, int was_running, int was_online)
{
    const size_t n = (size_t)ex->model->dof * sizeof ex->target_q[0];
    if (was_running) {
        const double t = fmin(ex->t_prog + ex->dt, ex->traj->duration);
        int rc = irb140_trajectory_sample(ex->traj, ex->model, &ex->data, t, &ex->target_cursor, &ex->target_sample);
        if (rc) return rc;
        memcpy(ex->target_q, ex->target_sample.q, n);
    } else if (was_online && ex->online) {
        double qd[IRB140_MAX_DOF], qdd[IRB140_MAX_DOF];
        irb140_online_move_eval(&ex->om, (double)ex->om_cycles * ex->dt, ex->target_q, qd, qdd);
    } else if (was_online) {
        memcpy(ex->target_q, ex->hold.q, n);
    } else {
        memcpy(ex->target_q, ex->ref.q, n);
    }
    return 0;
}

/* The reference of this cycle while ACTIVE; fills the Cartesian part of the record. */
static int update_reference(rt_executive *ex)
{
    rt_exec_record *r = &ex->rec;
    const int was_online = ex->online && !ex->lc.running;
    r->move = -1;
    if (ex->lc.running) {
        int rc = irb140_trajectory_sample(ex->traj, ex->model, &ex->data, ex->t_prog, &ex->cursor, &ex->sample);
        if (rc) return rc;
        memcpy(ex->ref.q, ex->sample.q, sizeof ex->ref.q);
        memcpy(ex->ref.qd, ex->sample.qd, sizeof ex->ref.qd);
        memcpy(ex->ref.qdd, ex->sample.qdd, sizeof ex->ref.qdd);
        memcpy(r->pose_des, ex->sample.pose, sizeof r->pose_des);
        r->move = ex->traj->seg[ex->sample.segment].move;
        r->t = ex->t_prog;
    } else if (ex->online) {
        online_reference(ex);
    } else {
        ex->ref = ex->hold;
    }
    return ex->bus->csp_targets ? next_target(ex, ex->lc.running, was_online) : 0;
}

void rt_exec_note_stall(rt_executive *ex, double seconds, int move)
{
    rt_exec_stalls *st = &ex->stalls;
    st->count++;
    st->total += seconds;
    if (seconds > st->longest) {
        st->longest = seconds;
        st->longest_at = (double)ex->cycle / ex->p.rate_hz;
        st->longest_move = move;
    }
    if (move >= 0 && move < RT_EXEC_MAX_MOVES) {
        ex->move_stalls[move].count++;
        ex->move_stalls[move].longest = fmax(ex->move_stalls[move].longest, seconds);
    }
}

/* ---- read ---- */

/* The commands queued by the non-real-time thread. */
static void take_commands(rt_executive *ex)
{
    rt_exec_command cmd;
    while (ex->commands && rt_spsc_ring_pop(ex->commands, &cmd)) rt_exec_apply_command(ex, &cmd);
}

/* What was read, against the safety checks and the enable watchdog (ACTIVE only). */
static void supervise(rt_executive *ex)
{
    char why[160];
    if ((ex->lc.state == RT_LC_ACTIVE) && safety_violation(ex, why, sizeof why)) enter_fault(ex, why);
    if (ex->lc.state == RT_LC_ACTIVE && ex->enabling) {
        if (ex->drives_enabled)
            ex->enabling = 0;
        else if (++ex->enabling > ex->p.enable_timeout_cycles)
            enter_fault(ex, "drives did not reach OPERATION ENABLED in time");
    }
}

/* Feedback frames to joint state and drive status; then commands and supervision.
   *t_read: when the feedback was in (ns, CLOCK_MONOTONIC). */
static int rt_exec_read(rt_executive *ex, int64_t deadline_ns, int64_t *io_ns, int64_t *t_read)
{
    const int fresh = rt_drive_bus_exchange(ex->bus, deadline_ns, io_ns);
    if (fresh < 0) return fresh;
    *t_read = rt_drive_bus_now_ns();
    measured(ex, ex->q, ex->qd);
    ex->drives_enabled = rt_drive_bus_all_enabled(ex->bus);
    take_commands(ex);
    supervise(ex);
    return fresh;
}

/* ---- update ---- */

static void reference_or_fault(rt_executive *ex)
{
    int rc = update_reference(ex);
    if (rc) {
        char why[160];
        snprintf(why, sizeof why, "trajectory sample failed at t = %ld ms: %s", (long)(ex->t_prog * 1000),
                 irb140_strerror(rc));
        enter_fault(ex, why);
    }
}

static void control_or_fault(rt_executive *ex)
{
    const int n = ex->model->dof;
    int rc = ex->p.feedforward ? rt_exec_feedforward(ex)
                               : irb140_controller_step(&ex->cfg[ex->controller], &ex->cst, ex->model, &ex->data,
                                                        ex->q, ex->qd, &ex->ref, ex->dt, ex->tau);
    for (int i = 0; i < n && rc == 0; ++i)
        if (!isfinite(ex->tau[i])) rc = IRB140_E_NONFINITE;
    if (rc) {
        char why[160];
        snprintf(why, sizeof why, "%s step failed: %s", ex->p.feedforward ? "feed-forward" : "controller",
                 irb140_strerror(rc));
        enter_fault(ex, why);
    }
}

/* Program time on by one cycle; at the end the last sample is held. */
static void advance_program(rt_executive *ex)
{
    /* an exact multiple of dt, never a running sum: at the profile's switching instants the
       sample must be the one after the switch, as the offline simulator takes it */
    ex->t_prog = (double)++ex->prog_cycles * ex->dt;
    if (ex->t_prog > ex->traj->duration + 0.5 * ex->dt) {
        memcpy(ex->hold.q, ex->sample.q, sizeof ex->hold.q);
        memset(ex->hold.qd, 0, sizeof ex->hold.qd);
        memset(ex->hold.qdd, 0, sizeof ex->hold.qdd);
        rt_lifecycle_apply(&ex->lc, RT_LC_EV_PROGRAM_DONE, NULL, NULL);
        ex->moves_done++;
    }
}

/* Reference and controller from the joint state; zero torque unless ACTIVE. */
static void rt_exec_update(rt_executive *ex)
{
    rt_exec_record *r = &ex->rec;
    memset(r->pose_des, 0, sizeof r->pose_des);
    r->position_error = r->orientation_error = 0.0;
    r->t = 0.0;
    r->move = -1;
    ex->tracking = 0;
    if (ex->lc.state == RT_LC_ACTIVE) reference_or_fault(ex);
    if (ex->lc.state == RT_LC_ACTIVE) control_or_fault(ex);
    if (ex->lc.state != RT_LC_ACTIVE) memset(ex->tau, 0, sizeof ex->tau);
    if (ex->lc.state == RT_LC_ACTIVE && ex->lc.running) {
        ex->tracking = 1; /* recorded against its move after the write */
        advance_program(ex);
    }
}

/* ---- write ---- */

/* The drives' state machine for the lifecycle state, and the torques. */
static void rt_exec_write(rt_executive *ex)
{
    rt_drive_bus_request req;
    if (ex->lc.state == RT_LC_ACTIVE)
        req = ex->enabling ? RT_DRIVE_BUS_ENABLE : RT_DRIVE_BUS_OPERATE;
    else /* INACTIVE: drives disabled; QUICK_STOP and FAULT: quick stop, the drives brake */
        req = ex->lc.state == RT_LC_INACTIVE ? RT_DRIVE_BUS_DISABLE : RT_DRIVE_BUS_QUICK_STOP;
    if (rt_drive_bus_write(ex->bus, req, ex->cycle, ex->tau) != 0 && ex->lc.state == RT_LC_ACTIVE)
        enter_fault(ex, "a torque command could not be represented in the protocol");
}

/* ---- record ---- */

/* TCP and joint errors of a program sample, and its move's statistics (elsewhere the
   reference is a joint hold or the move to the start: not accounted). */
static void record_tracking(rt_executive *ex)
{
    rt_exec_record *r = &ex->rec;
    if (!ex->tracking) return;
    irb140_account_error err;
    if (irb140_account_tracking_error(ex->model, &ex->data, ex->q, ex->ref.q, r->pose_des, &err) == 0) {
        memcpy(r->pose, err.pose, sizeof r->pose);
        r->position_error = err.position;
        r->orientation_error = err.orientation;
    } else {
        memset(&err, 0, sizeof err);
    }
    if (r->move < 0 || r->move >= RT_EXEC_MAX_MOVES) return;
    const double power = irb140_account_power(ex->model->dof, ex->tau, ex->qd);
    const irb140_account_sample s = {r->t, r->move, &err, ex->tau, ex->cst.saturated, ex->cst.slew_limited,
                                     power, power * ex->dt};
    irb140_account_add(&ex->account, &s);
}

static void record_joints(rt_executive *ex)
{
    rt_exec_record *r = &ex->rec;
    for (int i = 0; i < ex->model->dof; ++i) {
        const rt_drive_bus_joint *j = &ex->bus->joint[i];
        r->q[i] = j->q;
        r->qd[i] = j->qd;
        r->current[i] = j->current;
        r->torque[i] = j->torque;
        r->statusword[i] = j->statusword;
        r->fresh[i] = (uint8_t)j->fresh;
        r->emcy_code[i] = j->emcy_code;
        r->q_des[i] = ex->ref.q[i];
        r->qd_des[i] = ex->ref.qd[i];
        r->qdd_des[i] = ex->ref.qdd[i];
        r->tau_raw[i] = ex->p.feedforward ? ex->tau[i] : ex->cst.tau_cmd[i];
        r->tau_cmd[i] = ex->tau[i];
    }
}

/* Statistics, then the telemetry record to the publisher's ring. */
static void rt_exec_record_cycle(rt_executive *ex)
{
    rt_exec_record *r = &ex->rec;
    record_tracking(ex);
    r->cycle = ex->cycle;
    r->utime = realtime_us();
    r->state = ex->lc.state;
    r->running = ex->lc.running;
    r->controller = ex->controller;
    record_joints(ex);
    memcpy(r->reason, ex->lc.reason, sizeof r->reason);
    r->commands_accepted = ex->commands_accepted;
    r->commands_rejected = ex->commands_rejected;
    r->frames_lost = ex->bus->count.frames_lost;
    r->drives_reporting = drives_reporting(ex);
    r->drives = ex->model->dof;
    r->frames_late = ex->bus->count.frames_late;
    r->frames_bad = ex->bus->count.frames_bad;
    r->saturated = ex->cst.saturated;
    r->slew_limited = ex->cst.slew_limited;
    /* every n-th cycle, and every cycle whose state differs from the last one recorded (a
       state may also change between cycles: rt_exec_request_disable, rt_exec_apply_command) */
    if (ex->records && (ex->cycle % ex->p.telemetry_every == 0 || ex->recorded_state != (int)ex->lc.state)) {
        if (rt_spsc_ring_push(ex->records, r)) ex->recorded_state = (int)ex->lc.state;
    }
    ex->cycle++;
}

int rt_exec_cycle(rt_executive *ex, int64_t deadline_ns, int64_t *io_ns, int64_t *compute_ns)
{
    int64_t t_read = 0;
    const int fresh = rt_exec_read(ex, deadline_ns, io_ns, &t_read);
    if (fresh < 0) return fresh;
    rt_exec_update(ex);
    /* compute: from the feedback to the write (the record's work comes after the write) */
    if (compute_ns) *compute_ns = rt_drive_bus_now_ns() - t_read;
    rt_exec_write(ex);
    rt_exec_record_cycle(ex);
    return fresh;
}
