/**
 * @file dynamics.h
 * @brief Rigid-body dynamics of the arm: inverse and forward dynamics, M, C·q̇, G,
 *        energy and the linear parameter regressor.
 *
 * Equation of motion (joint space, dof = n):
 *
 *     τ = M(q)·q̈ + C(q, q̇)·q̇ + G(q) + F(q̇) − J(q)ᵀ·w_ext
 *
 * where M includes each joint's armature (reflected rotor inertia) on its diagonal,
 * F_i(q̇) = viscous_i·q̇_i + coulomb_i·sign(q̇_i) is joint friction, and w_ext = [f; m]
 * is a wrench the environment applies to the tool at the TCP, in {S_0}.
 * With the reference model (no armature, no friction) this is the thesis' model.
 *
 * Arrays: q, qd, qdd, tau are n long; M is n×n row-major. All functions are
 * allocation-free, lock-free and I/O-free. Returns 0, IRB140_E_INVAL (NULL or model
 * not finalized), IRB140_E_NONFINITE (NaN/Inf input; outputs untouched) or, for forward
 * dynamics, IRB140_E_NOT_POSDEF.
 */
#ifndef IRB140_DYNAMICS_H
#define IRB140_DYNAMICS_H

#include "irb140/model/data.h"
#include "irb140/model/batch.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Inverse dynamics by recursive Newton–Euler, with the model's gravity, friction and armature. */
int irb140_rnea(const irb140_model *model, irb140_data *data, const double *q,
                const double *qd, const double *qdd, double *tau);

/** Options of irb140_rnea_ext(); a zeroed struct means "everything off". */
typedef struct irb140_rnea_options {
    const double *gravity;  /**< 3, gravity in {S_0}; NULL: the model's          */
    const double *wrench;   /**< 6, [f; m] on the tool at the TCP in {S_0}; NULL: none */
    int no_gravity;         /**< nonzero: gravity zero (overrides `gravity`)       */
    int no_friction;        /**< nonzero: leave out F(q̇)                           */
    int no_armature;        /**< nonzero: leave out armature·q̈                     */
} irb140_rnea_options;

/** RNEA with a chosen gravity vector, an external wrench and terms switched off. */
int irb140_rnea_ext(const irb140_model *model, irb140_data *data, const double *q,
                    const double *qd, const double *qdd, const irb140_rnea_options *opt,
                    double *tau);

/** Joint-space mass matrix M(q) (composite rigid body algorithm), armature included. */
int irb140_crba(const irb140_model *model, irb140_data *data, const double *q, double *M);

/** Coriolis and centrifugal torques C(q, q̇)·q̇ (no gravity, no friction). */
int irb140_coriolis(const irb140_model *model, irb140_data *data, const double *q,
                    const double *qd, double *c);

/** Gravity torques G(q). */
int irb140_gravity(const irb140_model *model, irb140_data *data, const double *q, double *g);

/** Joint friction F(q̇) = viscous·q̇ + coulomb·sign(q̇). */
int irb140_friction_sign(const irb140_model *model, const double *qd, double *f);

/**
 * Forward dynamics q̈ = M⁻¹(τ − C q̇ − G − F) by CRBA and a Cholesky solve;
 * data->L holds the Cholesky factor afterwards.
 */
int irb140_forward_dynamics(const irb140_model *model, irb140_data *data, const double *q,
                            const double *qd, const double *tau, double *qdd);

/**
 * Forward dynamics by the articulated-body algorithm (O(n), no mass matrix), friction
 * and armature included. Agrees with irb140_forward_dynamics() to rounding.
 */
int irb140_aba(const irb140_model *model, irb140_data *data, const double *q,
               const double *qd, const double *tau, double *qdd);

/* ---- batched forms: n states in one call (irb140/model/batch.h: layout, kernels, status) ---- */

/**
 * irb140_rnea() for n states: q (rad), qd (rad/s), qdd (rad/s²) and tau (N·m) each hold n
 * states of dof values one after the other; tau of state k = M q̈ + C q̇ + G + F(q̇) with the
 * model's gravity, friction and armature.
 */
int irb140_rnea_batch(const irb140_model *model, irb140_batch_data *work, size_t n,
                      const double *q, const double *qd, const double *qdd, double *tau,
                      int *status);

/** irb140_crba() for n states: M holds n row-major dof×dof matrices (kg·m²), one per state. */
int irb140_crba_batch(const irb140_model *model, irb140_batch_data *work, size_t n,
                      const double *q, double *M, int *status);

/**
 * irb140_aba() for n states: q̈ (rad/s²) from q (rad), q̇ (rad/s), τ (N·m), each n × dof;
 * a state whose articulated inertia is not positive gets IRB140_E_NOT_POSDEF.
 */
int irb140_aba_batch(const irb140_model *model, irb140_batch_data *work, size_t n,
                     const double *q, const double *qd, const double *tau, double *qdd,
                     int *status);

/**
 * Kinetic energy ½ q̇ᵀ M q̇ (armature included) and potential energy −Σ m_i gᵀ c_i
 * (zero at the base origin) in J. Either output may be NULL.
 */
int irb140_energy(const irb140_model *model, irb140_data *data, const double *q,
                  const double *qd, double *kinetic, double *potential);

/* ---- linear regressor -------------------------------------------------------------- */

/** Inertial parameters per link. */
#define IRB140_LINK_PARAMS 10
/** Drive parameters per joint: armature, viscous, coulomb. */
#define IRB140_JOINT_PARAMS 3
/** Number of regressor columns for n joints. */
#define IRB140_REGRESSOR_COLS(n) ((n) * (IRB140_LINK_PARAMS + IRB140_JOINT_PARAMS))
/** Columns for the largest model. */
#define IRB140_REGRESSOR_MAX_COLS IRB140_REGRESSOR_COLS(IRB140_MAX_DOF)

/**
 * Parameter vector π (IRB140_REGRESSOR_COLS(n) long) of a model, in the regressor's order:
 *   for each link i = 1..n, 10 values about the origin of its DH frame {S_i}, axes of {S_i}:
 *     [m, m·cx, m·cy, m·cz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz]   (I about the origin: I_c + m(|c|²1 − c cᵀ))
 *   then for each joint j = 1..n: [armature_j, viscous_j, coulomb_j].
 * The payload is merged into link n.
 */
int irb140_model_parameters(const irb140_model *model, double *pi);

/**
 * Regressor Y (n × IRB140_REGRESSOR_COLS(n), row-major) with τ = Y(q, q̇, q̈)·π for the
 * model's gravity; π as in irb140_model_parameters(). Depends on the model's geometry only.
 */
int irb140_regressor(const irb140_model *model, irb140_data *data, const double *q,
                     const double *qd, const double *qdd, double *Y);

#ifdef __cplusplus
}
#endif
#endif
