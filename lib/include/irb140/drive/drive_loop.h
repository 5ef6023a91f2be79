/*
 * A servo drive's cascaded position -> velocity loops around its current loop, evaluated at
 * the drive's own rate 1/T_d (several kHz), between the master's SYNCs (period T_s).
 *
 * Setpoint latched at a SYNC (all joint side: rad, rad/s, N·m):
 *   CSP: q_ref(t) = q_0 + (q_1 − q_0)·min(t/T_s, 1), t the time since the SYNC: q_1 is the
 *        target of this SYNC (the position for the next SYNC), q_0 the previous target;
 *        v_ff = (q_1 − q_0)/T_s while t < T_s (0 beyond: a late SYNC holds q_1) + v_off.
 *        v_ref = v_ff + K_p·(q_ref(t) − q)
 *   CSV: v_ref = v_target + v_off
 *   halt: v_ref = 0, no feed-forward
 *   τ = K_v·e + I + τ_off,  e = v_ref − q̇,  I += (K_v/T_i)·e·T_d (T_i = 0: no integral),
 *   |τ| ≤ τ_max. Anti-windup: I is not integrated while |τ| is clamped and e pushes further
 *   into the clamp (conditional integration), and |I| ≤ τ_max.
 * The current loop, the motor and friction are the drive model's (drive.h).
 */
#ifndef IRB140_DRIVE_DRIVE_LOOP_H
#define IRB140_DRIVE_DRIVE_LOOP_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum irb140_drive_loop_mode {
    IRB140_LOOP_OFF = 0,      /* no loop: the current command is set directly (CST) */
    IRB140_LOOP_VELOCITY = 1, /* CSV */
    IRB140_LOOP_POSITION = 2  /* CSP */
} irb140_drive_loop_mode;

typedef struct irb140_drive_loop_gains {
    double kp;      /* 1/s: position loop                      */
    double kv;      /* N·m·s/rad at the joint: velocity loop   */
    double ti;      /* s: velocity loop's integral time, 0 = P */
    double tau_max; /* N·m at the joint: torque limit (> 0)    */
} irb140_drive_loop_gains;

typedef struct irb140_drive_setpoint {
    irb140_drive_loop_mode mode;
    int halted;
    double q0, q1;   /* rad: CSP previous and present target */
    double v;        /* rad/s: CSV target                     */
    double v_off;    /* rad/s: 0x60B1                         */
    double tau_off;  /* N·m: 0x60B2                           */
    double period;   /* s: T_s, the interpolation period 0x60C2 */
} irb140_drive_setpoint;

typedef struct irb140_drive_loop {
    double integral; /* N·m */
    double t;        /* s since the SYNC */
    int limited;     /* the last output was clamped */
} irb140_drive_loop;

/* A new SYNC's setpoint: the interpolation restarts (t = 0). */
static inline void irb140_drive_loop_sync(irb140_drive_loop *l) { l->t = 0.0; }
/* Enabling starts afresh. */
void irb140_drive_loop_reset(irb140_drive_loop *l);
/* One loop evaluation at (q, q̇) held for dt = T_d: the joint torque command; t advances. */
double irb140_drive_loop_step(const irb140_drive_loop_gains *g, const irb140_drive_setpoint *s,
                              irb140_drive_loop *l, double q, double qd, double dt);

#ifdef __cplusplus
}
#endif

#endif
