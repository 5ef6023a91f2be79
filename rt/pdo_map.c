/* The bus file's PDO mappings as the library's PDO codec (pdo_map.h). */
#include <stdio.h>
#include <string.h>
#include "irb140/canopen/od.h"
#include "irb140/drive/cia402.h"
#include "pdo_map.h"

/* The CiA 402 dictionary the mapped objects are looked up in (built once, read only after). */
static const irb140_co_od *profile_od(void)
{
    static irb140_cia402_objects objects;
    static irb140_co_entry entries[IRB140_402_ENTRY_COUNT];
    static irb140_co_od od;
    static int ready;
    if (!ready) {
        irb140_cia402_objects_init(&objects);
        int n = irb140_cia402_entries(&objects, entries, IRB140_402_ENTRY_COUNT);
        if (n < 0 || irb140_co_od_init(&od, entries, n, NULL) != 0) return NULL;
        ready = 1;
    }
    return &od;
}

static int is_signed_type(uint16_t type)
{
    return type == IRB140_CO_INTEGER8 || type == IRB140_CO_INTEGER16 || type == IRB140_CO_INTEGER32 ||
           type == IRB140_CO_INTEGER64;
}

/* One mapped object: it exists in the profile, may go this way, and has the mapped length. */
static int map_one(const irb140_co_od *od, const irb140_bus_pdo *pdo, int k, int is_tpdo,
                   irb140_co_pdo_map_entry *e, char *why, size_t size)
{
    const irb140_co_entry *oe = irb140_co_od_find(od, pdo->index[k], pdo->subindex[k]);
    if (!oe) {
        snprintf(why, size, "mapping %04X:%u: not an object of the CiA 402 profile", pdo->index[k], pdo->subindex[k]);
        return -1;
    }
    const unsigned need = is_tpdo ? IRB140_CO_TPDO : IRB140_CO_RPDO;
    if (!(oe->access & need)) {
        snprintf(why, size, "mapping %04X:%u (%s): not mappable into a%s", pdo->index[k], pdo->subindex[k],
                 oe->name, is_tpdo ? " TPDO" : "n RPDO");
        return -1;
    }
    const int bits = irb140_co_type_size(oe->type) * 8;
    if (bits != pdo->bits[k]) {
        snprintf(why, size, "mapping %04X:%u (%s): %u bits, the object's %s has %d", pdo->index[k],
                 pdo->subindex[k], oe->name, pdo->bits[k], irb140_co_type_name(oe->type), bits);
        return -1;
    }
    e->index = pdo->index[k];
    e->subindex = pdo->subindex[k];
    e->bits = pdo->bits[k];
    e->is_signed = (uint8_t)is_signed_type(oe->type);
    return 0;
}

int rt_pdo_map_build(const irb140_bus_pdo *pdo, int is_tpdo, int node, int position, rt_pdo_map *out,
                     char *why, size_t size)
{
    const irb140_co_od *od = profile_od();
    memset(out, 0, sizeof *out);
    if (!od) {
        snprintf(why, size, "the CiA 402 dictionary could not be built");
        return -1;
    }
    unsigned bits = 0;
    for (int k = 0; k < pdo->count; ++k) {
        if (map_one(od, pdo, k, is_tpdo, &out->entry[k], why, size)) return -1;
        bits += pdo->bits[k];
    }
    if (bits > IRB140_CO_PDO_MAX_BITS) {
        snprintf(why, size, "%u mapped bits exceed a classical frame's 64", bits);
        return -1;
    }
    out->count = pdo->count;
    out->length = (uint8_t)((bits + 7) / 8);
    out->cob_id = pdo->cob_base + (uint32_t)node;
    out->transmission = pdo->transmission;
    out->sync_start = (uint8_t)(pdo->sync_start_position ? position : 0);
    return 0;
}

int rt_pdo_map_slot(const rt_pdo_map *m, uint16_t index)
{
    for (int k = 0; k < m->count; ++k)
        if (m->entry[k].index == index) return k;
    return -1;
}

uint32_t rt_pdo_map_entry_value(const rt_pdo_map *m, int k)
{
    return IRB140_CO_PDO_MAP(m->entry[k].index, m->entry[k].subindex, m->entry[k].bits);
}

const char *rt_pdo_map_signal_name(uint16_t index, uint8_t sub, char *buf, size_t size)
{
    const irb140_co_od *od = profile_od();
    const irb140_co_entry *e = od ? irb140_co_od_find(od, index, sub) : NULL;
    snprintf(buf, size, "%s", e && e->name ? e->name : "Object");
    size_t n = 0;
    for (size_t k = 0; buf[k]; ++k) {
        const char c = buf[k];
        const int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
        if (ok) buf[n++] = c;
        else if (n > 0 && buf[n - 1] != '_') buf[n++] = '_';
    }
    while (n > 0 && buf[n - 1] == '_') --n;
    buf[n] = 0;
    return buf;
}

const char *rt_pdo_map_unit(uint16_t index)
{
    switch (index) {
    case IRB140_402_POSITION_ACTUAL:
    case IRB140_402_TARGET_POSITION: return "inc";
    case IRB140_402_VELOCITY_ACTUAL:
    case IRB140_402_TARGET_VELOCITY:
    case IRB140_402_VELOCITY_OFFSET: return "inc/s";
    case IRB140_402_TARGET_TORQUE:
    case IRB140_402_TORQUE_ACTUAL:
    case IRB140_402_TORQUE_OFFSET:
    case IRB140_402_MAX_TORQUE:
    case IRB140_402_CURRENT_ACTUAL: return "permille";
    default: return "";
    }
}
