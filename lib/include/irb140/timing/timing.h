/**
 * @file timing.h
 * @brief Time-optimal path parameterisation (TOPP) of a trajectory's moves under joint
 *        velocity, acceleration and torque limits, by reachability analysis (TOPP-RA:
 *        H. Pham and Q.-C. Pham, "A new approach to time-optimal path parameterization based
 *        on reachability analysis", IEEE T-RO 34(3), 2018), with the torques of the
 *        library's dynamics.
 *
 * The path. A moving segment of a trajectory is a geometric path q(s), s ∈ [0, 1] (MoveJ: a
 * line in joint space; MoveL, MoveC, Circle: IK of the Cartesian path, trajectory.h). Along
 * it q̇ = q'·ṡ and q̈ = q'·s̈ + q''·ṡ². With x = ṡ² and u = s̈ (dx/ds = 2u):
 *
 *   velocity      |q'_j|·√x <= qd_max_j              →  x <= qd_max_j² / q'_j²
 *   acceleration  |q'_j·u + q''_j·x| <= qdd_max_j
 *   torque        |a_j(s)·u + b_j(s)·x + c_j(s)| <= tau_max_j, where from
 *                 τ = M(q)·q̈ + C(q, q̇)·q̇ + G(q) + F(q̇) (dynamics.h) and C(q, q̇)q̇ quadratic in q̇:
 *                   a(s) = M(q)·q'                    = RNEA(q, 0, q')   without gravity, friction
 *                   b(s) = M(q)·q'' + C(q, q')·q'     = RNEA(q, q', q'') without gravity, friction
 *                   c(s) = G(q) + coulomb·sign(q')    (ṡ > 0; G = irb140_gravity())
 *                 Viscous friction viscous·q'·ṡ is not of this form: it is bounded by its value
 *                 at the velocity limit of the grid point, |viscous_j·q'_j|·√x_max, taken off
 *                 tau_max_j (conservative; the reference model has no friction).
 *
 * Reachability (collocation: every constraint at the grid points s_i = i/N, u constant on
 * [s_i, s_{i+1}], x_{i+1} = x_i + 2u_i/N). Backward pass: the controllable sets
 * K_N = {0}, K_i = {x >= 0 : some u meets the constraints at s_i and x + 2u/N ∈ K_{i+1}},
 * each an interval [lo_i, hi_i], the projection of a polygon in (u, x) onto x, computed exactly
 * without an LP library: the x where the least upper bound on u meets the greatest lower one
 * (a concave piecewise-linear gap, Newton's method from each end; Fourier–Motzkin elimination of
 * u, every pair of bounds, as the fallback). Forward pass: x_0 = 0, then at each step the largest u
 * that meets the constraints at s_i and keeps x_{i+1} in K_{i+1} (greedy, time-optimal on the
 * grid, Pham & Pham Theorem 1). Between grid points the constraints are not imposed; the
 * solver runs on limits scaled by (1 − margin) (default 1 %) and irb140_timing_apply()
 * verifies the whole motion at every check step at the full limits.
 *
 * Speed fraction f (`speed: max` is f = 1, `speed: 80 %` is f = 0.8, trajectory.h):
 * ṡ(s) = f·ṡ*(s), ṡ* the time-optimal profile. So every joint velocity is f times, every
 * acceleration f² times the optimal one, the duration T*÷f, and every torque
 * f²·τ* + (1 − f²)·c stays within its limit (a convex combination of two feasible torques).
 *
 * Memory: the caller owns one workspace (irb140_timing_workspace_doubles() doubles) sized by
 * the grid and the number of time-optimal segments; nothing here allocates, locks or prints.
 * The trajectory keeps pointers into the workspace's tables (trajectory.h, PROFILE_TABLE):
 * the workspace must outlive the trajectory's use.
 *
 * Returns: 0 or a negative IRB140_E_* code (error.h).
 */
#ifndef IRB140_TIMING_H
#define IRB140_TIMING_H

#include <stddef.h>
#include "irb140/trajectory/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the solver on given constraints ------------------------------------------------ */
/* (irb140_timing_apply() uses the interpolation discretisation: see irb140_topp_solve().)  */

/**
 * One constraint row at a grid point: lo <= a·u + b·x <= hi (lo may be −∞, hi +∞).
 */
typedef struct irb140_topp_row {
    double a, b, lo, hi;
} irb140_topp_row;

/**
 * TOPP-RA on a uniform grid of n intervals of width ds: `rows` constraint rows per grid point
 * (row[i·rows + r], i = 0..n), x_max[i] >= 0 the velocity bound on x = ṡ² at s_i (INFINITY:
 * none), x_0 = x_n = 0 (rest to rest). Outputs x[0..n] (ṡ²), u[0..n−1] (s̈) and, when not
 * NULL, the controllable sets' bounds k_lo[0..n], k_hi[0..n] (k_lo, k_hi may be NULL: then
 * `work` of 2(n+1) doubles holds them). On IRB140_E_UNREACHABLE (no parameterisation: the
 * empty set at grid point *where, e.g. gravity alone exceeding a torque limit) x and u are
 * undefined and *where (may be NULL) names the grid point. interp nonzero: the interpolation
 * discretisation (each step also meets the rows of s_{i+1} at its end state; toppra's default),
 * else collocation (rows at s_i only). rows <= 32.
 */
int irb140_topp_solve(int n, double ds, int rows, const irb140_topp_row *row, int interp,
                      const double *x_max, double *work, double *k_lo, double *k_hi, double *x,
                      double *u, int *where);

/**
 * The maximum velocity curve at one grid point: the largest x for which some u meets the
 * rows (no future considered), min'd with x_max; toppra's "MVC". -1 when none.
 */
double irb140_topp_mvc(int rows, const irb140_topp_row *row, double x_max);

/** Times of a profile: t_0 = 0, t_{i+1} = t_i + 2·ds/(√x_i + √x_{i+1}); sd_i = √x_i (1/s). */
int irb140_topp_times(int n, double ds, const double *x, double *sd, double *t);

/* ---- the robot's constraints along a segment ---------------------------------------- */

/** Rows per grid point of irb140_timing_path_rows(): acceleration and torque per joint. */
#define IRB140_TIMING_ROWS (2 * IRB140_MAX_DOF)

/**
 * The constraint rows and velocity bounds of segment k of `traj` on the grid s_i = i/n
 * (the equations at the top), limits scaled by `scale` (e.g. 0.99). Samples the path with
 * irb140_trajectory_path_sample(), ṡ = 1, s̈ = 0, IK seeded from the previous grid point.
 * row: (n+1)·IRB140_TIMING_ROWS; x_max: n+1; path (may be NULL): (n+1)·3·dof doubles,
 * q, q', q'' of each grid point (for export and checks).
 */
int irb140_timing_path_rows(const irb140_model *model, irb140_data *data,
                            const irb140_trajectory *traj, int k, int n, double scale,
                            irb140_topp_row *row, double *x_max, double *path);

/* ---- whole trajectories -------------------------------------------------------------- */

/** Options of irb140_timing_apply(); zero gives the defaults. */
typedef struct irb140_timing_options {
    int grid;         /**< intervals per segment N; 0: the workspace's               */
    int collocation;  /**< nonzero: collocation; 0: interpolation (default)          */
    double margin;    /**< solve at (1 − margin)·limits; 0: 0.01; < 0: none          */
    double check_dt;  /**< s, step of the final check; 0: 1e-3                       */
} irb140_timing_options;

/** Doubles of the workspace for `segments` time-optimal segments at grid N. */
size_t irb140_timing_workspace_doubles(int grid, int segments);

/** Caller-owned workspace (memory from irb140_timing_workspace_doubles()). */
typedef struct irb140_timing_workspace {
    double *mem;     /**< the caller's memory                           */
    size_t len;      /**< its length in doubles                         */
    int grid;        /**< the N it was sized for                        */
    int segments;    /**< the number of time-optimal segments it holds  */
    int used;        /**< tables filled by the last irb140_timing_apply() */
    int seg_of[IRB140_TRAJECTORY_MAX_SEGMENTS]; /**< table index → trajectory segment */
} irb140_timing_workspace;

/** Set up a workspace over `mem` (len doubles). IRB140_E_INVAL when too small. */
int irb140_timing_workspace_init(irb140_timing_workspace *ws, double *mem, size_t len, int grid,
                                 int segments);

/**
 * Time every pending segment of `traj` (built by irb140_trajectory_build(), max_speed > 0):
 * constraints of the path (irb140_timing_path_rows()), TOPP-RA, the speed fraction, the table
 * installed (irb140_trajectory_set_table()); then the whole trajectory is checked at check_dt
 * by irb140_trajectory_check() (range, qd_max, qdd_max, branch) and by
 * irb140_timing_check_torque() (RNEA, tau_max). A move that cannot run within every limit is
 * refused: traj is left not checked, `viol` and `err` name the segment, the time, the joint
 * and the limit ("tau_max", "qd_max", …; for a path with no feasible profile: the move's start
 * time and the path parameter s of the first grid point without one, e.g. where gravity alone
 * needs more than tau_max). Returns 0, IRB140_E_INVAL, IRB140_E_RANGE (workspace
 * too small), IRB140_E_JOINT_LIMIT (no profile within the limits, or a velocity, acceleration
 * or torque limit broken between grid points), an IK code (the path left its reach).
 */
int irb140_timing_apply(const irb140_model *model, irb140_data *data, irb140_trajectory *traj,
                        const irb140_timing_options *opt, irb140_timing_workspace *ws,
                        irb140_trajectory_violation *viol, irb140_error *err);

/**
 * The profile table j of the last irb140_timing_apply(): ṡ_i and the maximum velocity curve
 * √MVC_i (1/s, the limit curve at the solver's limits), n + 1 values each (pointers into ws).
 * Returns the trajectory segment or a negative code.
 */
int irb140_timing_profile(const irb140_timing_workspace *ws, int j, const double **sd,
                          const double **sd_limit);

/**
 * Torque check of a checked trajectory: every segment sampled at dt (and its end), τ by
 * irb140_rnea() of the reference (q*, q̇*, q̈*), |τ_j| <= scale·tau_max_j (scale 0 → 1).
 * On failure viol (may be NULL) and err name segment, time, joint, "tau_max", value and bound;
 * returns IRB140_E_JOINT_LIMIT. `peak` (may be NULL, dof values) receives max |τ_j|.
 */
int irb140_timing_check_torque(const irb140_model *model, irb140_data *data,
                               const irb140_trajectory *traj, double dt, double scale,
                               double *peak, irb140_trajectory_violation *viol, irb140_error *err);

#ifdef __cplusplus
}
#endif
#endif
