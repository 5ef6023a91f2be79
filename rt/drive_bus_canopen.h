/*
 * The CiA 301 / CiA 402 master's cycle in the role of the drive bus (drive_bus.h): what
 * rt_drive_bus_exchange() and rt_drive_bus_command() do when the bus is a CANopen network.
 *
 * Exchange: first what is queued on every bus (frames the injection held back are due then):
 * a TPDO now answers an earlier SYNC, so it is counted late and never used (synchronous TPDOs
 * carry no SYNC counter); then SYNC with the counter 1..0x1019 on every bus; the master's heartbeat (0x700 +
 * its id) when due; then the TPDOs due this SYNC (transmission type n: every n-th SYNC, the
 * first at the counter equal to the sync start 0x1800.6) until all came (real time) or, in
 * lockstep, until the TIME frame (0x100) came on every bus; the deadline bounds both.
 * Counted bad, never used: a TPDO of another length than the mapping's, an FD frame, a status
 * word of no CiA 402 state; unknown: a TPDO on another bus than its node's, a heartbeat or
 * EMCY of a node not on the network, any other id.
 * EMCY, heartbeat loss or a state change, error-passive and bus-off set db->comm_fault
 * (node and code named): the executive faults, and its write quick-stops the drives.
 * Time of the heartbeats: CLOCK_MONOTONIC, or in lockstep the simulated time cycle · period.
 *
 * Command: RPDO1 per the mode's mapping: the control word; CST 6071h = τ in ‰ of 6076h;
 * CSP 607Ah = the reference position (the measured one unless operating) + 60B2h = τ;
 * CSV 60FFh = the reference velocity + 60B2h = τ. Allocation-free, no SDO.
 */
#ifndef RT_DRIVE_BUS_CANOPEN_H
#define RT_DRIVE_BUS_CANOPEN_H

#include "canopen_master.h"
#include "drive_bus.h"

/* Make db the master m's cycle for dof joints (m booted; db zeroed here). */
void rt_co_bus_attach(rt_drive_bus *db, rt_co_master *m, int dof, int lockstep, double rate_hz);
int rt_co_bus_exchange(rt_drive_bus *db, int64_t deadline_ns, int64_t *io_ns);
int rt_co_bus_command(rt_drive_bus *db, const uint16_t controlword[], const double tau[]);
/* The buses' counters summed (fault injection included). */
void rt_co_bus_stats(const rt_drive_bus *db, irb140_can_stats *sum);

#endif
