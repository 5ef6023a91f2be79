/**
 * @file feedforward.h
 * @brief The torque feed-forward a drive with its own position and velocity loops takes with
 *        its setpoints (CiA 402 CSP/CSV: 0x60B2, the torque offset), from the controller's
 *        model and the reference alone: no measured state, so no second feedback loop.
 *
 * Notation as controller.h: q*, q̇*, q̈* the reference (rad, rad/s, rad/s²); τ in N·m at the
 * joint. Per step, at the reference's instant t:
 *
 *   τ_id(t) = M(q*)q̈* + C(q*, q̇*)q̇* + G(q*) + armature·q̈*   (IRB140_FF_RIGID_BODY)
 *           + viscous·q̇* + coulomb·sign(q̇*)                      (IRB140_FF_FRICTION)
 *
 * one RNEA pass with the model's terms (irb140_rnea_ext). A drive's current follows its command
 * through a first-order lag 1/(1 + s·T_c) (drive.h): the command leads by its inverse,
 *
 *   τ_ff = τ_id + T_c·(τ_id,k − τ_id,k−1)/dt                      (IRB140_FF_LAG)
 *
 * the derivative by the backward difference over the step (the first step has none). The
 * caller chooses the instant: for a drive that applies a setpoint over the next period, its
 * middle, t + dt/2 (the torque's mean over the period to second order).
 *
 * Real-time safety: irb140_feedforward_step() allocates nothing, locks nothing, does no I/O.
 * Returns: 0, IRB140_E_INVAL (NULL, dof mismatch, dt <= 0, a negative or non-finite lag),
 * IRB140_E_NONFINITE (NaN/Inf in the reference; tau untouched).
 */
#ifndef IRB140_CONTROL_FEEDFORWARD_H
#define IRB140_CONTROL_FEEDFORWARD_H

#include "irb140/control/controller.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The terms of τ_ff, a bit set (IRB140_FF_ALL: every one). */
enum irb140_feedforward_term {
    IRB140_FF_RIGID_BODY = 1, /**< M q̈* + C q̇* + G + armature q̈*   */
    IRB140_FF_FRICTION = 2,   /**< the model's viscous + Coulomb      */
    IRB140_FF_LAG = 4,        /**< the current loop's lag, led by T_c */
    IRB140_FF_ALL = 7
};

typedef struct irb140_feedforward_config {
    int dof;
    unsigned terms;                /**< irb140_feedforward_term bits         */
    double lag[IRB140_MAX_DOF];    /**< T_c per joint, s (0: no lag to lead) */
} irb140_feedforward_config;

typedef struct irb140_feedforward_state {
    int primed;                    /**< τ_id,k−1 is set                       */
    double tau_prev[IRB140_MAX_DOF];
} irb140_feedforward_state;

/** Every term, no lag (set cfg->lag from the drives). */
void irb140_feedforward_config_default(irb140_feedforward_config *cfg, const irb140_model *model);

/** A new run: the next step has no derivative. */
void irb140_feedforward_reset(irb140_feedforward_state *st);

/** τ_ff for the reference `ref` (the model's dof long), one step of dt s after the last. */
int irb140_feedforward_step(const irb140_feedforward_config *cfg, irb140_feedforward_state *st,
                            const irb140_model *model, irb140_data *data,
                            const irb140_reference *ref, double dt, double *tau);

/** "rigid", "friction", "lag", comma-separated, or "all" / "none" into a term set; -1 if unknown. */
int irb140_feedforward_terms_parse(const char *text, unsigned *terms);

#ifdef __cplusplus
}
#endif

#endif
