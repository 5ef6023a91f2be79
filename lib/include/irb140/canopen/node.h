/**
 * @file node.h
 * @brief A CiA 301 slave node assembled from the layer's protocol objects: NMT slave (nmt.h),
 *        SDO server (sdo.h), SYNC consumer (sync.h), EMCY producer (emcy.h), heartbeat
 *        producer and consumer (heartbeat.h), four RPDOs and four TPDOs (pdo.h), over one
 *        object dictionary (od.h) holding the communication objects and the application's.
 *
 * Communication objects of the node (CiA 301 7.5.2):
 *  | 0x1000 device type (const)         | 0x1001 error register     | 0x1003 error history  |
 *  | 0x1005/0x1006/0x1019 SYNC          | 0x1008 device name (const, VISIBLE_STRING)        |
 *  | 0x1014/0x1015 EMCY COB-ID, inhibit | 0x1016 consumer heartbeat | 0x1017 producer time  |
 *  | 0x1018 identity (4 sub-indexes)    | 0x1400..3/0x1600..3 RPDO  | 0x1800..3/0x1A00..3 TPDO |
 * The application's entries (e.g. the CiA 402 objects, cia402.h) are added at init; they
 * keep pointing at the application's storage, so a PDO or SDO write lands there.
 *
 * Everything is in the caller's irb140_co_node (no allocation). Time comes in as now_ns
 * (any monotonic origin, virtual time in a test); frames go out through the caller's fixed
 * irb140_co_node_out (frames beyond its capacity are counted as dropped, never blocked on).
 * Nothing here prints, reads a clock or does I/O.
 *
 * Cycle (the application's view):
 *  - irb140_co_node_boot(): INITIALISING -> boot-up message -> PRE-OPERATIONAL (CiA 301
 *    7.3.2). Nothing cyclic (PDOs) until the master's NMT start (OPERATIONAL).
 *  - irb140_co_node_receive(): one frame; returns IRB140_CO_NODE_EV_* bits: SYNC (the
 *    application then steps and calls irb140_co_node_sync_tpdos() so that the TPDOs carry
 *    the state at this SYNC), RPDO (mapped variables written), NMT (state or reset),
 *    RESET_APP (reset node: the application re-initialises its objects).
 *  - irb140_co_node_process(): timers: heartbeat producer, the consumer's deadlines (a lost
 *    heartbeat gives EV_HB_LOST once and EMCY 0x8130), SDO timeout, EMCY queue, event-driven
 *    TPDOs and RPDO deadlines.
 *
 * The heartbeat consumer may run on another clock than the node (the plant in lockstep:
 * simulated time for the node, wall time for the master's heartbeat): monitor_ns, when
 * >= 0, is the time the consumer uses in receive/process; a floor on consumer times
 * (monitor_floor_ms) keeps a busy machine's pauses from looking like a dead master.
 */
#ifndef IRB140_CANOPEN_NODE_H
#define IRB140_CANOPEN_NODE_H

#include <stdint.h>
#include "irb140/can/can.h"
#include "irb140/canopen/emcy.h"
#include "irb140/canopen/heartbeat.h"
#include "irb140/canopen/nmt.h"
#include "irb140/canopen/od.h"
#include "irb140/canopen/pdo.h"
#include "irb140/canopen/sdo.h"
#include "irb140/canopen/sync.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IRB140_CO_NODE_PDOS 4         /**< RPDOs and TPDOs each */
#define IRB140_CO_NODE_HB_MONITORS 2  /**< 0x1016 sub-indexes */
#define IRB140_CO_NODE_NAME_MAX 64    /**< 0x1008 capacity */
#define IRB140_CO_NODE_SDO_BUFFER 256 /**< segmented transfers */
/** Communication entries: 0x1000, 12 EMCY, 3 SYNC, 0x1008, 3 + 1 heartbeat, 5 identity,
    4 × (4 + 9) RPDO, 4 × (6 + 9) TPDO. */
#define IRB140_CO_NODE_COMM_ENTRIES (26 + 4 * 13 + 4 * 15)
#define IRB140_CO_NODE_APP_MAX 64
#define IRB140_CO_NODE_ENTRIES (IRB140_CO_NODE_COMM_ENTRIES + IRB140_CO_NODE_APP_MAX)

/* events of receive / process (bits) */
#define IRB140_CO_NODE_EV_SYNC 0x01u      /**< a SYNC: n->sync_counter */
#define IRB140_CO_NODE_EV_RPDO 0x02u      /**< an RPDO wrote its variables */
#define IRB140_CO_NODE_EV_NMT 0x04u       /**< an NMT command changed the state or reset */
#define IRB140_CO_NODE_EV_RESET_APP 0x08u /**< reset node: re-initialise the application */
#define IRB140_CO_NODE_EV_HB_LOST 0x10u   /**< the consumer lost a heartbeat: n->hb_event */
#define IRB140_CO_NODE_EV_SDO 0x20u       /**< an SDO request was answered */

/** The caller's fixed output for the frames a call produces. */
typedef struct irb140_co_node_out {
    irb140_can_frame *frames;
    int capacity;
    int count;        /**< frames written; the caller sends and resets it */
    uint32_t dropped; /**< frames lost to a full output (never blocks) */
} irb140_co_node_out;

typedef struct irb140_co_node_config {
    uint8_t node_id;         /**< 1..127 */
    uint32_t device_type;    /**< 0x1000 */
    const char *device_name; /**< 0x1008 */
    uint32_t vendor_id, product_code, revision, serial; /**< 0x1018.1..4 */
    uint16_t heartbeat_ms;   /**< 0x1017 at boot */
    uint32_t sync_period_us; /**< 0x1006 at boot (0: no SYNC timeout check) */
    uint8_t sync_overflow;   /**< 0x1019 at boot */
    uint32_t sync_timeout_us; /**< SYNC consumer timeout (0: CiA 301's 1.5 × 0x1006) */
    /** Default PDO parameters (CiA 301: what reset communication restores): transmission
        type, TPDO SYNC start value, mapping (IRB140_CO_PDO_MAP values); count 0 = unmapped. */
    struct irb140_co_node_pdo_default {
        uint8_t transmission, sync_start, count;
        uint32_t map[IRB140_CO_PDO_MAX_MAPPED];
    } rpdo[IRB140_CO_NODE_PDOS], tpdo[IRB140_CO_NODE_PDOS];
    const irb140_co_entry *app; /**< the application's entries (any order, no duplicates) */
    int app_count;
    irb140_co_device_info info; /**< the EDS's [DeviceInfo] */
} irb140_co_node_config;

typedef struct irb140_co_node {
    irb140_co_node_config cfg;
    irb140_co_od od;
    irb140_co_entry entries[IRB140_CO_NODE_ENTRIES];
    irb140_co_nmt nmt;
    irb140_co_sdo_server sdo;
    uint8_t sdo_buffer[IRB140_CO_NODE_SDO_BUFFER];
    irb140_co_sync sync;
    irb140_co_emcy emcy;
    irb140_co_hb_producer hb;
    irb140_co_hb_consumer hbc;
    irb140_co_hb_monitor monitors[IRB140_CO_NODE_HB_MONITORS];
    irb140_co_pdo rpdo[IRB140_CO_NODE_PDOS], tpdo[IRB140_CO_NODE_PDOS];
    irb140_co_pdo_set pdos;
    uint32_t device_type;
    char name[IRB140_CO_NODE_NAME_MAX];
    uint16_t name_length;
    uint8_t identity_count;
    uint32_t identity[4];
    /* run time */
    uint8_t sync_counter;        /**< of the last SYNC (0: none, or an empty SYNC) */
    int64_t monitor_ns;          /**< >= 0: the heartbeat consumer's clock (see above) */
    uint16_t monitor_floor_ms;   /**< least consumer time applied (0: as written) */
    irb140_co_hb_event hb_event; /**< the last EV_HB_LOST */
    uint16_t last_emcy_code;     /**< of a PDO/SYNC error the node itself reported */
    uint32_t bad_frames;         /**< malformed frames ignored */
} irb140_co_node;

/**
 * Build the node: communication objects with CiA 301's defaults (PDOs 1..4 of the
 * predefined set, valid, type 255, no mapping) plus cfg->app, sorted, checked by
 * irb140_co_od_init(); the write hooks of every object. INITIALISING until
 * irb140_co_node_boot(). Returns 0, or IRB140_E_INVAL with *reason.
 */
int irb140_co_node_init(irb140_co_node *n, const irb140_co_node_config *cfg, const char **reason);
/** Reset communication's effect on the objects: 0x1000..0x1FFF back to their power-on values. */
int irb140_co_node_reset_comm(irb140_co_node *n);
/** INITIALISING -> boot-up message -> PRE-OPERATIONAL; the heartbeat producer starts. */
int irb140_co_node_boot(irb140_co_node *n, int64_t now_ns, irb140_co_node_out *out);
/** One received frame (see the cycle above). Returns IRB140_CO_NODE_EV_* bits. */
unsigned irb140_co_node_receive(irb140_co_node *n, const irb140_can_frame *f, int64_t now_ns,
                                irb140_co_node_out *out);
/** Timers at now_ns. Returns IRB140_CO_NODE_EV_* bits (HB_LOST). */
unsigned irb140_co_node_process(irb140_co_node *n, int64_t now_ns, irb140_co_node_out *out);
/** The synchronous TPDOs due at the last SYNC (n->sync_counter), in PDO order. Returns how many. */
int irb140_co_node_sync_tpdos(irb140_co_node *n, int64_t now_ns, irb140_co_node_out *out);
/** Report an application error by EMCY (register bits | generic); 0 or IRB140_E_AGAIN (queue full). */
int irb140_co_node_emcy(irb140_co_node *n, uint16_t code, uint8_t register_bits, const uint8_t info[5]);
/** The errors of these register bits are gone: EMCY error reset. */
int irb140_co_node_emcy_clear(irb140_co_node *n, uint8_t register_bits);
/** NMT state (IRB140_CO_STATE_*). */
uint8_t irb140_co_node_state(const irb140_co_node *n);

#ifdef __cplusplus
}
#endif
#endif
