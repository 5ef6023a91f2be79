/*
 * Trajectories: program → timed segments (build), each segment checked as it is added by the
 * march of trajectory_sampling.c, which also samples the finished trajectory at any time t.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "trajectory/trajectory_internal.h"

#define DEFAULT_ROT_SPEED (500.0 * IRB140_PI / 180.0) /* RAPID speeddata v_ori, rad/s */
#define DEFAULT_DLS 1e-3

void irb140_move_init(irb140_move *mv, int type)
{
    if (!mv) return;
    memset(mv, 0, sizeof *mv);
    mv->type = type;
    mv->profile = IRB140_PROFILE_PULSE;
    mv->normal[2] = 1.0;
}

void irb140_trajectory_cursor_reset(irb140_trajectory_cursor *cur)
{
    if (cur) memset(cur, 0, sizeof *cur);
}

void irb140_program_thesis(irb140_program *prog, int waits)
{
    static const double radius[3] = {0.05, 0.10, 0.15};
    memset(prog, 0, sizeof *prog);
    snprintf(prog->name, sizeof prog->name, "thesis test trajectory");
    prog->start.kind = IRB140_TARGET_JOINTS; /* home: q = 0, TCP (0.515, 0, 0.712) */
    int n = 0;
    for (int c = 0; c < 3; ++c) {
        irb140_move *mv = &prog->move[n++];
        irb140_move_init(mv, IRB140_MOVE_L);
        snprintf(mv->name, sizeof mv->name, "to circle %d", c + 1);
        mv->to.kind = IRB140_TARGET_POSE;
        const double pose[7] = {0.55 + radius[c], 0.0, 0.3, 0.0, 0.0, 1.0, 0.0};
        memcpy(mv->to.pose, pose, sizeof pose);
        mv->duration = 2.0;

        mv = &prog->move[n++];
        irb140_move_init(mv, IRB140_MOVE_CIRCLE);
        snprintf(mv->name, sizeof mv->name, "circle %d", c + 1);
        const double centre[3] = {0.55, 0.0, 0.3};
        memcpy(mv->centre, centre, sizeof centre);
        mv->angle = 2.0 * IRB140_PI;
        mv->duration = 2.0;

        mv = &prog->move[n++];
        irb140_move_init(mv, IRB140_MOVE_L);
        snprintf(mv->name, sizeof mv->name, "home %d", c + 1);
        mv->to.kind = IRB140_TARGET_JOINTS; /* q = 0: (0.515, 0, 0.712), (√2/2, 0, √2/2, 0) */
        mv->duration = 2.0;

        if (waits && c < 2) {
            mv = &prog->move[n++];
            irb140_move_init(mv, IRB140_MOVE_WAIT);
            snprintf(mv->name, sizeof mv->name, "wait %d", c + 1);
            mv->duration = 1.0;
        }
    }
    prog->count = n;
}

/* ---- build ------------------------------------------------------------------------- */

static int build_fail(irb140_trajectory_violation *v, int code, int seg, int move, const irb140_move *mv,
                      const char *limit)
{
    memset(v, 0, sizeof *v);
    v->code = code;
    v->segment = seg;
    v->move = move;
    v->line = mv ? mv->line : 0;
    v->limit = limit;
    if (mv && mv->name[0]) snprintf(v->name, sizeof v->name, "%s", mv->name);
    else snprintf(v->name, sizeof v->name, "moves[%d]", move);
    return code;
}

static int move_error(irb140_trajectory_violation *v, irb140_error *err, const irb140_program *prog,
                      int seg, int i, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 7, 8)))
#endif
    ;

static int move_error(irb140_trajectory_violation *v, irb140_error *err, const irb140_program *prog,
                      int seg, int i, int code, const char *fmt, ...)
{
    const irb140_move *mv = &prog->move[i];
    build_fail(v, code, seg, i, mv, "");
    if (!err) return code;
    char key[32];
    snprintf(key, sizeof key, "moves[%d]", i);
    irb140_internal_set_error(err, code, key, "%s", "");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    err->line = mv->line;
    err->column = 0;
    snprintf(err->file, sizeof err->file, "%s", prog->file);
    return code;
}

/* Pose (position and quaternion) of a target; joints by FK. */
static int target_pose(const irb140_model *m, irb140_data *d, const irb140_target *tg,
                       const double quat_prev[4], double pose[7])
{
    if (tg->kind == IRB140_TARGET_JOINTS) {
        int rc = irb140_fk_pose(m, d, tg->q, pose);
        if (rc) return rc;
    } else if (tg->kind == IRB140_TARGET_POSE) {
        if (!all_finite(tg->pose, 7)) return IRB140_E_NONFINITE;
        const double n = sqrt(tg->pose[3] * tg->pose[3] + tg->pose[4] * tg->pose[4] +
                              tg->pose[5] * tg->pose[5] + tg->pose[6] * tg->pose[6]);
        if (!(n > 1e-12)) return IRB140_E_INVAL;
        for (int i = 0; i < 7; ++i) pose[i] = i < 3 ? tg->pose[i] : tg->pose[i] / n;
    } else {
        return IRB140_E_INVAL;
    }
    if (quat_prev) irb140_quat_make_continuous(pose + 3, quat_prev);
    return IRB140_OK;
}

/* Provisional duration of a time-optimal segment (trajectory.h): slow enough that the march
 * checks its geometry at the usual step (TCP at 0.1 m/s, orientation at 0.5 rad/s, joints at
 * half their qd_max, pulse profile), at least 0.5 s. The timing layer replaces it. */
static double provisional_time(const irb140_model *m, const irb140_segment *seg)
{
    double T = fmax(seg->length / 0.1, seg->rot_angle / 0.5);
    for (int i = 0; i < m->dof; ++i)
        T = fmax(T, fabs(seg->q1[i] - seg->q0[i]) / (0.5 * m->link[i].qd_max));
    return fmax(0.5, 2.0 * T);
}

/* Duration of a moving segment from its speeds (0 when nothing constrains it). */
static double segment_time(const irb140_model *m, const irb140_move *mv, const irb140_segment *seg)
{
    if (mv->type == IRB140_MOVE_FOURIER) return mv->fourier.periods / mv->fourier.frequency;
    if (mv->duration > 0.0) return mv->duration;
    const double f = irb140_time_scaling_peak_factor(mv->profile, mv->accel_fraction, mv->jerk_fraction);
    double T = 0.0;
    if (mv->speed > 0.0) {
        T = fmax(T, f * seg->length / mv->speed);
        const double wr = mv->rot_speed > 0.0 ? mv->rot_speed : DEFAULT_ROT_SPEED;
        T = fmax(T, f * seg->rot_angle / wr);
    } else if (mv->rot_speed > 0.0) {
        T = fmax(T, f * seg->rot_angle / mv->rot_speed);
    }
    if (mv->type == IRB140_MOVE_J) {
        const double js = mv->joint_speed > 0.0 ? fmin(mv->joint_speed, 1.0) : 1.0;
        for (int i = 0; i < m->dof; ++i)
            T = fmax(T, f * fabs(seg->q1[i] - seg->q0[i]) / (js * m->link[i].qd_max));
    }
    return T;
}

/* Start configuration: the given joints, or IK (nearest to q = 0) of the given pose; it must
 * lie inside the joint limits. */
static int start_joints(const irb140_model *m, irb140_data *d, const irb140_program *prog,
                        double q[IRB140_MAX_DOF], irb140_error *err)
{
    if (prog->start.kind == IRB140_TARGET_JOINTS) {
        if (!all_finite(prog->start.q, 6)) return IRB140_E_NONFINITE;
        memcpy(q, prog->start.q, IRB140_MAX_DOF * sizeof *q);
    } else {
        irb140_transform T;
        double pose[7];
        int rc = target_pose(m, d, &prog->start, 0, pose);
        if (!rc) {
            irb140_transform_from_pose(pose, &T);
            const double zero[IRB140_MAX_DOF] = {0};
            rc = irb140_ik_nearest(m, &T, zero, q, 0);
        }
        if (rc) {
            irb140_internal_set_error(err, rc, "start", "start target: %s", irb140_strerror(rc));
            return rc;
        }
    }
    for (int i = 0; i < 6; ++i)
        if (q[i] < m->link[i].q_min || q[i] > m->link[i].q_max) {
            irb140_internal_set_error(err, IRB140_E_JOINT_LIMIT, "start",
                                      "start joint %d = %.6g rad outside [%.6g, %.6g]", i + 1, q[i],
                                      m->link[i].q_min, m->link[i].q_max);
            return IRB140_E_JOINT_LIMIT;
        }
    return IRB140_OK;
}

/* MoveJ geometry: the end joints (given, or IK nearest to q), and the straight line and slerp
 * between the start pose and the FK pose of the end joints. */
static int movej_setup(const irb140_model *m, irb140_data *d, const irb140_move *mv,
                       const double q[IRB140_MAX_DOF], const double pose[7], irb140_segment *seg,
                       const char **what)
{
    double p1[7];
    int rc;
    if (mv->to.kind == IRB140_TARGET_JOINTS) {
        if (!all_finite(mv->to.q, 6)) { *what = "target joints not finite"; return IRB140_E_NONFINITE; }
        memcpy(seg->q1, mv->to.q, IRB140_MAX_DOF * sizeof *q);
    } else {
        irb140_transform T;
        rc = target_pose(m, d, &mv->to, pose + 3, p1);
        if (rc) { *what = "invalid target"; return rc; }
        irb140_transform_from_pose(p1, &T);
        rc = irb140_ik_nearest(m, &T, q, seg->q1, 0);
        if (rc) { *what = "target not reachable inside the joint limits"; return rc; }
    }
    rc = irb140_fk_pose(m, d, seg->q1, p1);
    if (rc) return rc;
    irb140_quat_make_continuous(p1 + 3, pose + 3);
    irb140_internal_line_setup(seg, pose, p1);
    irb140_internal_slerp_setup(seg, pose + 3, p1 + 3);
    return IRB140_OK;
}

/* Geometry of the segment of move mv starting at joints q and pose (path, orientation, or the
 * Fourier series); on failure `what` says why. */
static int segment_geometry(const irb140_model *m, irb140_data *d, const irb140_move *mv,
                            const double q[IRB140_MAX_DOF], const double pose[7],
                            irb140_segment *seg, const char **what)
{
    double p1[7];
    int rc;
    switch (mv->type) {
    case IRB140_MOVE_WAIT:
        irb140_internal_line_setup(seg, pose, pose);
        irb140_internal_slerp_setup(seg, pose + 3, pose + 3);
        if (!(mv->duration > 0.0)) { *what = "WaitTime needs a duration > 0"; return IRB140_E_INVAL; }
        return IRB140_OK;
    case IRB140_MOVE_FOURIER:
        return irb140_internal_fourier_setup(seg, &mv->fourier, m->dof, pose, what);
    case IRB140_MOVE_J:
        return movej_setup(m, d, mv, q, pose, seg, what);
    case IRB140_MOVE_L:
        rc = target_pose(m, d, &mv->to, pose + 3, p1);
        if (rc) { *what = "invalid target"; return rc; }
        irb140_internal_line_setup(seg, pose, p1);
        irb140_internal_slerp_setup(seg, pose + 3, p1 + 3);
        return IRB140_OK;
    case IRB140_MOVE_C:
        rc = target_pose(m, d, &mv->to, pose + 3, p1);
        if (rc) { *what = "invalid target"; return rc; }
        rc = irb140_internal_arc_via_setup(seg, pose, mv->via, p1);
        if (rc) { *what = "start, via and end points do not define a circle"; return rc; }
        irb140_internal_slerp_setup(seg, pose + 3, p1 + 3);
        return IRB140_OK;
    case IRB140_MOVE_CIRCLE:
        rc = irb140_internal_arc_centre_setup(seg, pose, mv->centre, mv->normal, mv->angle);
        if (rc) { *what = "start not in the circle's plane, zero radius or zero angle"; return rc; }
        if (mv->to.kind == IRB140_TARGET_POSE) {
            rc = target_pose(m, d, &mv->to, pose + 3, p1);
            if (rc) { *what = "invalid target orientation"; return rc; }
            irb140_internal_slerp_setup(seg, pose + 3, p1 + 3);
        } else {
            irb140_internal_slerp_setup(seg, pose + 3, pose + 3);
        }
        return IRB140_OK;
    default:
        *what = "unknown move type";
        return IRB140_E_INVAL;
    }
}

/* Segment n of move i: its name, start joints, geometry, duration and time scaling. */
static int segment_setup(const irb140_model *m, irb140_data *d, const irb140_program *prog, int i,
                         int n, const double q[IRB140_MAX_DOF], const double pose[7],
                         irb140_segment *seg, irb140_trajectory_violation *v, irb140_error *err)
{
    const irb140_move *mv = &prog->move[i];
    memset(seg, 0, sizeof *seg);
    seg->type = mv->type;
    seg->move = i;
    seg->line = mv->line;
    if (mv->name[0]) snprintf(seg->name, sizeof seg->name, "%s", mv->name);
    else snprintf(seg->name, sizeof seg->name, "moves[%d]", i);
    memcpy(seg->q0, q, IRB140_MAX_DOF * sizeof *q);
    memcpy(seg->q1, q, IRB140_MAX_DOF * sizeof *q);
    const char *what = "";
    int rc = segment_geometry(m, d, mv, q, pose, seg, &what);
    if (rc) return move_error(v, err, prog, n, i, rc, "%s: %s", seg->name, what);
    if (n >= IRB140_TRAJECTORY_MAX_SEGMENTS) return IRB140_E_RANGE;
    const int plain = mv->type == IRB140_MOVE_WAIT || mv->type == IRB140_MOVE_FOURIER;
    if (mv->max_speed != 0.0) {
        if (plain || !(mv->max_speed > 0.0 && mv->max_speed <= 1.0))
            return move_error(v, err, prog, n, i, IRB140_E_INVAL,
                              "%s: speed max needs a MoveJ, MoveL, MoveC or Circle and a fraction in (0, 1]",
                              seg->name);
        seg->max_speed = mv->max_speed;
        seg->pending = 1;
        seg->T = provisional_time(m, seg);
        return irb140_time_scaling_init(&seg->ts, IRB140_PROFILE_PULSE, seg->T, 0.0, 0.0);
    }
    const double T = mv->type == IRB140_MOVE_WAIT ? mv->duration : segment_time(m, mv, seg);
    if (!(T > 0.0) || !isfinite(T))
        return move_error(v, err, prog, n, i, IRB140_E_INVAL,
                          "%s: needs a duration > 0 or a speed (and a path to move along)", seg->name);
    rc = irb140_time_scaling_init(&seg->ts, plain ? IRB140_PROFILE_PULSE : mv->profile, T,
                                  plain ? 0.0 : mv->accel_fraction, plain ? 0.0 : mv->jerk_fraction);
    if (rc)
        return move_error(v, err, prog, n, i, rc,
                          "%s: invalid profile, or accel/jerk fraction outside (0, 0.5]", seg->name);
    seg->T = T;
    return IRB140_OK;
}

/* The moves one after another: each segment set up from where the previous one ended, then
 * marched (checked); the march's last joints start the next segment. */
static int build_segments(const irb140_model *m, irb140_data *d, const irb140_program *prog,
                          const irb140_trajectory_options *opt, double q[IRB140_MAX_DOF],
                          irb140_trajectory *tr, irb140_trajectory_violation *v, irb140_error *err)
{
    const double dt = opt && opt->check_dt > 0.0 ? opt->check_dt : 1e-3;
    const double lscale = opt && opt->limit_scale > 0.0 ? opt->limit_scale : 1.0;
    double pose[7];
    int rc = irb140_fk_pose(m, d, q, pose);
    if (rc) return rc;
    double t = 0.0;
    int n = 0;
    for (int i = 0; i < prog->count; ++i) {
        if (prog->move[i].type == IRB140_MOVE_WAIT && opt && opt->skip_waits) continue;
        irb140_segment *seg = &tr->seg[n];
        rc = segment_setup(m, d, prog, i, n, q, pose, seg, v, err);
        if (rc) return rc;
        seg->t0 = t;
        tr->count = ++n;
        rc = irb140_internal_march(tr, n - 1, m, d, dt, lscale, q, q, v);
        if (rc) {
            v->move = i;
            irb140_internal_violation_error(v, err);
            if (err) snprintf(err->file, sizeof err->file, "%s", prog->file);
            return rc;
        }
        memcpy(seg->q1, q, IRB140_MAX_DOF * sizeof *q);
        for (int k = 0; k < 3; ++k) pose[k] = seg->p1[k];
        for (int k = 0; k < 4; ++k) pose[3 + k] = seg->quat1[k];
        t += seg->T;
        tr->pending += seg->pending;
    }
    if (n == 0) {
        irb140_internal_set_error(err, IRB140_E_INVAL, "moves", "the program has no moves");
        return IRB140_E_INVAL;
    }
    tr->duration = t;
    return IRB140_OK;
}

int irb140_trajectory_build(const irb140_model *m, const irb140_program *prog,
                            const irb140_trajectory_options *opt, irb140_trajectory *out,
                            irb140_trajectory_violation *viol, irb140_error *err)
{
    irb140_trajectory_violation vlocal;
    irb140_trajectory_violation *v = viol ? viol : &vlocal;
    memset(v, 0, sizeof *v);
    if (!m || !prog || !out || !m->finalized) return IRB140_E_INVAL;
    if (m->dof != 6) {
        irb140_internal_set_error(err, IRB140_E_UNSUPPORTED, "model", "trajectories need a 6-joint arm");
        return IRB140_E_UNSUPPORTED;
    }
    irb140_trajectory tr;
    irb140_data d;
    memset(&tr, 0, sizeof tr);
    tr.dof = m->dof;
    tr.dls.sigma_threshold = opt && opt->dls.sigma_threshold > 0.0 ? opt->dls.sigma_threshold : DEFAULT_DLS;
    tr.dls.lambda_max = opt && opt->dls.lambda_max > 0.0 ? opt->dls.lambda_max : DEFAULT_DLS;
    if (prog->count < 0 || prog->count > IRB140_TRAJECTORY_MAX_SEGMENTS) {
        irb140_internal_set_error(err, IRB140_E_RANGE, "moves", "%d moves, at most %d", prog->count,
                                  IRB140_TRAJECTORY_MAX_SEGMENTS);
        return IRB140_E_RANGE;
    }
    double q[IRB140_MAX_DOF] = {0};
    int rc = start_joints(m, &d, prog, q, err);
    if (!rc) rc = build_segments(m, &d, prog, opt, q, &tr, v, err);
    if (rc) return rc;
    tr.checked = tr.pending == 0;
    *out = tr;
    return IRB140_OK;
}
