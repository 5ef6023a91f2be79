/*
 * The executive's side of the drive protocol: one cycle's SYNC, the collection of the six
 * feedback frames with a deadline, conversion to SI with the drive profile, and the six
 * command frames. Allocation-free after rt_drive_bus_open(); every call is real-time safe.
 *
 * Lockstep: the cycle's wait ends when the plant's TIME frame (its answer's end) came,
 * whatever was lost on the way, so a lost frame costs no time and a
 * run is the same on any machine; the bus's fault-injection clock is then the simulated
 * time, cycle·period. The deadline stays as a guard against a plant that is gone.
 *
 * Stale-data policy: a drive whose feedback for this cycle's SYNC counter has not arrived
 * by the deadline keeps its previous value (fresh = 0) and its missing counter grows; the
 * executive faults when a counter reaches its threshold. Feedback for an older counter is
 * counted as late and dropped, never used.
 */
#ifndef IRB140_DRIVE_BUS_H
#define IRB140_DRIVE_BUS_H

#include <stdint.h>
#include "irb140/can/can.h"
#include "irb140/drive/drive.h"
#include "irb140/drive/drive_protocol.h"

typedef struct rt_drive_bus_joint {
    /* latest feedback, SI */
    double q, qd;          /* rad, rad/s (joint side) */
    double current;        /* A, measured */
    double torque;         /* N·m, N·k_t·current */
    uint16_t statusword;
    uint8_t error_register;
    int fresh;             /* this cycle's feedback arrived */
    int ever;              /* any feedback arrived since open */
    int missing;           /* consecutive cycles without fresh feedback */
    int position_age;      /* cycles since q was measured (carried forward by q̇ meanwhile) */
    /* emergencies */
    uint16_t emcy_code;    /* last EMCY code (0: none since reset) */
    int emcy_new;          /* an EMCY arrived this cycle */
    uint8_t nmt_state;     /* last heartbeat */
} rt_drive_bus_joint;

typedef struct rt_drive_bus_counters {
    uint64_t cycles;
    uint64_t frames_lost;       /* feedback frames missing at the deadline */
    uint64_t frames_late;       /* feedback frames for an earlier SYNC     */
    uint64_t frames_duplicate;  /* feedback for this SYNC from a drive that had answered */
    uint64_t lockstep_timeouts; /* lockstep: cycles that ended at the deadline, without TIME */
    uint64_t frames_bad;        /* frames that failed to decode            */
    uint64_t frames_unknown;    /* frames of an id the protocol does not use */
    uint64_t error_frames;      /* CAN error frames                        */
    uint64_t send_errors;       /* failed sends                            */
    int bus_off;                /* an error frame said bus-off             */
} rt_drive_bus_counters;

/* What the executive asks of the drives this cycle; rt_drive_bus_write() turns it into each
   drive's CiA 402 control word from that drive's status word. */
typedef enum rt_drive_bus_request {
    RT_DRIVE_BUS_DISABLE = 0,   /* shutdown (drives disabled); a drive in FAULT gets fault-reset edges */
    RT_DRIVE_BUS_ENABLE = 1,    /* the enable sequence, one step per cycle, to OPERATION ENABLED    */
    RT_DRIVE_BUS_OPERATE = 2,   /* enabled: ENABLE OPERATION to every drive                         */
    RT_DRIVE_BUS_QUICK_STOP = 3 /* quick stop: the drives brake                                    */
} rt_drive_bus_request;

typedef struct rt_drive_bus {
    irb140_can_bus *bus;
    const irb140_drive_profile *profile;
    int dof;
    uint8_t counter;            /* SYNC counter of the current cycle */
    int lockstep;               /* the plant ends each answer with TIME */
    int64_t period_ns;          /* control period: lockstep's simulated time per cycle */
    int time_seen;              /* lockstep: this cycle's TIME arrived */
    rt_drive_bus_joint joint[IRB140_DRIVES];
    rt_drive_bus_counters count;
    const char *last_decode_error; /* static reason of the last bad frame */
    /* a CiA 301/402 network instead (drive_bus_canopen.h): exchange and command go there */
    struct rt_co_master *canopen;
    const double *ref_q, *ref_qd; /* CSP/CSV targets: the executive's reference (rad, rad/s) */
    int csp_targets;              /* CSP: ref_q must be the position of the next SYNC */
    char comm_fault[160];         /* this cycle: an EMCY, a heartbeat lost, error-passive, bus-off */
} rt_drive_bus;

/* Open `spec` (can.h) with the executive's filters (and TIME in lockstep) for a loop at
   rate_hz. Returns 0 or an IRB140_E_* code. */
int rt_drive_bus_open(rt_drive_bus *db, const char *spec, const irb140_drive_profile *profile, int lockstep,
                   double rate_hz);
void rt_drive_bus_close(rt_drive_bus *db);

/*
 * Send SYNC and collect feedback until all drives answered or `deadline_ns` (CLOCK_MONOTONIC)
 * passed. Returns the number of drives with fresh feedback, or a negative code when the SYNC
 * could not be sent. *io_ns receives the time from SYNC to the last frame (or the deadline).
 */
int rt_drive_bus_exchange(rt_drive_bus *db, int64_t deadline_ns, int64_t *io_ns);

/*
 * Send each drive its control word and the current for torque tau[i] (N·m). Non-finite or
 * out-of-range values are never sent: that drive gets a quick-stop with zero current and
 * the function returns IRB140_E_RANGE (the caller faults). Returns 0 otherwise.
 */
int rt_drive_bus_command(rt_drive_bus *db, const uint16_t controlword[], const double tau[]);

/* Nonzero when every drive's last status word says OPERATION ENABLED. */
int rt_drive_bus_all_enabled(const rt_drive_bus *db);

/*
 * The drive state machine's side of a cycle: each drive's control word for `request` from
 * its status word (kept in db->controlword), sent with the current for tau[i] (N·m) by
 * rt_drive_bus_command(). Fault-reset edges (DISABLE, a drive in FAULT): the reset command on
 * even `cycle`s, shutdown on odd ones (CiA 402 resets on a rising edge of bit 7).
 * Returns what rt_drive_bus_command() returns.
 */
int rt_drive_bus_write(rt_drive_bus *db, rt_drive_bus_request request, int64_t cycle, const double tau[]);

/* CLOCK_MONOTONIC now in ns. */
int64_t rt_drive_bus_now_ns(void);

#endif
