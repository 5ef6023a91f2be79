/* Online time-optimal jerk-limited joint moves: the profile family, the per-joint optimum,
 * the time synchronisation and the per-cycle sample (equations in online_move.h). */
#include "irb140/trajectory/online_move.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/core_internal.h"

/* Scan points of f(vp) − D and T(vc) − T; roots are then bisected to machine precision. */
#define SCAN 64
/* Relative slack on the start-state checks (a state sampled from our own profile rounds). */
#define SLACK 1e-9

/* One velocity change VC(v, a → w, 0): three constant-jerk phases. */
typedef struct vc3 {
    double t[3];
    double j[3];
} vc3;

/* A joint's problem: start velocity and acceleration, distance D = pf − p0, limits. */
typedef struct joint_ctx {
    double v0, a0, D;
    irb140_online_limits lim;
} joint_ctx;

/* A member of the family: peak/cruise velocity vp and cruise time t3 (total time T); or,
 * with dip set, the monotone brake: a jerk ramp a0 → a1 = vp, then VC(v1, a1 → 0). */
typedef struct member {
    double vp, t3, T;
    int dip;   /* 1: dip brake; 2: a ramp a0 → vp, then the dip brake with a2 (synchronisation) */
    double a2;
} member;

static void vel_change(double v, double a, double w, const irb140_online_limits *l, vc3 *o)
{
    const double jm = l->j_max;
    const double vr = v + a * fabs(a) / (2.0 * jm);
    const double d = (w >= vr) ? 1.0 : -1.0;
    const double ad = d * a, dv = d * (w - v);
    double A = sqrt(fmax(jm * dv + 0.5 * ad * ad, 0.0)), hold = 0.0;
    if (A > l->a_max) {
        A = l->a_max;
        hold = fmax((dv - (2.0 * A * A - ad * ad) / (2.0 * jm)) / A, 0.0);
    }
    o->t[0] = fmax((A - ad) / jm, 0.0);
    o->t[1] = hold;
    o->t[2] = A / jm;
    o->j[0] = d * jm;
    o->j[1] = 0.0;
    o->j[2] = -d * jm;
}

/* Advance (p, v, a) by t under jerk j. */
static void advance(double *p, double *v, double *a, double t, double j)
{
    *p += t * (*v + t * (*a / 2.0 + t * j / 6.0));
    *v += t * (*a + t * j / 2.0);
    *a += t * j;
}

static double vc_dist(double v, double a, const vc3 *o, double *T)
{
    double p = 0.0;
    *T = 0.0;
    for (int k = 0; k < 3; k++) {
        advance(&p, &v, &a, o->t[k], o->j[k]);
        *T += o->t[k];
    }
    return p;
}

/* f(vp): distance of VC(v0, a0 → vp) + VC(vp → 0); *T their time. */
static double two_changes(const joint_ctx *c, double vp, double *T)
{
    vc3 A, B;
    double TA, TB;
    vel_change(c->v0, c->a0, vp, &c->lim, &A);
    vel_change(vp, 0.0, 0.0, &c->lim, &B);
    const double f = vc_dist(c->v0, c->a0, &A, &TA) + vc_dist(vp, 0.0, &B, &TB);
    *T = TA + TB;
    return f;
}

/* Root of g between a and b (g(a), g(b) of opposite sign or zero), to machine precision;
 * the end returned is on a's side of the root. */
typedef double (*scalar_fn)(const joint_ctx *c, double x, double target);

static double bisect(scalar_fn g, const joint_ctx *c, double target, double a, double b)
{
    const int sa = g(c, a, target) <= 0.0;
    for (int it = 0; it < 200 && fabs(b - a) > 1e-15 * (fabs(a) + fabs(b)) + 1e-300; it++) {
        const double mid = 0.5 * (a + b);
        if ((g(c, mid, target) <= 0.0) == sa)
            a = mid;
        else
            b = mid;
    }
    return a;
}

static double g_dist(const joint_ctx *c, double vp, double D)
{
    double T;
    return two_changes(c, vp, &T) - D;
}

/* Total time of the member cruising at vc (t3 from the distance); +inf when t3 < 0. */
static double cruise_time(const joint_ctx *c, double vc, double *t3)
{
    double T;
    const double f = two_changes(c, vc, &T);
    *t3 = (c->D - f) / vc;
    return *t3 >= 0.0 ? T + *t3 : INFINITY;
}

static double g_time(const joint_ctx *c, double vc, double T)
{
    double t3;
    return cruise_time(c, vc, &t3) - T;
}

static void consider(member *best, double vp, double t3, double T)
{
    if (T < best->T) {
        best->vp = vp;
        best->t3 = t3;
        best->T = T;
        best->dip = 0;
    }
}

/* The phases of a member (durations dt, jerks jk); 7 of them. */
static void member_phases(const joint_ctx *c, const member *m, double dt[7], double jk[7])
{
    vc3 A, B;
    const double jm = c->lim.j_max;
    if (m->dip) {
        /* one ramp a0 → a1 (dip 1), or two: a0 → vp → a2 (dip 2); then VC(v, a → 0) */
        const double a1 = m->vp, J = a1 >= c->a0 ? jm : -jm;
        double p = 0.0, v = c->v0, a = c->a0;
        advance(&p, &v, &a, (a1 - c->a0) / J, J);
        A = (vc3){{(a1 - c->a0) / J, 0.0, 0.0}, {J, 0.0, 0.0}};
        if (m->dip == 2) {
            const double J2 = m->a2 >= a1 ? jm : -jm;
            A.t[2] = (m->a2 - a1) / J2;
            A.j[2] = J2;
            advance(&p, &v, &a, A.t[2], J2);
        }
        vel_change(v, m->dip == 2 ? m->a2 : a1, 0.0, &c->lim, &B);
    } else {
        vel_change(c->v0, c->a0, m->vp, &c->lim, &A);
        vel_change(m->vp, 0.0, 0.0, &c->lim, &B);
    }
    const double t3 = m->dip ? 0.0 : m->t3;
    const double d7[7] = {A.t[0], A.t[1], A.t[2], t3, B.t[0], B.t[1], B.t[2]};
    const double j7[7] = {A.j[0], A.j[1], A.j[2], 0.0, B.j[0], B.j[1], B.j[2]};
    memcpy(dt, d7, sizeof d7);
    memcpy(jk, j7, sizeof j7);
}

/* Distance of a dip member (+inf when a velocity passes v_max); *T its time. */
static double member_dist(const joint_ctx *c, const member *m, double *T)
{
    double dt[7], jk[7], p = 0.0, v = c->v0, a = c->a0;
    member_phases(c, m, dt, jk);
    *T = 0.0;
    for (int k = 0; k < 7; k++) {
        /* a velocity extremum inside the phase: where a crosses 0 */
        if (jk[k] != 0.0 && a * (a + jk[k] * dt[k]) < 0.0) {
            const double te = -a / jk[k];
            if (fabs(v + a * te + jk[k] * te * te / 2.0) > c->lim.v_max * (1.0 + SLACK)) return INFINITY;
        }
        advance(&p, &v, &a, dt[k], jk[k]);
        if (fabs(v) > c->lim.v_max * (1.0 + SLACK)) return INFINITY;
        *T += dt[k];
    }
    return p;
}

static double dip_dist(const joint_ctx *c, double a1, double *T)
{
    const member m = {a1, 0.0, 0.0, 1, 0.0};
    return member_dist(c, &m, T);
}

static double g_dip(const joint_ctx *c, double a1, double D)
{
    double T;
    return dip_dist(c, a1, &T) - D;
}

/* Roots of g = target on [lo, hi]: a uniform scan of SCAN cells (the cell holding `kink`,
 * where g has a corner and may turn, is split there) and bisection; each root goes to take(). */
typedef void (*root_fn)(const joint_ctx *c, double r, member *best);

static void scan_roots(scalar_fn g, const joint_ctx *c, double target, double lo, double hi, double kink,
                       root_fn take, member *best)
{
    double x0 = lo, g0 = g(c, lo, target);
    for (int k = 1; k <= SCAN; k++) {
        const double xk = lo + (hi - lo) * k / SCAN;
        for (int part = (kink > x0 && kink < xk) ? 0 : 1; part < 2; part++) {
            const double x1 = part ? xk : kink, g1 = g(c, x1, target);
            if (fabs(g0) < INFINITY && fabs(g1) < INFINITY && ((g0 <= 0.0) != (g1 <= 0.0) || g1 == 0.0))
                take(c, g1 == 0.0 ? x1 : bisect(g, c, target, x0, x1), best);
            x0 = x1;
            g0 = g1;
        }
    }
}

static void take_peak(const joint_ctx *c, double r, member *best)
{
    double T;
    two_changes(c, r, &T);
    consider(best, r, 0.0, T);
}

static void take_dip(const joint_ctx *c, double r, member *best)
{
    double T;
    if (dip_dist(c, r, &T) < INFINITY && T < best->T) *best = (member){r, 0.0, T, 1, 0.0};
}

/* The time-optimal member: cruise at ±v_max; a root of f(vp) = D without cruise (f turns at
 * vp = v_r, where VC(v0, a0 → vp) changes direction); or a dip brake, a jerk ramp a0 → a1
 * then VC(v1, a1 → 0) (e.g. braking less first), at a root of its distance = D (it turns at
 * a1 = a0). |a1| past |a0| + sqrt(4 j_max v_max) changes the velocity by more than 2 v_max:
 * only that range is scanned (with a_max ≫ it, a scan over ±a_max would miss roots). */
static member joint_optimum(const joint_ctx *c)
{
    member best = {0.0, 0.0, INFINITY, 0, 0.0};
    const double vm = c->lim.v_max;
    for (int s = -1; s <= 1; s += 2) {
        double t3;
        const double T = cruise_time(c, s * vm, &t3);
        if (T < INFINITY) consider(&best, s * vm, t3, T);
    }
    const double vr = c->v0 + c->a0 * fabs(c->a0) / (2.0 * c->lim.j_max);
    scan_roots(g_dist, c, c->D, -vm, vm, vr, take_peak, &best);
    const double am = fmin(c->lim.a_max, fabs(c->a0) + sqrt(4.0 * c->lim.j_max * vm));
    scan_roots(g_dip, c, c->D, -am, am, c->a0, take_dip, &best);
    return best;
}

/* Direction of the cruise of a slowed-down joint: towards D from the stopping point. */
static double stop_excess(const joint_ctx *c)
{
    double T;
    return c->D - two_changes(c, 0.0, &T);
}

/* Scan point k of |vc| (geometric from v_max·1e-13 to v_max). */
static double scan_speed(const joint_ctx *c, int k)
{
    return c->lim.v_max * pow(1e-13, 1.0 - (double)k / SCAN);
}

/* h = T(vc) − T on a scan cell [a, b]; an end with t3 < 0 is moved to the root of f = D
 * (t3 = 0), the edge of the valid stretch. Returns the duration there, or +inf if none. */
static double cut_cell(const joint_ctx *c, double T, double *a, double *ha, double *b, double *hb)
{
    if ((*ha == INFINITY) == (*hb == INFINITY)) return INFINITY;
    double Tr, *x = (*ha == INFINITY) ? a : b, *h = (*ha == INFINITY) ? ha : hb;
    const double r = (*ha == INFINITY) ? bisect(g_dist, c, c->D, *b, *a) : bisect(g_dist, c, c->D, *a, *b);
    two_changes(c, r, &Tr);
    *x = r;
    *h = Tr - T;
    return Tr;
}

/*
 * A member of duration exactly T, cruising at vc of sign s (the stopping point's side).
 * Scans |vc| outwards from ~0, where T(vc) → ∞. Returns 0, or -1 when T is in a blocked
 * interval; *T_far is then the duration at the far end of the first valid stretch (from
 * vc → 0), from which on every duration is reachable.
 */
static int joint_of_duration(const joint_ctx *c, double T, member *out, double *T_far)
{
    const double s_stop = stop_excess(c) >= 0.0 ? 1.0 : -1.0;
    int found = 0;
    *T_far = INFINITY;
    for (int side = 0; side < 2 && !found; side++) { /* the stopping point's side first */
        const double s = side ? -s_stop : s_stop;
        int first = !side;
        double t3, x0 = s * scan_speed(c, 0), h0 = cruise_time(c, x0, &t3) - T;
        for (int k = 1; k <= SCAN; k++) {
            const double x1 = s * scan_speed(c, k), h1 = cruise_time(c, x1, &t3) - T;
            double a = x0, ha = h0, b = x1, hb = h1;
            const double Tcut = cut_cell(c, T, &a, &ha, &b, &hb);
            if (first && (h1 == INFINITY || k == SCAN)) {
                *T_far = h1 == INFINITY ? Tcut : h1 + T;
                first = 0;
            }
            if (ha < INFINITY && hb < INFINITY && (ha <= 0.0) != (hb <= 0.0)) {
                const double r = bisect(g_time, c, T, a, b);
                cruise_time(c, r, &t3);
                *out = (member){r, fmax(t3, 0.0), T, 0, 0.0};
                found = 1;
            }
            x0 = x1;
            h0 = h1;
        }
    }
    return found ? 0 : -1;
}

/* Fill a profile from a member: its 7 phases and the states at their boundaries. */
static void build_profile(const joint_ctx *c, double p0, const member *m, irb140_online_profile *q)
{
    double dt[IRB140_ONLINE_PHASES], jk[IRB140_ONLINE_PHASES];
    member_phases(c, m, dt, jk);
    double p = p0, v = c->v0, a = c->a0;
    q->t[0] = 0.0;
    q->p[0] = p;
    q->v[0] = v;
    q->a[0] = a;
    for (int k = 0; k < IRB140_ONLINE_PHASES; k++) {
        advance(&p, &v, &a, dt[k], jk[k]);
        q->j[k] = jk[k];
        q->t[k + 1] = q->t[k] + dt[k];
        q->p[k + 1] = p;
        q->v[k + 1] = v;
        q->a[k + 1] = a;
    }
}

/* A joint that brakes to its stopping point and then waits until T (D = f(0)). */
static int at_stopping_point(const joint_ctx *c, double p0, double pf)
{
    return fabs(stop_excess(c)) <= 1e-10 * (1.0 + fabs(p0) + fabs(pf));
}

static int check_joint(int i, double p0, double v0, double a0, double pf, const irb140_online_limits *l,
                       irb140_error *err)
{
    char key[32];
    snprintf(key, sizeof key, "joint[%d]", i);
    if (!isfinite(p0) || !isfinite(v0) || !isfinite(a0) || !isfinite(pf) || !isfinite(l->v_max) ||
        !isfinite(l->a_max) || !isfinite(l->j_max)) {
        irb140_internal_set_error(err, IRB140_E_NONFINITE, key,
                                  "non-finite state, target or limit (p0 %g, v0 %g, a0 %g, pf %g, limits %g %g %g)",
                                  p0, v0, a0, pf, l->v_max, l->a_max, l->j_max);
        return IRB140_E_NONFINITE;
    }
    if (!(l->v_max > 0.0) || !(l->a_max > 0.0) || !(l->j_max > 0.0)) {
        irb140_internal_set_error(err, IRB140_E_INVAL, key,
                                  "limits must be > 0: v_max %g, a_max %g, j_max %g", l->v_max, l->a_max, l->j_max);
        return IRB140_E_INVAL;
    }
    const double vr = v0 + a0 * fabs(a0) / (2.0 * l->j_max);
    const char *why = fabs(v0) > l->v_max * (1.0 + SLACK)   ? "start velocity above v_max"
                      : fabs(a0) > l->a_max * (1.0 + SLACK) ? "start acceleration above a_max"
                      : fabs(vr) > l->v_max * (1.0 + SLACK)
                          ? "start must pass v_max whatever the jerk (|v0 + a0|a0|/(2 j_max)| > v_max)"
                          : NULL;
    if (why) {
        irb140_internal_set_error(err, IRB140_E_INVAL, key, "%s: v0 %g rad/s, a0 %g rad/s², limits %g, %g, %g",
                                  why, v0, a0, l->v_max, l->a_max, l->j_max);
        return IRB140_E_INVAL;
    }
    return 0;
}

static joint_ctx context(int i, const double *p0, const double *v0, const double *a0, const double *pf,
                         const irb140_online_limits *lim)
{
    joint_ctx c;
    c.v0 = v0 ? v0[i] : 0.0;
    c.a0 = a0 ? a0[i] : 0.0;
    /* a start within rounding of a limit is taken at the limit */
    c.v0 = fmax(-lim[i].v_max, fmin(lim[i].v_max, c.v0));
    c.a0 = fmax(-lim[i].a_max, fmin(lim[i].a_max, c.a0));
    c.D = pf[i] - p0[i];
    c.lim = lim[i];
    return c;
}

/* The shortest dip brake after a ramp a0 → ap (dip 2), all within |v| <= v_max: its total
 * time, *a2 its second ramp's end; +inf when there is none. */
static double prefixed_dip_time(const joint_ctx *c, double ap, double *a2)
{
    const double jm = c->lim.j_max, J = ap >= c->a0 ? jm : -jm, t0 = (ap - c->a0) / J;
    const member ramp = {ap, 0.0, 0.0, 2, ap}; /* the ramp alone, then VC(v, ap → 0) */
    double Tr;
    if (member_dist(c, &ramp, &Tr) == INFINITY) return INFINITY;
    double p = 0.0, v = c->v0, a = c->a0;
    advance(&p, &v, &a, t0, J);
    if (fabs(v + ap * fabs(ap) / (2.0 * jm)) > c->lim.v_max * (1.0 + SLACK)) return INFINITY;
    const joint_ctx c2 = {v, ap, c->D - p, c->lim};
    member best = {0.0, 0.0, INFINITY, 0, 0.0};
    const double am = fmin(c->lim.a_max, fabs(ap) + sqrt(4.0 * jm * c->lim.v_max));
    scan_roots(g_dip, &c2, c2.D, -am, am, ap, take_dip, &best);
    *a2 = best.vp;
    return t0 + best.T;
}

static double g_prefixed(const joint_ctx *c, double ap, double T)
{
    double a2;
    return prefixed_dip_time(c, ap, &a2) - T;
}

/* A member of duration exactly T of the form ramp a0 → ap, ramp ap → a2, VC(v, a2 → 0) (a
 * profile whose acceleration changes sign twice without a zero plateau, where the cruise
 * family has a blocked interval). Scans ap; returns 0 or -1. */
static int prefixed_of_duration(const joint_ctx *c, double T, member *out)
{
    const double am = fmin(c->lim.a_max, fabs(c->a0) + sqrt(4.0 * c->lim.j_max * c->lim.v_max));
    double x0 = -am, h0 = g_prefixed(c, x0, T);
    for (int k = 1; k <= SCAN; k++) {
        const double x1 = -am + 2.0 * am * k / SCAN, h1 = g_prefixed(c, x1, T);
        if (fabs(h0) < INFINITY && fabs(h1) < INFINITY && (h0 <= 0.0) != (h1 <= 0.0)) {
            const double ap = bisect(g_prefixed, c, T, x0, x1);
            double a2;
            const double Tp = prefixed_dip_time(c, ap, &a2);
            member m = {ap, 0.0, Tp, 2, a2}, probe = m;
            double Tm;
            /* the inner shortest root may jump with ap: keep only an exact, valid member */
            if (fabs(Tp - T) <= 1e-9 * (1.0 + T) && fabs(member_dist(c, &probe, &Tm) - c->D) <= 1e-10 * (1.0 + fabs(c->D))) {
                m.T = T;
                *out = m;
                return 0;
            }
        }
        x0 = x1;
        h0 = h1;
    }
    return -1;
}

/* Members of every joint for duration T; on a blocked interval, T grows (at most twice). */
static int synchronise(const joint_ctx *c, const double *p0, const double *pf, int n, double *T, member *mem)
{
    for (int round = 0; round < 3; round++) {
        double T_next = *T;
        int ok = 1;
        for (int i = 0; i < n; i++) {
            if (mem[i].T == *T) continue;
            if (at_stopping_point(&c[i], p0[i], pf[i])) { /* brake, then wait */
                double Tb;
                two_changes(&c[i], 0.0, &Tb);
                mem[i] = (member){0.0, fmax(*T - Tb, 0.0), *T, 0, 0.0};
                continue;
            }
            double T_far;
            if (joint_of_duration(&c[i], *T, &mem[i], &T_far) != 0 && prefixed_of_duration(&c[i], *T, &mem[i]) != 0) {
                ok = 0;
                T_next = fmax(T_next, T_far);
            }
        }
        if (ok) return 0;
        *T = T_next;
        for (int i = 0; i < n; i++) mem[i].T = -1.0;
    }
    return -1;
}

int irb140_online_move_plan(irb140_online_move *m, int n, const double *p0, const double *v0,
                            const double *a0, const double *pf, const irb140_online_limits *lim,
                            irb140_error *err)
{
    if (!m || !p0 || !pf || !lim || n < 1 || n > IRB140_MAX_DOF) {
        irb140_internal_set_error(err, IRB140_E_INVAL, "online_move", "NULL argument or n = %d outside 1..%d", n,
                                  IRB140_MAX_DOF);
        return IRB140_E_INVAL;
    }
    joint_ctx c[IRB140_MAX_DOF];
    member mem[IRB140_MAX_DOF];
    double T = 0.0;
    for (int i = 0; i < n; i++) {
        const int rc = check_joint(i, p0[i], v0 ? v0[i] : 0.0, a0 ? a0[i] : 0.0, pf[i], &lim[i], err);
        if (rc) return rc;
        c[i] = context(i, p0, v0, a0, pf, lim);
        mem[i] = joint_optimum(&c[i]);
        m->prof[i].t_min = mem[i].T;
        T = fmax(T, mem[i].T);
    }
    if (synchronise(c, p0, pf, n, &T, mem) != 0) {
        irb140_internal_set_error(err, IRB140_E_RANGE, "online_move", "no common duration found near %g s", T);
        return IRB140_E_RANGE;
    }
    m->n = n;
    m->T = T;
    for (int i = 0; i < n; i++) {
        build_profile(&c[i], p0[i], &mem[i], &m->prof[i]);
        m->pf[i] = pf[i];
    }
    return 0;
}

int irb140_online_move_stop(irb140_online_move *m, int n, const double *p0, const double *v0,
                            const double *a0, const irb140_online_limits *lim, irb140_error *err)
{
    double pf[IRB140_MAX_DOF];
    if (!m || !p0 || !lim || n < 1 || n > IRB140_MAX_DOF) return irb140_online_move_plan(m, n, p0, v0, a0, p0, lim, err);
    for (int i = 0; i < n; i++) {
        const int rc = check_joint(i, p0[i], v0 ? v0[i] : 0.0, a0 ? a0[i] : 0.0, p0[i], &lim[i], err);
        if (rc) return rc;
        const joint_ctx c = context(i, p0, v0, a0, p0, lim);
        pf[i] = p0[i] - stop_excess(&c); /* D = 0 here: −(D − f(0)) = f(0) */
    }
    return irb140_online_move_plan(m, n, p0, v0, a0, pf, lim, err);
}

void irb140_online_move_eval(const irb140_online_move *m, double t, double *p, double *v, double *a)
{
    for (int i = 0; i < m->n; i++) {
        const irb140_online_profile *q = &m->prof[i];
        double pi, vi, ai;
        if (t >= q->t[IRB140_ONLINE_PHASES]) {
            pi = m->pf[i], vi = 0.0, ai = 0.0;
        } else if (t <= 0.0) {
            pi = q->p[0], vi = q->v[0], ai = q->a[0];
        } else {
            int k = 0;
            while (k < IRB140_ONLINE_PHASES - 1 && t >= q->t[k + 1]) k++;
            const double tau = t - q->t[k], jk = q->j[k];
            pi = q->p[k], vi = q->v[k], ai = q->a[k];
            advance(&pi, &vi, &ai, tau, jk);
        }
        p[i] = pi;
        if (v) v[i] = vi;
        if (a) a[i] = ai;
    }
}

/* Roots of v + a·τ + J·τ²/2 = 0 inside (0, dt); returns how many (0..2). */
static int velocity_zeros(double v, double a, double J, double dt, double tau[2])
{
    int n = 0;
    if (J == 0.0) {
        if (a != 0.0 && -v / a > 0.0 && -v / a < dt) tau[n++] = -v / a;
        return n;
    }
    const double disc = a * a - 2.0 * J * v;
    if (disc < 0.0) return 0;
    const double r = sqrt(disc);
    const double c[2] = {(-a - r) / J, (-a + r) / J};
    for (int k = 0; k < 2; k++)
        if (c[k] > 0.0 && c[k] < dt) tau[n++] = c[k];
    return n;
}

void irb140_online_move_range(const irb140_online_move *m, int i, double *lo, double *hi)
{
    const irb140_online_profile *q = &m->prof[i];
    *lo = *hi = q->p[0];
    for (int k = 0; k < IRB140_ONLINE_PHASES; k++) {
        double tau[2];
        const int n = velocity_zeros(q->v[k], q->a[k], q->j[k], q->t[k + 1] - q->t[k], tau);
        for (int r = 0; r < n; r++) {
            double p = q->p[k], v = q->v[k], a = q->a[k];
            advance(&p, &v, &a, tau[r], q->j[k]);
            *lo = fmin(*lo, p);
            *hi = fmax(*hi, p);
        }
        *lo = fmin(*lo, q->p[k + 1]);
        *hi = fmax(*hi, q->p[k + 1]);
    }
}
