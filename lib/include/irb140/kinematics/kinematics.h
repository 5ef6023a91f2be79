/**
 * @file kinematics.h
 * @brief Forward kinematics, pose vector, Jacobians.
 *
 * Arrays: q, qd are `model->dof` long. Matrices are row-major: J[r * dof + c].
 * Frames: everything is expressed in the base frame {S_0}. Velocities are of the tool
 * point (TCP) unless named otherwise. Twist order is (v_x, v_y, v_z, ω_x, ω_y, ω_z).
 *
 * The pose vector is p = [x, y, z, a, b, c, d]: the TCP position, then the unit quaternion
 * of the tool orientation, scalar first (a = w), by the Sarabandi–Thomas method (η = 0).
 * q and -q are the same rotation; irb140_quat_make_continuous() picks the sign nearer a
 * previous sample, which every time series should do.
 *
 * Returns: 0, IRB140_E_INVAL (NULL, model not finalized) or IRB140_E_NONFINITE (NaN/Inf input;
 * outputs then untouched).
 */
#ifndef IRB140_KINEMATICS_H
#define IRB140_KINEMATICS_H

#include "irb140/model/data.h"
#include "irb140/model/batch.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Forward kinematics: fills data->frame[0..dof] and data->tool; copies the tool to `tool` if non-NULL. */
int irb140_fk(const irb140_model *model, irb140_data *data, const double *q,
              irb140_transform *tool);

/** Forward kinematics to the pose vector [x y z a b c d] of the TCP. */
int irb140_fk_pose(const irb140_model *model, irb140_data *data, const double *q, double pose[7]);

/**
 * Forward kinematics of n states in one call (irb140/model/batch.h gives the layout, the
 * kernels and the status rules): q holds n states of dof joint angles (rad) one after the
 * other; tool[k] receives state k's TCP frame {S_n}·Tz(tool_length) in {S_0} (m), the
 * `tool` irb140_fk() gives for it. Frames 0..dof are not kept.
 */
int irb140_fk_batch(const irb140_model *model, irb140_batch_data *work, size_t n,
                    const double *q, irb140_transform *tool, int *status);

/** Flange frame {S_n} (without the tool offset) after irb140_fk(). */
const irb140_transform *irb140_flange(const irb140_model *model, const irb140_data *data);

/* ---- rotations and quaternions (scalar first) ------------------------------------- */

/** Sarabandi–Thomas quaternion of a row-major rotation matrix (threshold η = 0). */
void irb140_quat_from_rotation(const double R[9], double quat[4]);
/** Rotation matrix of a quaternion (normalised first; a zero quaternion gives identity). */
void irb140_rotation_from_quat(const double quat[4], double R[9]);
/** Pose vector of a transform. */
void irb140_pose_from_transform(const irb140_transform *T, double pose[7]);
/** Transform of a pose vector (quaternion normalised). */
void irb140_transform_from_pose(const double pose[7], irb140_transform *T);
/** Flip `quat` to -quat when that is nearer `previous` (a·a' + b·b' + ... < 0). */
void irb140_quat_make_continuous(double quat[4], const double previous[4]);
/** Rotation angle (rad, in [0, π]) between two orientations; q and -q are the same. */
double irb140_quat_angle(const double q1[4], const double q2[4]);
/** Composition T = A · B. */
void irb140_transform_mul(const irb140_transform *A, const irb140_transform *B, irb140_transform *T);

/* ---- Jacobians ------------------------------------------------------------------- */

/**
 * Geometric Jacobian of the TCP, 6 × dof: [v; ω] = J q̇, in {S_0}.
 * Column i is [z_{i-1} × (p_tcp − o_{i-1}); z_{i-1}].
 */
int irb140_jacobian(const irb140_model *model, irb140_data *data, const double *q, double *J);

/**
 * Analytic Jacobian of the pose vector, 7 × dof: ṗ = Jp q̇, with
 * d(quat)/dt = ½ [−vᵀ; w·I − [v]×] ω for quat = (w, v). The quaternion sign is taken
 * continuous with `quat_previous` when it is non-NULL. `pose` (7, may be NULL) receives
 * the pose vector with that sign.
 */
int irb140_pose_jacobian(const irb140_model *model, irb140_data *data, const double *q,
                         const double quat_previous[4], double *Jp, double pose[7]);

/**
 * J̇·q̇ of the geometric Jacobian (6): the TCP's linear and angular acceleration when
 * q̈ = 0, so that [a; ω̇] = J q̈ + J̇ q̇. Computed by a velocity/acceleration recursion.
 */
int irb140_jacobian_dot_qd(const irb140_model *model, irb140_data *data, const double *q,
                           const double *qd, double Jdqd[6]);

/**
 * TCP velocity and acceleration in pose-vector form (7 each) from joint motion:
 * ṗ = Jp q̇ and p̈ = Jp q̈ + J̇p q̇. Any of the outputs may be NULL.
 */
int irb140_pose_derivatives(const irb140_model *model, irb140_data *data, const double *q,
                            const double *qd, const double *qdd, const double quat_previous[4],
                            double pose[7], double pose_d[7], double pose_dd[7]);

#ifdef __cplusplus
}
#endif
#endif
