/*
 * The control executive's cycle, four passes:
 *   read    SYNC and the six feedback frames → joint state (q, q̇) and drive status; the
 *           queued commands; the safety checks and the enable watchdog on what was read;
 *   update  reference (program, move to the start, or hold) and controller step, from the
 *           joint state only; zero torque unless ACTIVE;
 *   write   the drive state machine (enable sequence, fault reset, quick stop: drive_bus.c)
 *           and the torques, as six command frames;
 *   record  per-move statistics (run_account.h) and the telemetry record.
 * rt_exec_cycle() is what the real-time thread calls once per period; it allocates nothing,
 * takes no lock, does no I/O but the bus's, and hands telemetry to another thread through
 * lock-free rings. Lifecycle and safety policy: docs/executive.md.
 */
#ifndef IRB140_EXECUTIVE_H
#define IRB140_EXECUTIVE_H

#include <stdint.h>
#include "irb140/irb140.h"
#include "irb140/control/controller.h"
#include "irb140/control/feedforward.h"
#include "irb140/trajectory/trajectory.h"
#include "irb140/sim/run_account.h"
#include "drive_bus.h"
#include "lifecycle.h"
#include "spsc_ring.h"

#define RT_EXEC_MAX_MOVES IRB140_TRAJECTORY_MAX_SEGMENTS

typedef struct rt_exec_params {
    double rate_hz;             /* control rate                                          */
    int lockstep;               /* nonzero: no sleeping, the plant steps once per SYNC    */
    double feedback_fraction;   /* real time: feedback deadline = this fraction of a period */
    long lockstep_timeout_us;   /* lockstep: how long to wait for feedback                */
    int missing_limit;          /* consecutive cycles without a drive's feedback → FAULT  */
    int enable_timeout_cycles;  /* drives must reach OPERATION ENABLED within this        */
    double start_tolerance;     /* rad: START refused farther than this from the start    */
    double velocity_fault_scale;/* FAULT when |q̇| > scale·qd_max                         */
    double move_to_start_speed; /* online moves (to the start, MOVE_JOINTS, STOP): v_max = this·qd_max */
    double move_accel;          /*   a_max = this·qdd_max                                 */
    double move_jerk;           /*   j_max = this·a_max (1/s)                             */
    int telemetry_every;        /* publish state channels every n-th cycle (1: all)       */
    int feedforward;            /* CSP/CSV: the torque offset is the model's feed-forward
                                   (exec_feedforward.c), not the law's torque             */
    irb140_feedforward_config ff; /*   its terms and each drive's current-loop lag        */
} rt_exec_params;

void rt_exec_params_default(rt_exec_params *p);

/* Stalls against one move of the program (rt_exec_note_stall). */
typedef struct rt_exec_move_stalls {
    int count;
    double longest;             /* s */
} rt_exec_move_stalls;

/* Loop stalls: cycles that started or ended 3/4 of a period or more past their deadline
   (the loop thread was not running: docs/executive.md, "Stalls"). */
typedef struct rt_exec_stalls {
    long count;
    double total, longest;      /* s */
    double longest_at;          /* s of the run (cycles/rate) when the longest began */
    int longest_move;           /* move running then, -1 when none */
} rt_exec_stalls;

/* Command kinds: the same values as irb140_msg.command_t's constants (checked by a test). */
enum rt_exec_command_kind {
    RT_EXEC_CMD_ACTIVATE = 1,
    RT_EXEC_CMD_DEACTIVATE = 2,
    RT_EXEC_CMD_START = 3,
    RT_EXEC_CMD_SWITCH_CONTROLLER = 4,
    RT_EXEC_CMD_SET_GAINS = 5,
    RT_EXEC_CMD_QUICK_STOP = 6,
    RT_EXEC_CMD_RESET = 7,
    RT_EXEC_CMD_SHUTDOWN = 8,
    RT_EXEC_CMD_MOVE_TO_START = 9,
    RT_EXEC_CMD_MOVE_JOINTS = 10,
    RT_EXEC_CMD_STOP = 11
};

/* A command for the real-time thread, already validated field by field. */
typedef struct rt_exec_command {
    int32_t seq;
    int kind;                   /* irb140_msg_command_t kinds */
    int controller;             /* SWITCH_CONTROLLER / SET_GAINS */
    irb140_controller_config cfg; /* SET_GAINS: the complete new configuration */
    double q[IRB140_MAX_DOF];   /* MOVE_JOINTS: joint target, rad (within the joint ranges) */
} rt_exec_command;

typedef struct rt_exec_reply {
    int32_t seq;
    int kind;
    int accepted;
    char reason[160];
} rt_exec_reply;

/* One cycle's telemetry record (copied to the publisher). */
typedef struct rt_exec_record {
    int64_t cycle;
    int64_t utime;              /* µs, CLOCK_REALTIME */
    double t;                   /* s along the program */
    int state;                  /* rt_lifecycle_state */
    int running;
    int controller;
    int move;                   /* -1 when none */
    double q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF], current[IRB140_MAX_DOF], torque[IRB140_MAX_DOF];
    uint16_t statusword[IRB140_MAX_DOF];
    uint8_t fresh[IRB140_MAX_DOF];
    double q_des[IRB140_MAX_DOF], qd_des[IRB140_MAX_DOF], qdd_des[IRB140_MAX_DOF];
    double tau_raw[IRB140_MAX_DOF], tau_cmd[IRB140_MAX_DOF];
    unsigned saturated, slew_limited;
    double pose_des[7], pose[7];
    double position_error, orientation_error;
    uint16_t emcy_code[IRB140_MAX_DOF];
    char reason[160];           /* why FAULT / QUICK_STOP, "" otherwise */
    int64_t commands_accepted, commands_rejected;
    uint64_t frames_lost, frames_late, frames_bad;
    int drives_reporting, drives; /* drives whose state is known, of all; ACTIVATE needs all */
} rt_exec_record;

typedef struct rt_executive {
    const irb140_model *model;
    irb140_data data;
    const irb140_trajectory *traj;
    irb140_trajectory_cursor cursor;
    irb140_trajectory_point sample;
    irb140_controller_config cfg[4];   /* by irb140_controller_type */
    irb140_controller_state cst;
    int controller;
    rt_exec_params p;
    rt_drive_bus *bus;
    rt_lifecycle lc;
    double dt;

    /* read: this cycle's state */
    double q[IRB140_MAX_DOF], qd[IRB140_MAX_DOF]; /* joint state the controller sees, rad, rad/s */
    int drives_enabled;                /* every drive reports OPERATION ENABLED */

    /* reference */
    double t_prog;                     /* s along the program (while running) = prog_cycles·dt */
    int64_t prog_cycles;               /* cycles since START (skipped ones included) */
    irb140_reference ref;              /* the reference of this cycle */
    irb140_reference hold;             /* held when ACTIVE and not running */
    /* CSP: the position for the next SYNC (CiA 402 CSP: 607Ah is where the drive is to be
       at the next SYNC, reached by interpolation over the period) */
    double target_q[IRB140_MAX_DOF];
    irb140_trajectory_cursor target_cursor;
    irb140_trajectory_point target_sample;
    int enabling;                      /* cycles since ACTIVATE while drives are not all enabled */

    /* online jerk-limited moves (irb140_online_move, time-optimal, planned in the cycle that
       takes the command): to the program's start, to a MOVE_JOINTS target, or a STOP to rest.
       A new command retargets from the state this cycle would have commanded. */
    int online;                        /* an online move is running */
    int move_to_start;                 /* it goes to the program's start */
    int moves_to_start;                /* how many were started */
    int64_t om_cycles;                 /* cycles since it was planned (skipped ones included) */
    irb140_online_move om;
    double mts_duration;               /* s, the last move to the start */

    irb140_feedforward_state ffst;     /* CSP/CSV feed-forward: the last τ_id (its lag lead) */

    /* outputs */
    double tau[IRB140_MAX_DOF];
    int tracking;                      /* this cycle is a sample of the running program */

    /* what happened */
    int64_t cycle;
    int64_t commands_accepted, commands_rejected;
    int moves_done;                    /* programs completed */
    irb140_account account;            /* per move of the program since START: */
    irb140_account_stats run_stats;    /*   the whole program                   */
    irb140_account_stats move_stats[RT_EXEC_MAX_MOVES]; /* by move index          */
    rt_exec_move_stalls move_stalls[RT_EXEC_MAX_MOVES];
    rt_exec_stalls stalls;

    /* rings to and from the non-real-time thread */
    rt_spsc_ring *commands;               /* rt_exec_command, in  */
    rt_spsc_ring *replies;                /* rt_exec_reply, out   */
    rt_spsc_ring *records;                /* rt_exec_record, out  */
    rt_exec_record rec;
    int recorded_state;                /* lifecycle state of the last record pushed, -1 before */
} rt_executive;

/*
 * Prepare the executive (state INACTIVE): controller configurations for the three laws are
 * taken from `cfg_by_type[1..3]`, `controller` is the initial one.
 */
int rt_exec_init(rt_executive *ex, const irb140_model *model, const irb140_trajectory *traj,
              const irb140_controller_config cfg_by_type[4], int controller, const rt_exec_params *p,
              rt_drive_bus *bus, rt_spsc_ring *commands, rt_spsc_ring *replies, rt_spsc_ring *records);

/*
 * One control cycle. `deadline_ns` (CLOCK_MONOTONIC) bounds the wait for feedback.
 * Returns the number of fresh feedback frames (>= 0) or a negative code when the bus failed.
 */
int rt_exec_cycle(rt_executive *ex, int64_t deadline_ns, int64_t *io_ns, int64_t *compute_ns);

/* Queue a command from inside the RT thread's owner (used at start: --activate, --start). */
void rt_exec_apply_command(rt_executive *ex, const rt_exec_command *cmd);

/*
 * The loop skipped `cycles` deadlines (overrun policy): the program's time moves on with
 * the wall clock, so the reference does not fall behind the plant.
 */
void rt_exec_skip_cycles(rt_executive *ex, int64_t cycles);

/* The loop was held `seconds` past a deadline this cycle: count it, and against `move`, the
   move running when the stall began (its figures are then the machine's, not the controller's). */
void rt_exec_note_stall(rt_executive *ex, double seconds, int move);

/* Disable the drives in this cycle's write (shutdown path). */
void rt_exec_request_disable(rt_executive *ex);

#endif
