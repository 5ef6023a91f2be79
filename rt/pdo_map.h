/*
 * The bus file's PDO mappings (irb140-bus/1: "index:sub:bits") as the library's master-side
 * codec (irb140_co_pdo_pack/_unpack): each mapped object's signedness comes from the CiA 402
 * dictionary (irb140_cia402_entries, looked up with irb140_co_od_find), never from a table of
 * our own; a mapping of an object the profile does not have, of the wrong length or of the
 * wrong direction (an RPDO may map only RPDO-mappable objects) is refused with the reason.
 * Setup code: called before the loop; the maps it fills are read in the cycle.
 */
#ifndef RT_PDO_MAP_H
#define RT_PDO_MAP_H

#include <stddef.h>
#include <stdint.h>
#include "irb140/canopen/pdo.h"
#include "irb140/drive/bus_file.h"

typedef struct rt_pdo_map {
    uint32_t cob_id;       /* the bus file's base + node */
    uint8_t transmission;  /* 0x1400.2 / 0x1800.2 */
    uint8_t sync_start;    /* TPDO 0x1800.6 (0: none) */
    int count;
    irb140_co_pdo_map_entry entry[IRB140_BUS_MAX_MAP];
    uint8_t length;        /* bytes: the mapped bits rounded up */
} rt_pdo_map;

/* The codec of one PDO of node `node` at `position` on its bus. Returns 0, or -1 with why. */
int rt_pdo_map_build(const irb140_bus_pdo *pdo, int is_tpdo, int node, int position, rt_pdo_map *out,
                     char *why, size_t size);
/* The slot of `index` in the map, or -1. */
int rt_pdo_map_slot(const rt_pdo_map *m, uint16_t index);
/* A mapped object's DBC signal name: its CiA 402 name as an identifier ("Controlword",
   "Position_actual_value"), written into buf[size]. */
const char *rt_pdo_map_signal_name(uint16_t index, uint8_t sub, char *buf, size_t size);
/* The unit on the bus of a CiA 402 object: "inc", "inc/s", "permille", "" (cia402.h). */
const char *rt_pdo_map_unit(uint16_t index);
/* The 0x1600/0x1A00 mapping entry k as written by SDO: index << 16 | sub << 8 | bits. */
uint32_t rt_pdo_map_entry_value(const rt_pdo_map *m, int k);

#endif
