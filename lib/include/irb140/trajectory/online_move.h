/**
 * @file online_move.h
 * @brief Online, time-optimal, jerk-limited joint moves (Ruckig class: Berscheid & Kröger,
 *        RSS 2021) from any state (moving starts included) to a joint target at rest.
 *
 * Per joint i (units rad, rad/s, rad/s², rad/s³; all joint space), from the current state
 * (p0, v0, a0) to (pf, 0, 0) under |v| <= v_max, |a| <= a_max, |j| <= j_max, the motion is a
 * sequence of 7 constant-jerk phases k = 0..6 of durations t_k >= 0 and jerk J_k, with
 *   a(τ) = a_k + J_k τ,  v(τ) = v_k + a_k τ + J_k τ²/2,  p(τ) = p_k + v_k τ + a_k τ²/2 + J_k τ³/6
 * inside phase k (τ from the phase's start; p_k, v_k, a_k the state there).
 *
 * Shape (Haschke, Weitnauer & Ritter 2008; Ruckig's UDDU / UDUD profiles for a target at
 * rest): phases 0-2 are the time-optimal velocity change VC(v0, a0 → vp, 0) to a peak
 * (or plateau) velocity vp, phase 3 a cruise at vp for t_3, phases 4-6 VC(vp, 0 → 0, 0).
 *   VC(v, a → w, 0): the direction d = sign(w − v_r), v_r = v + a|a|/(2 j_max) the velocity
 *   reached by ramping a to 0 at once; in the frame multiplied by d (a' = d·a, Δ = d·(w − v)):
 *     peak  A = min(a_max, sqrt(j_max·Δ + a'²/2))
 *     t_0 = (A − a')/j_max (jerk +d·j_max),  t_1 = (Δ − (2A² − a'²)/(2 j_max))/A (jerk 0),
 *     t_2 = A/j_max (jerk −d·j_max).
 *   Distance of the two changes: f(vp) = dist VC(v0, a0 → vp) + dist VC(vp → 0), and with
 *   D = pf − p0 the move needs f(vp) + vp·t_3 = D.
 * Time-optimal duration T_i: the least duration over the candidates
 *   - vp = ±v_max with t_3 = (D − f(vp))/vp >= 0 (the limit reached),
 *   - every root of f(vp) = D on [−v_max, v_max] with t_3 = 0 (found by a 64-point scan of f
 *     and bisection to machine precision; f is continuous), and
 *   - the dip brakes: a jerk ramp a0 → a1 (phase 0), then VC(v1, a1 → 0) (phases 4-6), for
 *     every root a1 of their distance = D with |a1| <= min(a_max, |a0| + sqrt(4 j_max v_max))
 *     and |v| <= v_max throughout (the moves whose acceleration never returns to 0 on the
 *     way, e.g. braking less first to reach a target just past the stopping point).
 * The only switching pattern of an optimal jerk-limited move is bang-zero-bang jerk with
 * plateaus only at an active limit, which is this family (Pontryagin).
 *
 * Time synchronisation: every joint takes T = max_i T_i and all arrive together. A joint
 * with T_i < T cruises at a lower |vc| (same direction): T(vc) = TVC(v0,a0→vc) + TVC(vc→0)
 * + (D − f(vc))/vc, solved for T(vc) = T by scan and bisection (T(vc) → ∞ as vc → 0). Where
 * that family has a blocked interval, the joint takes two ramps a0 → ap → a2 and then
 * VC(v, a2 → 0) (acceleration changing sign twice without a zero plateau): for each ap the
 * shortest a2 with the distance D, and ap solved for the duration T. Only if neither works
 * does T grow, to the least duration from which on the cruise family reaches every T.
 *
 * Limits of the interface: the target is at rest (v = a = 0). Refused (IRB140_E_NONFINITE
 * or IRB140_E_INVAL, the joint and value named in err): a non-finite value, a limit <= 0,
 * |v0| > v_max, |a0| > a_max, or a start whose velocity must pass v_max whatever the jerk
 * (|v0 + a0|a0|/(2 j_max)| > v_max); a relative tolerance of 1e-9 absorbs rounding.
 *
 * Real time: irb140_online_move_plan() (setup, tens of µs for 6 joints) and
 * irb140_online_move_eval() (the per-cycle sample: a phase lookup and a cubic per joint)
 * allocate nothing, take no lock and do no I/O; every structure is fixed-size.
 */
#ifndef IRB140_ONLINE_MOVE_H
#define IRB140_ONLINE_MOVE_H

#include "irb140/core/error.h"
#include "irb140/model/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of constant-jerk phases of a joint's profile. */
#define IRB140_ONLINE_PHASES 7

/** Kinematic limits of one joint (all > 0). */
typedef struct irb140_online_limits {
    double v_max; /**< rad/s   */
    double a_max; /**< rad/s²  */
    double j_max; /**< rad/s³  */
} irb140_online_limits;

/** One joint's profile: phase k runs from t[k] to t[k+1] with jerk j[k]. */
typedef struct irb140_online_profile {
    double t[IRB140_ONLINE_PHASES + 1]; /**< s, phase boundaries, t[0] = 0, t[7] = T */
    double j[IRB140_ONLINE_PHASES];     /**< rad/s³, jerk of each phase              */
    double p[IRB140_ONLINE_PHASES + 1]; /**< rad, position at each boundary          */
    double v[IRB140_ONLINE_PHASES + 1]; /**< rad/s                                   */
    double a[IRB140_ONLINE_PHASES + 1]; /**< rad/s²                                  */
    double t_min;                       /**< s, this joint's own time-optimal duration */
} irb140_online_profile;

/** A planned move of n joints; fill with irb140_online_move_plan(). */
typedef struct irb140_online_move {
    int n;        /**< joints, 1..IRB140_MAX_DOF */
    double T;     /**< s, synchronised duration  */
    double pf[IRB140_MAX_DOF]; /**< rad, target */
    irb140_online_profile prof[IRB140_MAX_DOF];
} irb140_online_move;

/**
 * Plan the time-optimal synchronised move of n joints from (p0, v0, a0) to pf at rest.
 * v0 or a0 may be NULL (zero). err (may be NULL) names the joint and the value refused.
 * Returns 0, IRB140_E_INVAL (n, limits, a state outside the limits) or IRB140_E_NONFINITE.
 */
int irb140_online_move_plan(irb140_online_move *m, int n, const double *p0, const double *v0,
                            const double *a0, const double *pf, const irb140_online_limits *lim,
                            irb140_error *err);

/**
 * Sample the move at t (s from the plan's start): p, v, a (n values each; v, a may be NULL).
 * Before 0 the start state; after T the target at rest.
 */
void irb140_online_move_eval(const irb140_online_move *m, double t, double *p, double *v, double *a);

/** Least and greatest position of joint i over the move (*lo, *hi, rad): the boundary states
 *  and the instants where v = 0 inside a phase (a root of the phase's quadratic v(τ)). */
void irb140_online_move_range(const irb140_online_move *m, int i, double *lo, double *hi);

/** A braking move: every joint from (p0, v0, a0) to rest as fast as the limits allow,
 *  synchronised (the target is each joint's stopping point). Same returns as _plan(). */
int irb140_online_move_stop(irb140_online_move *m, int n, const double *p0, const double *v0,
                            const double *a0, const irb140_online_limits *lim, irb140_error *err);

#ifdef __cplusplus
}
#endif
#endif
