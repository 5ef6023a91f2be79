/**
 * @file model.h
 * @brief The robot description: an immutable model built once, read by every algorithm.
 *
 * Conventions (all SI: m, rad, kg, s, N·m):
 *  - Standard Denavit–Hartenberg: A_i = Rz(theta_offset_i + q_i) · Tz(d_i) · Tx(a_i) · Rx(alpha_i);
 *    T = A_1 ··· A_n maps the flange frame {S_n} into the base frame {S_0} (z0 up, x0 forward).
 *  - The tool frame (TCP) is {S_n} · Tz(tool_length): L_h of the reference.
 *  - Link i's inertial data are in its own DH frame {S_i}: centre of mass `com` and the
 *    inertia tensor about the centre of mass, axes of {S_i}, stored as
 *    {Ixx, Iyy, Izz, Iyz, Ixz, Ixy}; the tensor is [[Ixx,Ixy,Ixz],[Ixy,Iyy,Iyz],[Ixz,Iyz,Izz]]
 *    (products exactly as listed, no extra minus signs).
 *  - The payload is a rigid body fixed to the flange; its COM and inertia are in {S_n}.
 *  - gravity is the gravitational acceleration vector in {S_0}: (0, 0, -9.80665) by default.
 *
 * Lifecycle: fill an irb140_model (irb140_model_reference(), irb140_model_load() or by hand),
 * then irb140_model_finalize() validates it and computes the derived quantities the
 * algorithms use. After that, treat the model as read-only; all algorithms take it as
 * `const irb140_model *` and keep no hidden state.
 */
#ifndef IRB140_MODEL_H
#define IRB140_MODEL_H

#include "irb140/core/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of joints a model may have (the IRB 140 has 6). */
#define IRB140_MAX_DOF 6

/** Rigid-body inertial parameters. */
typedef struct irb140_inertial {
    double mass;        /**< kg, >= 0                                          */
    double com[3];      /**< m, centre of mass in the body's frame             */
    double inertia[6];  /**< kg·m², about the COM: Ixx, Iyy, Izz, Iyz, Ixz, Ixy */
} irb140_inertial;

/** One link and the joint that moves it (joint i moves link i about z_{i-1}). */
typedef struct irb140_link {
    /* Geometry (standard DH) */
    double theta_offset; /**< rad, added to q_i: theta_i = q_i + theta_offset */
    double d;            /**< m                                               */
    double a;            /**< m                                               */
    double alpha;        /**< rad                                             */
    /* Inertia of the link, in {S_i} */
    irb140_inertial body;
    /* Limits */
    double q_min, q_max; /**< rad, position range                             */
    double qd_max;       /**< rad/s, |q̇| limit                                */
    double qdd_max;      /**< rad/s², |q̈| limit used by trajectory checks      */
    double tau_max;      /**< N·m, |τ| limit (actuator saturation)            */
    double slew_max;     /**< N·m/s, |τ̇| limit (actuator slew rate)           */
    /* Joint-side drive terms (0 in the thesis model) */
    double armature;     /**< kg·m², rotor inertia reflected to the joint (k²·J_rotor) */
    double viscous;      /**< N·m·s/rad, viscous friction coefficient          */
    double coulomb;      /**< N·m, Coulomb friction magnitude                  */
} irb140_link;

/**
 * Derived quantities, filled by irb140_model_finalize(); read-only for users.
 *
 * Internally the algorithms use, for each joint i, the "joint frame" B_i = {S_{i-1}}·Rz(θ_i):
 * its z axis is joint i's axis, its origin is on that axis, and link i is fixed in it.
 * B_{i-1} → B_i is Tz(d_{i-1})·Tx(a_{i-1})·Rx(α_{i-1})·Rz(θ_i), so the only variable
 * part of each step is one rotation about z.
 */
typedef struct irb140_model_derived {
    double parent_a[IRB140_MAX_DOF];     /**< a_{i-1} (0 for i = 1)              */
    double parent_d[IRB140_MAX_DOF];     /**< d_{i-1} (0 for i = 1)              */
    double parent_ca[IRB140_MAX_DOF];    /**< cos α_{i-1} (1 for i = 1)          */
    double parent_sa[IRB140_MAX_DOF];    /**< sin α_{i-1} (0 for i = 1)          */
    double ca[IRB140_MAX_DOF];           /**< cos α_i                            */
    double sa[IRB140_MAX_DOF];           /**< sin α_i                            */
    /* Spatial inertia of body i (the last one with the payload) in B_i, about B_i's origin */
    double mass[IRB140_MAX_DOF];         /**< kg                                 */
    double h[IRB140_MAX_DOF][3];         /**< kg·m, first moment m·c             */
    double inertia[IRB140_MAX_DOF][6];   /**< kg·m² about origin: xx yy zz yz xz xy */
} irb140_model_derived;

/** The robot description. */
typedef struct irb140_model {
    char name[64];                    /**< free text, e.g. "ABB IRB 140"              */
    int dof;                          /**< number of joints, 1..IRB140_MAX_DOF        */
    irb140_link link[IRB140_MAX_DOF]; /**< link[0] is link 1                          */
    double tool_length;               /**< m, L_h along z of the flange               */
    irb140_inertial payload;          /**< fixed to the flange, in {S_n}; mass 0 = none */
    double gravity[3];                /**< m/s² in {S_0}                              */
    int finalized;                    /**< set by irb140_model_finalize()             */
    irb140_model_derived derived;     /**< set by irb140_model_finalize()             */
} irb140_model;

/** Standard gravity, m/s². */
#define IRB140_G0 9.80665

/**
 * Fill `model` with the reference ABB IRB 140 (DH table, masses, inertias, limits of the
 * reference document; tool_length 0, no payload) and finalize it. Cannot fail.
 */
void irb140_model_reference(irb140_model *model);

/**
 * Validate `model` and compute model->derived. On error returns IRB140_E_MODEL, fills
 * `err` (may be NULL) with the key and reason, and leaves model->finalized = 0.
 */
int irb140_model_finalize(irb140_model *model, irb140_error *err);

/**
 * Check a description without changing it: dof in range; every number finite; masses
 * >= 0; inertia tensors symmetric positive definite (positive semi-definite allowed only
 * for a zero-mass body) and satisfying the triangle inequality (Ixx+Iyy >= Izz, ...
 * of the principal moments); q_min < q_max; velocity, acceleration, torque and slew limits
 * > 0; armature, viscous, coulomb >= 0; tool_length >= 0.
 * Returns 0 or IRB140_E_MODEL with `err` (may be NULL) naming the key, e.g. links[2].mass.
 */
int irb140_model_validate(const irb140_model *model, irb140_error *err);

/**
 * Load a model from a YAML file (format: docs/model-file.md), validate and finalize it.
 * On any error `out` is left untouched and `err` names the file, line, key and reason.
 * Returns 0, IRB140_E_IO (cannot open/read), IRB140_E_PARSE (YAML syntax, missing or unknown
 * key, wrong type, non-finite number), IRB140_E_MODEL (parsed but invalid: see
 * irb140_model_validate()), IRB140_E_INVAL (NULL argument) or IRB140_E_NOMEM.
 */
int irb140_model_load(const char *path, irb140_model *out, irb140_error *err);

/** As irb140_model_load(), from a buffer; `name` is used as the file name in errors. */
int irb140_model_load_string(const char *text, unsigned long length, const char *name,
                             irb140_model *out, irb140_error *err);

/**
 * Write `model` to `path` in the same YAML format, with full double precision (a load of
 * the written file reproduces the model bit for bit). Returns 0, IRB140_E_IO (with the path
 * and the system's reason in `err`) or IRB140_E_INVAL (NULL, dof outside 1..6).
 */
int irb140_model_save(const irb140_model *model, const char *path, irb140_error *err);

/* ---- payload file (docs/model-file.md, "Payload file") ---------------------------------
 * A payload is a rigid body fixed to the flange: mass (kg), COM in the flange frame {S_n} (m)
 * and inertia about the COM, axes of {S_n} (kg·m², {xx, yy, zz, yz, xz, xy}). Put into a
 * model's `payload` and finalized, it is lumped into link n's spatial inertia (model->derived),
 * which every dynamics algorithm (RNEA, CRBA, ABA, G, the regressor's π) reads.
 */

/**
 * Check a payload as irb140_model_validate() checks a body: finite numbers, mass >= 0,
 * inertia positive definite (zero for mass 0), principal moments obeying the triangle
 * inequality. Keys in `err`: mass, com, inertia. Returns 0 or IRB140_E_MODEL.
 */
int irb140_payload_validate(const irb140_inertial *payload, irb140_error *err);

/**
 * Load a payload file (`format: irb140-payload/1`, keys mass, com, inertia, all required) and
 * validate it. On error `out` is untouched and `err` has file, line, key and reason. Returns 0,
 * IRB140_E_IO, IRB140_E_PARSE, IRB140_E_MODEL, IRB140_E_INVAL or IRB140_E_NOMEM.
 */
int irb140_payload_load(const char *path, irb140_inertial *out, irb140_error *err);

/** As irb140_payload_load(), from a buffer; `name` is the file name in errors. */
int irb140_payload_load_string(const char *text, unsigned long length, const char *name,
                               irb140_inertial *out, irb140_error *err);

/**
 * Write a payload file with full double precision (a load gives it back bit for bit);
 * `comment` (may be NULL) is written first, each of its lines prefixed with "# ".
 * Returns 0, IRB140_E_IO or IRB140_E_INVAL.
 */
int irb140_payload_save(const irb140_inertial *payload, const char *comment, const char *path,
                        irb140_error *err);

/** 3×3 symmetric inertia {xx,yy,zz,yz,xz,xy} as a row-major matrix. */
void irb140_inertia_to_matrix(const double inertia[6], double I[9]);

#ifdef __cplusplus
}
#endif
#endif
