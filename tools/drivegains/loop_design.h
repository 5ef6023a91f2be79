/*
 * Design of a drive's cascaded loops (lib drive_loop.h) from the identified model, and their
 * analysis: the method is docs/controllers.md, "Drive loops".
 *
 * One joint seen by its drive: a rigid inertia J = M_ii(q) + A_i (CRBA of the model, the
 * armature A_i = N²·J_r included) with viscous friction b, driven through the current loop's
 * first-order lag T_c: J·q̈ = τ − b·q̇, T_c·τ̇ = u − τ (joint side, N·m, rad). The loops run
 * every T_d and hold u over T_d (zero-order hold), from q, q̇ sampled at the tick. Coulomb
 * friction, noise and quantisation are left out of the linear analysis.
 *
 * Discrete loop transfer functions (exact: the plant's step-invariant discretisation
 * Φ = e^{A·T_d}, Γ = ∫₀^{T_d} e^{A·s}B ds, H(z) = (zI − Φ)⁻¹Γ for q and q̇):
 *   C(z)  = K_v·(1 + (T_d/T_i)/(z − 1))             the PI as drive_loop.c computes it
 *   L_v   = C·H_q̇                                    velocity loop, opened at q̇
 *   L_p   = K_p·C·H_q / (1 + C·H_q̇)                  position loop, opened at q
 * Gain margin: 1/|L| where the phase first falls through −180° (< 1: unstable); phase margin:
 * 180° + ∠L at |L| = 1.
 *
 * Loop shaping (continuous approximation, the hold as a delay T_d/2):
 *   velocity crossover ω_v at the smallest inertia J_min from
 *     atan(ω_v·T_i) − atan(ω_v·T_c) − ω_v·T_d/2 = φ_m  (the phase margin wanted),
 *     with T_i = 4/ω_v,low, ω_v,low = ω_v·J_min/J_max (the crossover at the largest inertia);
 *   K_v = J_min·ω_v,  T_i = 4·J_max/K_v,  K_p = ω_v,low / position_ratio.
 */
#ifndef IRB140_TOOLS_LOOP_DESIGN_H
#define IRB140_TOOLS_LOOP_DESIGN_H

#include "irb140/irb140.h"
#include "irb140/drive/drive.h"
#include "irb140/drive/drive_loop.h"

typedef struct loop_plant {
    double J;   /* kg·m² at the joint, armature included */
    double b;   /* N·m·s/rad */
    double tc;  /* s, current loop time constant (0: none) */
    double td;  /* s, drive loop period */
} loop_plant;

typedef struct loop_margins {
    double gm;      /* gain margin (factor; INFINITY when the phase never crosses −180°) */
    double w180;    /* rad/s where it does */
    double pm_deg;  /* phase margin, degrees */
    double wc;      /* rad/s, gain crossover */
} loop_margins;

typedef struct loop_step {
    double overshoot; /* fraction of the step */
    double settle;    /* s: the last time |q − step| > 2 % of the step */
    double tail;      /* max |q − step| / step over the run's last quarter */
} loop_step;

typedef struct loop_spec {
    double pm_deg;          /* phase margin wanted at J_min (default 55) */
    double position_ratio;  /* ω_v,low / K_p (default 4) */
} loop_spec;

/* min/max over a grid of `points` poses per joint 2..6 (q_1 does not change M) of
   M_ii(q) + A_i, for each joint. Returns 0 or a library error. */
int loop_inertia_range(const irb140_model *m, const irb140_drive_profile *p, int points, double *jmin, double *jmax);
/* The gains for a joint with inertias in [lo.J, hi.J] (same b, tc, td); tau_max as given. */
void loop_design(const loop_plant *lo, const loop_plant *hi, const loop_spec *spec, double tau_max,
                 irb140_drive_loop_gains *g);
/* Margins of the velocity loop (position = 0) or the position loop (position = 1). */
void loop_margins_of(const loop_plant *pl, const irb140_drive_loop_gains *g, int position, loop_margins *out);
/* A small position step (no saturation) through drive_loop.c, the current lag and the rigid
   inertia (integrated 16 times per T_d) for `duration` s; trace (may be NULL) gets q/step at
   each tick (n = duration/T_d values). */
void loop_step_response(const loop_plant *pl, const irb140_drive_loop_gains *g, double duration, double *trace,
                        loop_step *out);
/* The settling bound of the designed position loop: 2·ln(50)/K_p (twice the 2 % settling of
   a first-order loop at K_p). */
double loop_settle_bound(const irb140_drive_loop_gains *g);

#endif
