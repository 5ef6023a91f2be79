/**
 * @file bus_file.h
 * @brief The bus file (format irb140-bus/1): the arm's CANopen network — the buses and the
 *        nodes on each — and every value a CiA 301/402 master downloads to the drives before
 *        its loop: SYNC, heartbeats, identity to check, mode, fault reactions, PDO mappings.
 *        models/irb140-bus.yaml is the arm's.
 */
#ifndef IRB140_DRIVE_BUS_FILE_H
#define IRB140_DRIVE_BUS_FILE_H

#include <stdint.h>
#include "irb140/core/error.h"
#include "irb140/model/model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IRB140_BUS_MAX 4      /**< buses in one network */
#define IRB140_BUS_MAX_PDO 4  /**< RPDOs or TPDOs per drive */
#define IRB140_BUS_MAX_MAP 8  /**< mapped objects per PDO */
#define IRB140_BUS_MODES 3    /**< CST, CSP, CSV: index by irb140_bus_mode */

typedef enum irb140_bus_mode { IRB140_BUS_CST = 0, IRB140_BUS_CSP = 1, IRB140_BUS_CSV = 2 } irb140_bus_mode;

typedef struct irb140_bus_pdo {
    uint32_t cob_base;     /**< COB-ID without the node id (0x200: RPDO1 of node n is 0x200 + n) */
    uint8_t transmission;  /**< 0x1400.2 / 0x1800.2: 1..240 every n-th SYNC, 254/255 event-driven */
    int sync_start_position; /**< TPDO: 0x1800.6 = the node's position on its bus (1..), else 0 */
    int count;             /**< mapped objects */
    uint16_t index[IRB140_BUS_MAX_MAP];
    uint8_t subindex[IRB140_BUS_MAX_MAP];
    uint8_t bits[IRB140_BUS_MAX_MAP];
} irb140_bus_pdo;

typedef struct irb140_bus_segment {
    char name[16];
    char spec[128];        /**< irb140_can_open() spec: "can0", "udp://239.255.40.1:47000" */
    uint32_t bitrate;      /**< bit/s of the (nominal) bit rate, for the bus-load check */
    int node_count;
    uint8_t nodes[IRB140_MAX_DOF]; /**< node ids = joint numbers (1..6) */
} irb140_bus_segment;

typedef struct irb140_bus_drives {
    uint32_t device_type, vendor_id, product_code;
    uint16_t revision_major;
    irb140_bus_mode mode;
    uint16_t heartbeat_ms, master_timeout_ms;
    int16_t abort_connection_option, quick_stop_option, fault_reaction_option;
    uint32_t following_error_window;
    uint16_t following_error_timeout_ms;
    int rpdo_count[IRB140_BUS_MODES];
    irb140_bus_pdo rpdo[IRB140_BUS_MODES][IRB140_BUS_MAX_PDO];
    int tpdo_count;
    irb140_bus_pdo tpdo[IRB140_BUS_MAX_PDO];
} irb140_bus_drives;

typedef struct irb140_bus_config {
    uint8_t master_node_id;
    uint16_t master_heartbeat_ms, boot_timeout_ms, sdo_timeout_ms, heartbeat_timeout_ms;
    int bus_count;
    irb140_bus_segment bus[IRB140_BUS_MAX];
    uint32_t sync_period_us;
    uint8_t sync_counter_overflow;
    irb140_bus_drives drives;
} irb140_bus_config;

/** Load and check a bus file; errors name file, line, key and why (err may be NULL). */
int irb140_bus_config_load(const char *path, irb140_bus_config *out, irb140_error *err);
int irb140_bus_config_load_string(const char *text, unsigned long length, const char *file,
                                  irb140_bus_config *out, irb140_error *err);
/** The arm's network as shipped (models/irb140-bus.yaml, built into the library): what the
    programs use without a bus file. */
int irb140_bus_config_builtin(irb140_bus_config *out, irb140_error *err);
/**
 * Replace the buses' specs by a comma-separated list (a program's --bus option): as many
 * specs as the file has buses, in order; or one spec, which puts every node on that one bus.
 * Returns 0, or IRB140_E_INVAL with err saying why.
 */
int irb140_bus_config_set_specs(irb140_bus_config *c, const char *list, irb140_error *err);
/** The bus and the position on it (1..) of a node, or -1 when no bus has it. */
int irb140_bus_config_bus_of(const irb140_bus_config *c, int node, int *position);
/** "CST", "CSP", "CSV". */
const char *irb140_bus_mode_name(irb140_bus_mode mode);
/** The CiA 402 mode of operation (10, 8, 9). */
int irb140_bus_mode_cia402(irb140_bus_mode mode);

#ifdef __cplusplus
}
#endif
#endif
