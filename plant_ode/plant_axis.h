/*
 * One simulated joint drive as a CiA 402 servo drive (IEC 61800-7-201): the device-profile
 * objects (lib cia402.h) over the plant's drive model (plant_drives.h: the state machine, the
 * latched current, the brake), modes CSP (8), CSV (9), CST (10), the drive's own loops, the
 * scaling, the following-error and limit monitors. No bus here: drive_node402.h puts it on
 * a CiA 301 node.
 *
 * Scaling (motor side, as CiA 402): positions in increments, 0x608F = encoder_counts per
 * motor revolution, 0x6091 = gear_ratio motor revolutions per shaft revolution (a fraction
 * n/1000 when not an integer): q [rad] = counts · 2π / (counts_per_rev · N). Velocities in
 * increments/s. Torques in per mille of 0x6076 (rated_torque of the drive file, mN·m on the
 * bus, motor side): τ_joint = N · value/1000 · rated. 0x6078 in per mille of 0x6075 = the
 * rated torque's current, rated/k_t.
 *
 * Loops: CST sets the current at the SYNC, τ = N·(0x6071 + 0x60B2)‰·rated. CSP and CSV
 * latch a setpoint at the SYNC for the drive's cascaded loops (lib drive_loop.h), which run at
 * the drive file's loop_rate (default 8 kHz) inside the plant's ODE steps (plant_drives.h):
 *   CSV:  v_ref = 0x60FF + 0x60B1,  τ = K_v·(v_ref − q̇) + (K_v/T_i)·∫(v_ref − q̇)dt + 0x60B2
 *   CSP:  q_ref(t) = q_tgt,k−1 + (q_tgt,k − q_tgt,k−1)·t/0x60C2, t since SYNC k;
 *         v_ref = (q_tgt,k − q_tgt,k−1)/0x60C2 + 0x60B1 + K_p·(q_ref(t) − q), then as CSV
 *         (q_tgt,k is the position for the next SYNC; the first target after enabling or a
 *         mode change has no predecessor: q_ref = q_tgt,k, no velocity feed-forward)
 * Halt (control word bit 8): v_ref = 0 in every mode, no feed-forward; status bit 10 when
 * |q̇| < 1 mrad/s. |τ_motor| is limited to 0x6072 (status bit 11), by default the model's
 * tau_max (so the drive never clips what the arm may take).
 *
 * Status word 0x6041: bits 0..6 the state (drive_protocol.h), 7 warning (following error
 * beyond the window, not yet timed out), 8 MANUFACTURER-SPECIFIC: holding brake engaged,
 * 9 remote (always: the control word is processed), 10 target reached (halt done), 11 internal
 * limit active (torque clamped by 0x6072, or a position limit), 12 drive follows the target
 * (CSx, operation enabled, not halted), 13 following error (CSP), 14 MANUFACTURER-SPECIFIC:
 * the master's heartbeat was lost (0x6007 reaction taken), 15 0.
 *
 * Faults (EMCY code; the state machine to FAULT, the brake engages: 0x605E = 0): following
 * error 0x8611 (|target − actual| > 0x6065 for more than 0x6066 ms, CSP), position limit
 * 0x8612 (q outside the model's limits), over-current 0x2310 (a command above twice the
 * current limit), the master's heartbeat lost with 0x6007 = 1: 0x8130.
 */
#ifndef IRB140_PLANT_AXIS_H
#define IRB140_PLANT_AXIS_H

#include "irb140/drive/cia402.h"
#include "plant_drives.h"

/* Drive defaults when the drive file gives none (0). */
#define PLANT_AXIS_DEFAULT_POSITION_GAIN 50.0 /* 1/s */
#define PLANT_AXIS_STOPPED 1e-3                /* rad/s: halted, quick stop done */

typedef struct plant_axis {
    irb140_cia402_objects o;      /* the OD entries point here */
    plant_drives *d;
    int joint;                    /* 0-based */
    const irb140_drive_params *p;
    double q_min, q_max;          /* rad */
    double period;                /* s */
    double kp, kv, ti;
    double prev_target;           /* rad: the last CSP target */
    int have_prev;
    double fe_time;               /* s beyond the following-error window */
    int limited, position_limit, heartbeat_lost;
} plant_axis;

/* Joint `joint` of d, with the model's limits, at the plant's period. */
void plant_axis_init(plant_axis *a, plant_drives *d, int joint, const irb140_link *link, double period);
/* The control word 0x6040 through the state machine (bits 4..6, 8, 9, 11..15 accepted and
   not given to it: halt is used by the loops, the others mean nothing in CSx here). */
void plant_axis_controlword(plant_axis *a);
/* The current for the next period from the latched targets and the state (q, q̇) now;
   returns the EMCY code of a fault it raised, or 0. */
uint16_t plant_axis_command(plant_axis *a, double q, double qd);
/* After a period: actual values, monitors (following error, limit), quick stop's end, and the
   status word; returns the EMCY code of a fault it raised, or 0. */
uint16_t plant_axis_feedback(plant_axis *a, double q, double qd);
/* The master's heartbeat was lost: the reaction of 0x6007. Returns a fault's EMCY code or 0. */
uint16_t plant_axis_connection_lost(plant_axis *a);
/* Scaling helpers (see above). */
double plant_axis_rad_of_inc(const plant_axis *a, double inc);
double plant_axis_joint_torque_of_permille(const plant_axis *a, double permille);

#endif
