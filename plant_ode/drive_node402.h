/*
 * The plant's six joint drives as CiA 301 / CiA 402 slaves on the CANopen network of a bus
 * file (format irb140-bus/1, lib bus_file.h): per joint one node (node id = joint number) on
 * its bus, with the communication objects of lib canopen/node.h and the CiA 402 objects of
 * lib cia402.h over the axis of plant_axis.h. Power-on values from the bus file: identity
 * (0x1000, 0x1018), 0x1017, 0x6060, 0x6007, 0x605A, 0x605E, 0x6065, 0x6066, and the PDO
 * mappings (RPDO1 of the file's mode; TPDO1, TPDO2 with SYNC start = the node's position on
 * its bus). The drives boot to PRE-OPERATIONAL and do nothing cyclic before the master's NMT
 * start.
 *
 * Timing (lockstep): a cycle is complete when the SYNC of every bus has come; then the plant
 * advances one period with the targets latched (RPDOs are applied on receipt), and answers on
 * each bus: the TPDOs due at that SYNC, node by node, then TIME (COB 0x100, the simulated
 * time) which ends the answer. Real time: each SYNC answers its bus with the state at its
 * instant (sync_clock.h). Heartbeats, EMCY and SDO timeouts run on simulated time; the
 * master-heartbeat consumer (0x1016) on wall time, never shorter than 250 ms in lockstep.
 */
#ifndef IRB140_PLANT_DRIVE_NODE402_H
#define IRB140_PLANT_DRIVE_NODE402_H

#include "irb140/canopen/node.h"
#include "irb140/drive/bus_file.h"
#include "plant_axis.h"
#include "plant_sim.h"

#define PLANT402_DEVICE_NAME "IRB 140 joint drive (CiA 402 servo, ODE plant twin)"
/* lockstep: the least wall-clock time of the master-heartbeat consumer (default) */
#define PLANT402_LOCKSTEP_MONITOR_MIN_MS 250

typedef struct plant402_drive {
    irb140_co_node node;
    plant_axis axis;
    irb140_co_entry app[IRB140_402_ENTRY_COUNT];
    int bus, position;        /* its bus (index) and place on it (1..) */
    uint16_t reported;        /* fault code last sent by EMCY */
} plant402_drive;

typedef struct plant402 {
    plant_sim *sim;
    irb140_bus_config cfg;
    int lockstep, verbose, dof;
    double period;
    uint32_t sync_timeout_us;   /* the drives' SYNC consumer timeout (0: 1.5 periods) */
    uint16_t monitor_floor_ms;  /* lockstep: least master-heartbeat consumer time, wall clock */
    irb140_can_bus *bus[IRB140_BUS_MAX];
    int synced[IRB140_BUS_MAX]; /* lockstep: this cycle's SYNC came on the bus */
    plant402_drive drive[IRB140_MAX_DOF];
    irb140_can_frame frames[64];
    irb140_co_node_out out;
    unsigned long long syncs, cycles, bad_frames, dropped;
} plant402;

/* The drives of sim per cfg (not yet on a bus); sync_timeout_s: their SYNC consumer timeout
   (0: CiA 301's 1.5 periods); monitor_floor_ms: in lockstep, the least wall-clock time of their
   master-heartbeat consumer (1016h). Returns 0, or 1 after printing why. */
int plant402_init(plant402 *n, plant_sim *sim, const irb140_bus_config *cfg, int lockstep, double period,
                  int verbose, double sync_timeout_s, int monitor_floor_ms);
/* One node's dictionary alone (for the EDS): joint `joint` of sim. */
int plant402_drive_init(plant402 *n, int joint);
/* Open every bus of the file. Returns 0, or 1 after printing why. */
int plant402_open(plant402 *n);
void plant402_close(plant402 *n);
/* Boot-up of every node. */
void plant402_boot(plant402 *n, int64_t sim_ns);
/* A frame from bus b: to each node of that bus. Returns 1 when it was that bus's SYNC. */
int plant402_take(plant402 *n, int b, const irb140_can_frame *f, int64_t sim_ns, int64_t wall_ns);
/* Lockstep: nonzero when every bus's SYNC of this cycle has come (the flags are cleared). */
int plant402_cycle_complete(plant402 *n);
/* Before a period: the control words and the drives' currents from the latched targets. */
void plant402_command(plant402 *n);
/* After a period: actual values, monitors, status words, EMCY of new faults. */
void plant402_feedback(plant402 *n, int64_t sim_ns);
/* The answer to the SYNC on bus b: its nodes' TPDOs, then TIME in lockstep. */
void plant402_answer(plant402 *n, int b, int64_t sim_ns);
/* Timers: heartbeats, the master-heartbeat consumer (0x6007 reaction), EMCY, SDO. */
void plant402_process(plant402 *n, int64_t sim_ns, int64_t wall_ns);

#endif
