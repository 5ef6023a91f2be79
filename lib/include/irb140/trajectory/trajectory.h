/**
 * @file trajectory.h
 * @brief Programs of RAPID-style moves, turned into checked trajectories that give the
 *        desired pose and joint motion, with analytic derivatives, at any time t.
 *
 * A program (irb140_program) is a start target and a list of moves: MoveJ (joint space),
 * MoveL (straight line + slerp), MoveC (circular arc through a via point + slerp), Circle
 * (an arc of a given angle about a centre, the thesis' circles), WaitTime. All moves stop at
 * their target (zone `fine`). irb140_trajectory_build() turns it into timed segments and
 * checks the whole motion; only a checked trajectory can be sampled.
 *
 * Time scaling. Each moving segment of duration T follows a path parameter s(τ), τ = t − t0,
 * from s(0) = 0 to s(T) = 1 with ṡ(0) = ṡ(T) = 0, made of constant-jerk pieces:
 *   accel phase [0, ta]: s̈ ramps 0 → a over tj, holds a, ramps a → 0 over tj;
 *   cruise [ta, T − ta]: ṡ = v;  decel phase: the mirror image, s(T − τ) = 1 − s(τ).
 *   v = 1/(T − ta),  a = v/(ta − tj),  jerk j = a/tj.
 *   IRB140_PROFILE_PULSE      ta = T/2, tj = 0: s̈ = +4/T² then −4/T² (the thesis' profile).
 *   IRB140_PROFILE_TRAPEZOID  ta = f·T (f = accel_fraction, default 1/3), tj = 0.
 *   IRB140_PROFILE_JERK       ta = f·T (default 1/2), tj = g·ta (g = jerk_fraction, default 1/2):
 *                             continuous s̈, bounded jerk (double-S).
 *   IRB140_PROFILE_TABLE      a tabulated profile on the grid s_i = i/n (i = 0..n): ṡ_i at s_i
 *                             reached at time t_i, s̈ constant on [s_i, s_{i+1}]:
 *                               u_i = (ṡ_{i+1}² − ṡ_i²)/(2/n),  t_{i+1} − t_i = 2/(n(ṡ_i + ṡ_{i+1})),
 *                               s = s_i + ṡ_i·τ' + u_i·τ'²/2, ṡ = ṡ_i + u_i·τ', τ' = τ − t_i.
 *                             The arrays are the caller's (a time-optimal profile of the timing
 *                             layer, timing.h) and must outlive every use of the trajectory.
 * s̈ is right-continuous: at a switching instant the value after the switch is returned.
 *
 * Paths (all in {S_0}, m, rad):
 *   line   p(s) = p0 + s·(p1 − p0)
 *   arc    p(s) = c + r·(cos φ·e1 + sin φ·e2),  φ = s·angle  (e1 towards the start,
 *          e2 = n × e1, n the unit normal; angle > 0 is counter-clockwise about n)
 *   orientation: slerp  quat(s) = exp(s·θ/2·u) ⊗ quat0, u the world-frame axis and θ ∈ [0, π]
 *          the angle of quat1 ⊗ quat0⁻¹ (quat1's sign chosen nearer quat0), so ω = θ·ṡ·u,
 *          ω̇ = θ·s̈·u, quaṫ = ½ [0, ω] ⊗ quat, quaẗ = ½ [0, ω̇] ⊗ quat + ½ [0, ω] ⊗ quaṫ.
 *   MoveJ  q(s) = q0 + s·(q1 − q0); the pose and its derivatives follow from FK,
 *          ṗ = J q̇ and p̈ = J q̈ + J̇ q̇.
 *   Fourier (excitation, Swevers' finite Fourier series; τ = t − t0, ω = 2π·frequency,
 *          H = harmonics, q_s the joints at the segment's start):
 *            q_i(τ)  = q_s,i + Σ_k [ a_ik/(kω)·sin(kωτ) − b_ik/(kω)·(cos(kωτ) − 1) ]
 *            q̇_i(τ)  = Σ_k [ a_ik·cos(kωτ) + b_ik·sin(kωτ) ]
 *            q̈_i(τ)  = Σ_k kω·[ −a_ik·sin(kωτ) + b_ik·cos(kωτ) ]
 *          for `periods` whole periods (T = periods/frequency). It starts and ends at rest
 *          at q_s, which the build checks: Σ_k a_ik = 0 and Σ_k k·b_ik = 0 for every joint
 *          (within 1e-9 rad/s). Pose and derivatives from FK as for MoveJ; s = τ/T.
 * Quaternion signs are continuous over the whole trajectory (each segment starts with the
 * previous segment's end quaternion; FK-derived quaternions use irb140_quat_make_continuous).
 *
 * Joint reference of a Cartesian segment: q* = irb140_ik_nearest() seeded with the previous
 * sample (the cursor), so the configuration branch never changes; q̇* = J⁺_λ [v; ω] by
 * irb140_diffik_velocity() and q̈* = J⁺_λ ([a; ω̇] − J̇ q̇*) by irb140_diffik_acceleration(),
 * with damping only below the trajectory's sigma threshold (default 1e-3: near the singular
 * home pose, where axes 4 and 6 align; elsewhere the inverse is exact).
 *
 * Real-time use: irb140_trajectory_sample() and irb140_trajectory_cartesian() allocate
 * nothing, take no lock and do no I/O; every structure here is fixed-size and caller-owned.
 *
 * Returns: 0 or a negative IRB140_E_* code (error.h).
 */
#ifndef IRB140_TRAJECTORY_H
#define IRB140_TRAJECTORY_H

#include "irb140/model/data.h"
#include "irb140/kinematics/ik.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of moves in a program and of segments in a trajectory. */
#define IRB140_TRAJECTORY_MAX_SEGMENTS 64
/** Length of move/segment names, NUL included. */
#define IRB140_TRAJECTORY_NAME 32
/** Largest number of harmonics of a Fourier (excitation) move. */
#define IRB140_FOURIER_MAX_HARMONICS 6

/* ---- time scaling ------------------------------------------------------------------ */

typedef enum irb140_profile {
    IRB140_PROFILE_PULSE = 0,     /**< bang-bang acceleration (thesis)   */
    IRB140_PROFILE_TRAPEZOID = 1, /**< trapezoidal velocity              */
    IRB140_PROFILE_JERK = 2,      /**< jerk-limited double-S             */
    IRB140_PROFILE_TABLE = 3      /**< tabulated ṡ(s) (time-optimal, timing.h) */
} irb140_profile;

/** A time scaling s(τ) on [0, T]; fill with irb140_time_scaling_init(). */
typedef struct irb140_time_scaling {
    double T;  /**< s, duration > 0                   */
    double ta; /**< s, acceleration phase, (0, T/2]   */
    double tj; /**< s, jerk ramp, [0, ta/2]           */
    double v;  /**< 1/s, cruise (peak) ṡ              */
    double a;  /**< 1/s², peak s̈                      */
    double j;  /**< 1/s³, jerk during ramps (0: none) */
    int table_n;             /**< TABLE: grid intervals n (0: not a table)          */
    const double *table_sd;  /**< TABLE: ṡ_i, n + 1 values, 1/s (caller-owned)        */
    const double *table_t;   /**< TABLE: t_i, n + 1 values, s; t_0 = 0, t_n = T         */
} irb140_time_scaling;

/**
 * Set up a profile of duration T. accel_fraction (ta/T, in (0, 0.5]) and jerk_fraction
 * (tj/ta, in (0, 0.5]) are used by the profiles that have them; 0 selects the default.
 * Returns 0 or IRB140_E_INVAL (T <= 0 or non-finite, fractions out of range, unknown profile).
 */
int irb140_time_scaling_init(irb140_time_scaling *ts, int profile, double T,
                             double accel_fraction, double jerk_fraction);

/**
 * Set up a tabulated profile (IRB140_PROFILE_TABLE) from ṡ at n + 1 grid points and the
 * times t_i; keeps the pointers. Returns 0 or IRB140_E_INVAL (n < 1, a NULL array, ṡ < 0 or
 * not finite, times not increasing from t_0 = 0).
 */
int irb140_time_scaling_table(irb140_time_scaling *ts, int n, const double *sd, const double *t);

/** Peak ṡ·T of a profile (2 for the pulse): T = factor·L/v_max for a path of length L. */
double irb140_time_scaling_peak_factor(int profile, double accel_fraction, double jerk_fraction);

/** s, ṡ, s̈ at τ (clamped to [0, T]: 0 before, 1 after, with zero derivatives). */
void irb140_time_scaling_eval(const irb140_time_scaling *ts, double tau, double s[3]);

/* ---- programs ---------------------------------------------------------------------- */

typedef enum irb140_move_type {
    IRB140_MOVE_J = 1,      /**< joint interpolation to a target           */
    IRB140_MOVE_L = 2,      /**< straight line + slerp to a target          */
    IRB140_MOVE_C = 3,      /**< arc through `via` to a target + slerp      */
    IRB140_MOVE_CIRCLE = 4, /**< arc of `angle` about `centre`, axis `normal` */
    IRB140_MOVE_WAIT = 5,   /**< hold for `duration`                        */
    IRB140_MOVE_FOURIER = 6 /**< joint-space finite Fourier series (excitation) */
} irb140_move_type;

/** Coefficients of a Fourier move (see the top of this file); fixed size. */
typedef struct irb140_fourier {
    double frequency;  /**< Hz, base frequency f = ω/2π, > 0                     */
    int periods;       /**< whole periods to run, >= 1                          */
    int harmonics;     /**< H, 1..IRB140_FOURIER_MAX_HARMONICS                  */
    double a[IRB140_MAX_DOF][IRB140_FOURIER_MAX_HARMONICS]; /**< rad/s, cosine terms of q̇ */
    double b[IRB140_MAX_DOF][IRB140_FOURIER_MAX_HARMONICS]; /**< rad/s, sine terms of q̇   */
} irb140_fourier;

/**
 * Joints, rates and accelerations of a Fourier series at local time tau from q_start
 * (the equations at the top of this file); any output may be NULL. `dof` joints.
 */
void irb140_fourier_eval(const irb140_fourier *f, int dof, const double *q_start, double tau,
                         double *q, double *qd, double *qdd);

typedef enum irb140_target_kind {
    IRB140_TARGET_JOINTS = 1, /**< q (rad), like RAPID's jointtarget          */
    IRB140_TARGET_POSE = 2    /**< TCP pose [x y z a b c d] (robtarget)       */
} irb140_target_kind;

typedef struct irb140_target {
    int kind;                 /**< irb140_target_kind                          */
    double q[IRB140_MAX_DOF]; /**< rad, kind JOINTS                            */
    double pose[7];           /**< m and unit quaternion (normalised), kind POSE */
} irb140_target;

/** One move. Zero what you do not use; irb140_move_init() sets the defaults. */
typedef struct irb140_move {
    int type;                    /**< irb140_move_type                                  */
    char name[IRB140_TRAJECTORY_NAME]; /**< label for messages ("" → "moves[i]")              */
    int line;                    /**< line in the program file, 0 when not from a file  */
    irb140_target to;            /**< MoveJ/MoveL/MoveC target; Circle: only its quaternion
                                      is used when kind is POSE (slerp to it), else held */
    double via[3];               /**< MoveC: a point on the arc, m                       */
    double centre[3];            /**< Circle: centre, m                                  */
    double normal[3];            /**< Circle: axis (normalised; default +z0)             */
    double angle;                /**< Circle: swept angle, rad (2π: full circle)         */
    double duration;             /**< s; > 0 fixes the time, 0 derives it from the speeds */
    double speed;                /**< TCP speed limit, m/s (v300 = 0.3); 0 = none        */
    double rot_speed;            /**< orientation speed limit, rad/s; 0 = none           */
    double joint_speed;          /**< fraction of each qd_max (MoveJ), (0, 1]; 0 = 1     */
    int profile;                 /**< irb140_profile                                     */
    double accel_fraction;       /**< 0 = profile default                                */
    double jerk_fraction;        /**< 0 = profile default                                */
    double max_speed;            /**< `speed: max` (1) or `speed: 80 %` (0.8): fraction f of
                                      the time-optimal profile, (0, 1]; 0 = not time-optimal.
                                      The build leaves such a segment pending (below).      */
    irb140_fourier fourier;      /**< Fourier: the series (duration = periods/frequency) */
} irb140_move;

/** A program: start target and moves (the in-memory form of docs/trajectory-program.md). */
typedef struct irb140_program {
    char name[64];
    char file[256];             /**< source file (set by the loader, "" in code); errors name it */
    irb140_target start;
    int count;
    irb140_move move[IRB140_TRAJECTORY_MAX_SEGMENTS];
} irb140_program;

/** Zero `mv`, set its type and the defaults (pulse profile, normal +z0). */
void irb140_move_init(irb140_move *mv, int type);

/**
 * The thesis test trajectory (reference §5), built in code: start at q = 0 (home), then for
 * r = 0.05, 0.10, 0.15 m: MoveL to (0.55 + r, 0, 0.3) with quaternion (0, 0, 1, 0), a full
 * Circle about (0.55, 0, 0.3), MoveL home (quaternion (√2/2, 0, √2/2, 0)), and, after the
 * first two circles when `waits` is nonzero, WaitTime 1 s. 2 s per move, pulse profile.
 * trajectories/thesis.yaml is the same program as a file.
 */
void irb140_program_thesis(irb140_program *prog, int waits);

/* ---- trajectories ------------------------------------------------------------------ */

/** One timed segment (filled by irb140_trajectory_build(); read-only). */
typedef struct irb140_segment {
    int type;                      /**< irb140_move_type                     */
    int move;                      /**< index of its move in the program     */
    int line;                      /**< program file line or 0               */
    char name[IRB140_TRAJECTORY_NAME];   /**< move name or "moves[i]"              */
    double t0;                     /**< s, start time                        */
    double T;                      /**< s, duration                          */
    irb140_time_scaling ts;        /**< path parameter                       */
    double p0[3], p1[3];           /**< m, start and end TCP positions       */
    double quat0[4], quat1[4];     /**< start and end quaternions (continuous signs) */
    double rot_axis[3];            /**< slerp axis u in {S_0}                */
    double rot_angle;              /**< slerp angle θ, rad                   */
    double centre[3], e1[3], e2[3];/**< arc: centre and in-plane unit axes   */
    double radius;                 /**< arc radius, m                        */
    double angle;                  /**< arc angle, rad (signed about n = e1 × e2) */
    double length;                 /**< TCP path length, m                   */
    double q0[IRB140_MAX_DOF];     /**< rad, joints at the start             */
    double q1[IRB140_MAX_DOF];     /**< rad, joints at the end               */
    double max_speed;              /**< the move's max_speed (0: not time-optimal) */
    int pending;                   /**< 1: time-optimal timing not yet installed  */
    irb140_fourier fourier;        /**< Fourier segments: the series (from q0) */
} irb140_segment;

typedef struct irb140_trajectory {
    int dof;
    int count;                                   /**< segments                        */
    double duration;                             /**< s, end of the last segment      */
    irb140_dls_options dls;                      /**< damping of the joint reference  */
    int checked;                                 /**< set by a successful build/check */
    int pending;                                 /**< segments awaiting a timing table */
    irb140_segment seg[IRB140_TRAJECTORY_MAX_SEGMENTS];
} irb140_trajectory;

/** Options of irb140_trajectory_build(); a zeroed struct gives the defaults. */
typedef struct irb140_trajectory_options {
    double check_dt;        /**< s, check step; default 1e-3                               */
    int skip_waits;         /**< nonzero: leave out every WaitTime move                    */
    irb140_dls_options dls; /**< zero: sigma_threshold = lambda_max = 1e-3                 */
    double limit_scale;     /**< check against scale·(qd_max, qdd_max); 0 = 1             */
} irb140_trajectory_options;

/** What the check found wrong (filled on failure). */
typedef struct irb140_trajectory_violation {
    int code;                     /**< IRB140_E_JOINT_LIMIT, _UNREACHABLE, _SINGULAR, _RANGE */
    int segment;                  /**< segment index                        */
    int move;                     /**< move index in the program            */
    int line;                     /**< program file line or 0               */
    char name[IRB140_TRAJECTORY_NAME];  /**< segment name                         */
    double t;                     /**< s, trajectory time                   */
    int joint;                    /**< 1-based joint, 0 when none           */
    const char *limit;            /**< "q_min", "q_max", "qd_max", "qdd_max", "reach",
                                       "branch" (static string)             */
    double value;                 /**< offending value (rad, rad/s, rad/s²) */
    double bound;                 /**< the limit it broke                   */
} irb140_trajectory_violation;

/**
 * Build and check a trajectory from a program for `model` (dof 6, IRB 140 structure).
 * Segment timing: duration when given, else the smallest T meeting the TCP speed, the
 * orientation speed and (MoveJ) the joint speeds, at the profile's peak ṡ. Then every
 * segment is sampled at check_dt (and at its end) with the joint reference of
 * irb140_trajectory_sample(), checking reachability, the joint range [q_min, q_max],
 * |q̇| <= qd_max, |q̈| <= qdd_max and branch continuity (no joint moves more than
 * 2·qd_max·check_dt between samples).
 * On failure `out` is untouched, `viol` (may be NULL) and `err` (may be NULL; key =
 * "moves[i]", line = the move's line, message naming segment, time, joint and limit)
 * say what; returns IRB140_E_INVAL (bad program), IRB140_E_RANGE (too many segments,
 * degenerate arc), IRB140_E_UNREACHABLE, IRB140_E_JOINT_LIMIT (range, velocity or
 * acceleration limit) or IRB140_E_SINGULAR (branch jump).
 */
int irb140_trajectory_build(const irb140_model *model, const irb140_program *prog,
                            const irb140_trajectory_options *opt, irb140_trajectory *out,
                            irb140_trajectory_violation *viol, irb140_error *err);

/*
 * Time-optimal moves (max_speed > 0). The build cannot time them (it knows no dynamics): it
 * gives each one a slow provisional timing, checks only its geometry (reach, joint range and
 * branch continuity, not q̇/q̈) and leaves it pending; a trajectory with pending segments is
 * not checked and cannot be sampled. The timing layer (irb140_timing_apply(), timing.h)
 * computes the profiles, installs them with irb140_trajectory_set_table() and re-checks.
 */

/**
 * Install a tabulated profile (irb140_time_scaling_table()) on segment k: its duration
 * becomes t[n], the later segments' start times move, the trajectory's `checked` is cleared
 * (run irb140_trajectory_check()) and the segment is no longer pending.
 * Returns 0, IRB140_E_INVAL (bad k, a WaitTime or Fourier segment, a bad table).
 */
int irb140_trajectory_set_table(irb140_trajectory *traj, int k, int n, const double *sd,
                                const double *t);

/**
 * Re-check a built trajectory against `model`'s limits (e.g. another model); on success sets
 * traj->checked (unless moves are still pending: their geometry only is checked), on failure
 * clears it. Same checks and codes as irb140_trajectory_build().
 */
int irb140_trajectory_check(const irb140_model *model, irb140_data *data,
                            irb140_trajectory *traj, double check_dt, double limit_scale,
                            irb140_trajectory_violation *viol, irb140_error *err);

/** Index of the segment active at t (right-continuous; clamped to [0, count − 1]). */
int irb140_trajectory_segment_at(const irb140_trajectory *traj, double t, int hint);

/** Caller-owned sampling state: the previous sample, for branch and sign continuity. */
typedef struct irb140_trajectory_cursor {
    int valid;                /**< 0: start fresh (seed from the segment's q0) */
    int segment;              /**< last segment (a search hint)                */
    double q[IRB140_MAX_DOF]; /**< last q*                                     */
    double quat[4];           /**< last quaternion                             */
} irb140_trajectory_cursor;

/** One reference sample. */
typedef struct irb140_trajectory_point {
    double t;                   /**< s                                        */
    int segment;                /**< active segment                           */
    double s[3];                /**< path parameter s, ṡ, s̈                  */
    double pose[7];             /**< [x y z a b c d]                          */
    double pose_d[7];           /**< its time derivative                      */
    double pose_dd[7];          /**< second derivative                        */
    double twist[6];            /**< [v; ω] of the TCP in {S_0}, m/s, rad/s    */
    double accel[6];            /**< [a; ω̇], m/s², rad/s²                      */
    double q[IRB140_MAX_DOF];   /**< q*, rad       (irb140_trajectory_sample) */
    double qd[IRB140_MAX_DOF];  /**< q̇*, rad/s                               */
    double qdd[IRB140_MAX_DOF]; /**< q̈*, rad/s²                              */
} irb140_trajectory_point;

/** Reset a cursor (the next sample seeds IK from the segment's stored q0). */
void irb140_trajectory_cursor_reset(irb140_trajectory_cursor *cur);

/**
 * The full reference at time t: Cartesian part as irb140_trajectory_cartesian(), then q*, q̇*,
 * q̈* as described at the top. Before 0 and after `duration` the start/end is held at rest.
 * `cur` (may be NULL: every call seeds from the segment's q0) is updated.
 * Returns 0, IRB140_E_STATE (not checked), IRB140_E_INVAL, IRB140_E_NONFINITE, or an IK
 * code (cannot happen on a checked trajectory sampled with its own model).
 */
int irb140_trajectory_sample(const irb140_trajectory *traj, const irb140_model *model,
                             irb140_data *data, double t, irb140_trajectory_cursor *cur,
                             irb140_trajectory_point *out);

/**
 * Only the Cartesian reference (t, segment, s, pose, pose_d, pose_dd, twist, accel) at t;
 * q, qd, qdd are set only for MoveJ, Fourier and WaitTime segments (else left as they were).
 * `model`/`data` are needed for MoveJ and Fourier segments (FK). `quat_prev` (may be NULL) is used
 * for the sign of FK-derived quaternions.
 */
int irb140_trajectory_cartesian(const irb140_trajectory *traj, const irb140_model *model,
                                irb140_data *data, double t, const double quat_prev[4],
                                irb140_trajectory_point *out);

/**
 * The reference of segment k at path parameter s ∈ [0, 1] moving at ṡ = s_d, s̈ = s_dd, as
 * irb140_trajectory_sample() computes it (IK seeded with `cur`, may be NULL): with s_d = 1,
 * s_dd = 0 the outputs qd and qdd are the path derivatives q'(s) and q''(s). Works on a
 * built trajectory whether checked or pending. Not for WaitTime or Fourier segments.
 * Returns 0, IRB140_E_INVAL, IRB140_E_NONFINITE or an IK code.
 */
int irb140_trajectory_path_sample(const irb140_trajectory *traj, const irb140_model *model,
                                  irb140_data *data, int k, double s, double s_d, double s_dd,
                                  irb140_trajectory_cursor *cur, irb140_trajectory_point *out);

#ifdef __cplusplus
}
#endif
#endif
