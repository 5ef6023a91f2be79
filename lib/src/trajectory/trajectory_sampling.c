/*
 * Sampling, shared by building and checking: segment k at local time tau (Cartesian part,
 * then the joint reference by IK seeded with the cursor), the trajectory at time t, and the
 * march of one segment at a fixed step with every sample checked for reachability, joint
 * range, |q̇| <= qd_max, |q̈| <= qdd_max and branch continuity (|Δq_i| <= 2·qd_max_i·Δt + 1e-6
 * between samples). A failure names the segment, the time, the joint and the limit.
 */
#include <stdio.h>
#include <string.h>
#include "trajectory/trajectory_internal.h"

int irb140_trajectory_segment_at(const irb140_trajectory *tr, double t, int hint)
{
    const int n = tr->count;
    if (n <= 0) return 0;
    if (hint < 0 || hint >= n) hint = 0;
    /* segment k covers [t0_k, t0_{k+1}); the last one extends to +inf, the first to -inf */
#define IN(k) (((k) == 0 || t >= tr->seg[(k)].t0) && ((k) == n - 1 || t < tr->seg[(k) + 1].t0))
    if (IN(hint)) return hint;
    if (hint + 1 < n && IN(hint + 1)) return hint + 1;
    int lo = 0, hi = n - 1;
    while (lo < hi) { /* last k with t0_k <= t */
        const int mid = (lo + hi + 1) / 2;
        if (tr->seg[mid].t0 <= t) lo = mid;
        else hi = mid - 1;
    }
    return lo;
#undef IN
}

/* Cartesian part of a MoveJ, MoveL, MoveC or Circle segment at path parameter s[0..2]. */
static int path_cartesian(const irb140_segment *seg, const irb140_model *m, irb140_data *d,
                          const double quat_prev[4], irb140_trajectory_point *out)
{
    if (seg->type == IRB140_MOVE_J) {
        if (!m || !d) return IRB140_E_INVAL;
        return irb140_internal_movej_eval(seg, m, d, out->s, quat_prev ? quat_prev : seg->quat0, out);
    }
    if (seg->type == IRB140_MOVE_L)
        irb140_internal_line_eval(seg, out->s, out->pose, out->pose_d, out->pose_dd);
    else
        irb140_internal_arc_eval(seg, out->s, out->pose, out->pose_d, out->pose_dd);
    double w[3], dw[3];
    irb140_internal_slerp_eval(seg, out->s, out->pose + 3, out->pose_d + 3, out->pose_dd + 3, w, dw);
    for (int i = 0; i < 3; ++i) {
        out->twist[i] = out->pose_d[i];
        out->twist[3 + i] = w[i];
        out->accel[i] = out->pose_dd[i];
        out->accel[3 + i] = dw[i];
    }
    return IRB140_OK;
}

/* Cartesian part of segment k at local time tau. */
static int cartesian(const irb140_trajectory *tr, int k, const irb140_model *m, irb140_data *d,
                     double tau, const double quat_prev[4], irb140_trajectory_point *out)
{
    const irb140_segment *seg = &tr->seg[k];
    out->t = seg->t0 + tau;
    out->segment = k;
    if (seg->type == IRB140_MOVE_WAIT) {
        out->s[0] = out->s[1] = out->s[2] = 0.0;
        for (int i = 0; i < 3; ++i) out->pose[i] = seg->p0[i];
        for (int i = 0; i < 4; ++i) out->pose[3 + i] = seg->quat0[i];
        memset(out->pose_d, 0, sizeof out->pose_d);
        memset(out->pose_dd, 0, sizeof out->pose_dd);
        memset(out->twist, 0, sizeof out->twist);
        memset(out->accel, 0, sizeof out->accel);
        for (int i = 0; i < tr->dof; ++i) {
            out->q[i] = seg->q0[i];
            out->qd[i] = out->qdd[i] = 0.0;
        }
        return IRB140_OK;
    }
    if (seg->type == IRB140_MOVE_FOURIER) {
        if (!m || !d) return IRB140_E_INVAL;
        return irb140_internal_fourier_eval(seg, m, d, tau, quat_prev ? quat_prev : seg->quat0, out);
    }
    irb140_time_scaling_eval(&seg->ts, tau, out->s);
    return path_cartesian(seg, m, d, quat_prev, out);
}

/* The joint reference of a Cartesian sample (IK seeded with the cursor, then the rates), and
 * the cursor's update. */
static int joint_reference(const irb140_trajectory *tr, int k, const irb140_model *m,
                           irb140_data *d, irb140_trajectory_cursor *cur, irb140_trajectory_point *out)
{
    const irb140_segment *seg = &tr->seg[k];
    const int have = cur && cur->valid;
    if (seg->type == IRB140_MOVE_L || seg->type == IRB140_MOVE_C || seg->type == IRB140_MOVE_CIRCLE) {
        irb140_transform T;
        irb140_transform_from_pose(out->pose, &T);
        int rc = irb140_ik_nearest(m, &T, have ? cur->q : seg->q0, out->q, 0);
        if (rc) return rc;
        rc = irb140_internal_joint_rates(m, d, out->q, out->twist, out->accel, &tr->dls, out->qd,
                                         out->qdd);
        if (rc) return rc;
    }
    if (cur) {
        cur->valid = 1;
        cur->segment = k;
        for (int i = 0; i < tr->dof; ++i) cur->q[i] = out->q[i];
        for (int i = 0; i < 4; ++i) cur->quat[i] = out->pose[3 + i];
    }
    return IRB140_OK;
}

int irb140_trajectory_path_sample(const irb140_trajectory *tr, const irb140_model *m,
                                  irb140_data *d, int k, double s, double s_d, double s_dd,
                                  irb140_trajectory_cursor *cur, irb140_trajectory_point *out)
{
    if (!tr || !m || !d || !out || !m->finalized || k < 0 || k >= tr->count) return IRB140_E_INVAL;
    const irb140_segment *seg = &tr->seg[k];
    if (seg->type == IRB140_MOVE_WAIT || seg->type == IRB140_MOVE_FOURIER) return IRB140_E_INVAL;
    if (!isfinite(s) || !isfinite(s_d) || !isfinite(s_dd)) return IRB140_E_NONFINITE;
    out->t = seg->t0;
    out->segment = k;
    out->s[0] = s;
    out->s[1] = s_d;
    out->s[2] = s_dd;
    const int have = cur && cur->valid;
    int rc = path_cartesian(seg, m, d, have ? cur->quat : seg->quat0, out);
    if (rc) return rc;
    return joint_reference(tr, k, m, d, cur, out);
}

int irb140_trajectory_set_table(irb140_trajectory *tr, int k, int n, const double *sd, const double *t)
{
    if (!tr || k < 0 || k >= tr->count) return IRB140_E_INVAL;
    irb140_segment *seg = &tr->seg[k];
    if (seg->type == IRB140_MOVE_WAIT || seg->type == IRB140_MOVE_FOURIER) return IRB140_E_INVAL;
    int rc = irb140_time_scaling_table(&seg->ts, n, sd, t);
    if (rc) return rc;
    seg->T = seg->ts.T;
    if (seg->pending) {
        seg->pending = 0;
        tr->pending--;
    }
    double t0 = seg->t0;
    for (int j = k; j < tr->count; ++j) {
        tr->seg[j].t0 = t0;
        t0 += tr->seg[j].T;
    }
    tr->duration = t0;
    tr->checked = 0;
    return IRB140_OK;
}

int irb140_internal_segment_sample(const irb140_trajectory *tr, int k, const irb140_model *m,
                                   irb140_data *d, double tau, irb140_trajectory_cursor *cur,
                                   irb140_trajectory_point *out)
{
    const irb140_segment *seg = &tr->seg[k];
    const int have = cur && cur->valid;
    int rc = cartesian(tr, k, m, d, tau, have ? cur->quat : seg->quat0, out);
    if (rc) return rc;
    return joint_reference(tr, k, m, d, cur, out);
}

int irb140_trajectory_sample(const irb140_trajectory *tr, const irb140_model *m, irb140_data *d,
                             double t, irb140_trajectory_cursor *cur, irb140_trajectory_point *out)
{
    if (!tr || !m || !d || !out || !m->finalized) return IRB140_E_INVAL;
    if (!tr->checked || tr->pending || tr->count <= 0) return IRB140_E_STATE;
    if (!isfinite(t)) return IRB140_E_NONFINITE;
    const int k = irb140_trajectory_segment_at(tr, t, cur && cur->valid ? cur->segment : 0);
    return irb140_internal_segment_sample(tr, k, m, d, t - tr->seg[k].t0, cur, out);
}

int irb140_trajectory_cartesian(const irb140_trajectory *tr, const irb140_model *m, irb140_data *d,
                                double t, const double quat_prev[4], irb140_trajectory_point *out)
{
    if (!tr || !out) return IRB140_E_INVAL;
    if (!tr->checked || tr->pending || tr->count <= 0) return IRB140_E_STATE;
    if (!isfinite(t)) return IRB140_E_NONFINITE;
    const int k = irb140_trajectory_segment_at(tr, t, 0);
    return cartesian(tr, k, m, d, t - tr->seg[k].t0, quat_prev, out);
}

static int violation(irb140_trajectory_violation *v, const irb140_trajectory *tr, int k, int code,
                     double t, int joint, const char *limit, double value, double bound)
{
    const irb140_segment *seg = &tr->seg[k];
    memset(v, 0, sizeof *v);
    v->code = code;
    v->segment = k;
    v->move = seg->move;
    v->line = seg->line;
    snprintf(v->name, sizeof v->name, "%s", seg->name);
    v->t = t;
    v->joint = joint;
    v->limit = limit;
    v->value = value;
    v->bound = bound;
    return code;
}

/* Why IK failed or jumped near q_prev: out of reach, a joint limit, or a branch change. */
static int diagnose(const irb140_trajectory *tr, int k, const irb140_model *m, double t,
                    const double pose[7], const double *q_prev, const double *q_new,
                    irb140_trajectory_violation *v)
{
    irb140_ik_options opt = {0};
    opt.seed = q_prev;
    opt.keep_out_of_limits = 1;
    irb140_ik_result res;
    int rc = irb140_ik_pose(m, pose, &opt, &res);
    if (rc == IRB140_E_UNREACHABLE || res.count == 0)
        return violation(v, tr, k, IRB140_E_UNREACHABLE, t, 0, "reach", 0.0, 0.0);
    /* each solution's angles unwrapped to the 2π representative nearest q_prev (the
       continuous motion), then the nearest solution: the limit it breaks is the cause */
    int best = 0;
    double dbest = INFINITY;
    for (int s = 0; s < res.count; ++s) {
        double dd = 0.0;
        for (int i = 0; i < m->dof; ++i) {
            double *qi = &res.sol[s].q[i];
            *qi -= 2.0 * IRB140_PI * floor((*qi - q_prev[i]) / (2.0 * IRB140_PI) + 0.5);
            dd += (*qi - q_prev[i]) * (*qi - q_prev[i]);
        }
        if (dd < dbest) { dbest = dd; best = s; }
    }
    const double *q = res.sol[best].q;
    for (int i = 0; i < m->dof; ++i) {
        if (q[i] < m->link[i].q_min)
            return violation(v, tr, k, IRB140_E_JOINT_LIMIT, t, i + 1, "q_min", q[i], m->link[i].q_min);
        if (q[i] > m->link[i].q_max)
            return violation(v, tr, k, IRB140_E_JOINT_LIMIT, t, i + 1, "q_max", q[i], m->link[i].q_max);
    }
    int jw = 0;
    double dw = 0.0;
    if (q_new)
        for (int i = 0; i < m->dof; ++i)
            if (fabs(q_new[i] - q_prev[i]) > dw) { dw = fabs(q_new[i] - q_prev[i]); jw = i; }
    return violation(v, tr, k, IRB140_E_SINGULAR, t, jw + 1, "branch", dw, 0.0);
}

int irb140_internal_march(const irb140_trajectory *tr, int k, const irb140_model *m, irb140_data *d,
                          double dt, double lscale, const double *q_start, double *q_end,
                          irb140_trajectory_violation *v)
{
    const irb140_segment *seg = &tr->seg[k];
    const int n = m->dof;
    if (seg->pending) lscale = INFINITY; /* provisional timing: geometry only (trajectory.h) */
    irb140_trajectory_cursor cur;
    cur.valid = 1;
    cur.segment = k;
    memcpy(cur.q, q_start, sizeof cur.q);
    memcpy(cur.quat, seg->quat0, sizeof cur.quat);
    const int steps = seg->type == IRB140_MOVE_WAIT ? 1 : (int)ceil(seg->T / dt - 1e-9);
    double prev[IRB140_MAX_DOF], tprev = 0.0;
    memcpy(prev, q_start, sizeof prev);
    for (int j = 0; j <= steps; ++j) {
        const double tau = j < steps ? j * dt : seg->T;
        const double t = seg->t0 + tau;
        irb140_trajectory_point s;
        int rc = irb140_internal_segment_sample(tr, k, m, d, tau, &cur, &s);
        if (rc) {
            if (rc == IRB140_E_UNREACHABLE || rc == IRB140_E_JOINT_LIMIT)
                return diagnose(tr, k, m, t, s.pose, prev, 0, v);
            return violation(v, tr, k, rc, t, 0, "reach", 0.0, 0.0);
        }
        const double step = tau - tprev;
        for (int i = 0; i < n; ++i) {
            const irb140_link *l = &m->link[i];
            if (fabs(s.q[i] - prev[i]) > 2.0 * l->qd_max * step + 1e-6) {
                rc = diagnose(tr, k, m, t, s.pose, prev, s.q, v);
                return rc;
            }
            if (s.q[i] < l->q_min)
                return violation(v, tr, k, IRB140_E_JOINT_LIMIT, t, i + 1, "q_min", s.q[i], l->q_min);
            if (s.q[i] > l->q_max)
                return violation(v, tr, k, IRB140_E_JOINT_LIMIT, t, i + 1, "q_max", s.q[i], l->q_max);
            if (fabs(s.qd[i]) > lscale * l->qd_max)
                return violation(v, tr, k, IRB140_E_JOINT_LIMIT, t, i + 1, "qd_max", s.qd[i], lscale * l->qd_max);
            if (fabs(s.qdd[i]) > lscale * l->qdd_max)
                return violation(v, tr, k, IRB140_E_JOINT_LIMIT, t, i + 1, "qdd_max", s.qdd[i], lscale * l->qdd_max);
        }
        memcpy(prev, s.q, sizeof prev);
        tprev = tau;
    }
    memcpy(q_end, cur.q, (size_t)n * sizeof *q_end);
    return IRB140_OK;
}

static const char *limit_words(const char *limit)
{
    if (!strcmp(limit, "q_min")) return "position below q_min";
    if (!strcmp(limit, "q_max")) return "position above q_max";
    if (!strcmp(limit, "qd_max")) return "velocity beyond qd_max";
    if (!strcmp(limit, "qdd_max")) return "acceleration beyond qdd_max";
    if (!strcmp(limit, "branch")) return "configuration branch change (singularity) of";
    return "";
}

void irb140_internal_violation_error(const irb140_trajectory_violation *v, irb140_error *err)
{
    if (!err) return;
    char key[32];
    snprintf(key, sizeof key, "moves[%d]", v->move);
    const char *lim = v->limit ? v->limit : "";
    if (!strcmp(lim, "reach"))
        irb140_internal_set_error(err, v->code, key, "'%s' (segment %d) at t = %.4f s: %s", v->name,
                                  v->segment, v->t,
                                  v->code == IRB140_E_UNREACHABLE ? "pose out of reach" : irb140_strerror(v->code));
    else if (!strcmp(lim, "branch"))
        irb140_internal_set_error(err, v->code, key,
                                  "'%s' (segment %d) at t = %.4f s: joint %d: %s %.4g rad in one step",
                                  v->name, v->segment, v->t, v->joint, limit_words(lim), v->value);
    else
        irb140_internal_set_error(err, v->code, key,
                                  "'%s' (segment %d) at t = %.4f s: joint %d %s: %.6g, limit %s = %.6g",
                                  v->name, v->segment, v->t, v->joint, limit_words(lim), v->value, lim,
                                  v->bound);
    err->line = v->line;
    err->column = 0;
    err->file[0] = '\0';
}

