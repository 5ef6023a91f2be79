/*
 * The executive as CiA 301 / CiA 402 master of the drives of a bus file (irb140-bus/1,
 * models/irb140-bus.yaml). Before the loop (rt_co_master_boot, canopen_master.c): per node of
 * each bus NMT reset communication, the boot-up, the identity 0x1000/0x1018 checked against
 * the file, the configuration downloaded and read back in CiA 301 order (canopen_config.c),
 * the scaling read (0x608F, 0x6091, 0x6076, 0x6075), NMT start. In the loop (drive_bus_canopen.c)
 * only SYNC, PDOs, heartbeats, EMCY and TIME: no SDO.
 *
 * Scaling (what the drive's objects mean, joint side):
 *   q [rad]   = increments · 2π / (0x608F.1 / 0x608F.2) / (0x6091.1 / 0x6091.2)
 *   q̇ [rad/s] = increments/s, the same factor
 *   τ [N·m]   = ‰ · 0x6076 [mN·m] / 10^6 · (0x6091.1 / 0x6091.2)   (motor torque × gear ratio)
 */
#ifndef RT_CANOPEN_MASTER_H
#define RT_CANOPEN_MASTER_H

#include <stddef.h>
#include <stdint.h>
#include "irb140/can/can.h"
#include "irb140/canopen/heartbeat.h"
#include "irb140/drive/bus_file.h"
#include "pdo_map.h"

typedef struct rt_co_node {
    uint8_t id;                 /* node id = joint number */
    int bus;                    /* index into the config's buses */
    int position;               /* 1.. on its bus */
    int rpdo_count, tpdo_count;
    rt_pdo_map rpdo[IRB140_BUS_MAX_PDO], tpdo[IRB140_BUS_MAX_PDO];
    /* scaling, read by SDO at boot */
    uint32_t encoder_increments, encoder_revolutions, gear_motor, gear_shaft;
    uint32_t rated_torque_mNm, rated_current_mA;
    double rad_per_increment;   /* joint side */
    double nm_per_permille;     /* joint-side N·m per ‰ of 0x6076 */
    /* cycle */
    int tpdo_countdown[IRB140_BUS_MAX_PDO]; /* SYNCs to the next TPDO (-1: waits for its sync start) */
    int tpdo_due[IRB140_BUS_MAX_PDO];       /* expected after this cycle's SYNC */
    int tpdo_got[IRB140_BUS_MAX_PDO];
    double q_prev;              /* rad: the position measured the cycle before (q̇ between TPDOs) */
    int q_prev_valid;
} rt_co_node;

typedef struct rt_co_master {
    irb140_bus_config cfg;
    irb140_bus_mode mode;
    double rate_hz;
    int64_t period_ns;
    int lockstep;
    irb140_can_bus *bus[IRB140_BUS_MAX];
    int node_count;
    rt_co_node node[IRB140_MAX_DOF];
    /* cycle */
    uint8_t counter;            /* SYNC counter of this cycle (1..0x1019) */
    uint64_t cycles;
    int time_seen[IRB140_BUS_MAX];
    int before_sync;            /* draining before this cycle's SYNC: a TPDO now is late */
    irb140_co_hb_producer hb;
    irb140_co_hb_consumer hbc;
    irb140_co_hb_monitor monitors[IRB140_MAX_DOF];
    int64_t start_ns;           /* NMT start (lockstep: simulated time 0) */
    int silent_reported[IRB140_MAX_DOF]; /* a drive that never sent a heartbeat, reported once */
    int verbose;                /* boot: print each download */
} rt_co_master;

/* The config (loaded, --bus applied) for a loop at rate_hz: checks the mappings, the nodes
   (joint i = node i, dof of them) and opens the buses. Returns 0 or -1 with why. */
int rt_co_master_open(rt_co_master *m, const irb140_bus_config *cfg, irb140_bus_mode mode, int dof, double rate_hz,
                      int lockstep, char *why, size_t size);
void rt_co_master_close(rt_co_master *m);
/* The boot of every node (above). Returns 0 or -1 with why naming node, object, abort code and
   what was expected. */
int rt_co_master_boot(rt_co_master *m, char *why, size_t size);
/* The node of joint i (0-based), or NULL. */
const rt_co_node *rt_co_master_node(const rt_co_master *m, int joint);
/* CLOCK_MONOTONIC in ns. */
int64_t rt_co_now_ns(void);

#endif
