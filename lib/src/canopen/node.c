/*
 * A CiA 301 slave node: its object dictionary assembled from the protocol objects' entries
 * and the application's, and the power-on values that reset communication restores
 * (irb140/canopen/node.h). The per-frame and per-cycle processing is node_cycle.c.
 */
#include <stdlib.h>
#include <string.h>
#include "irb140/canopen/node.h"

#define FAIL(why) do { if (reason) *reason = (why); return IRB140_E_INVAL; } while (0)

#define ENTRY(i, s, ot, t, a, obj, nm, p)                                                                     \
    (irb140_co_entry){.index = (i), .subindex = (s), .object_type = IRB140_CO_OBJ_##ot, .type = IRB140_CO_##t, \
                      .access = (a), .name = (nm), .object_name = (obj), .data = (p), .size = sizeof *(p)}

static int by_index(const void *a, const void *b)
{
    const irb140_co_entry *x = a, *y = b;
    const uint32_t kx = (uint32_t)x->index << 8 | x->subindex, ky = (uint32_t)y->index << 8 | y->subindex;
    return kx < ky ? -1 : kx > ky;
}

/* 0x1000, 0x1008, 0x1018: the node's own identification objects. */
static int identity_entries(irb140_co_node *n, irb140_co_entry *e)
{
    static const char *const names[4] = {"Vendor-ID", "Product code", "Revision number", "Serial number"};
    const char *obj = "Identity object";
    int k = 0;
    e[k++] = ENTRY(0x1000, 0, VAR, UNSIGNED32, IRB140_CO_READ | IRB140_CO_CONST, NULL, "Device type",
                   &n->device_type);
    e[k] = ENTRY(0x1008, 0, VAR, VISIBLE_STRING, IRB140_CO_READ | IRB140_CO_CONST, NULL,
                 "Manufacturer device name", &n->name);
    e[k].size = sizeof n->name;
    e[k++].length = &n->name_length;
    e[k++] = ENTRY(0x1018, 0, RECORD, UNSIGNED8, IRB140_CO_READ | IRB140_CO_CONST, obj,
                   "Highest sub-index supported", &n->identity_count);
    for (int i = 0; i < 4; ++i)
        e[k++] = ENTRY(0x1018, (uint8_t)(1 + i), RECORD, UNSIGNED32, IRB140_CO_READ | IRB140_CO_CONST, obj, names[i],
                       &n->identity[i]);
    return k;
}

/* Every communication object's entries, unsorted; returns the count or a negative error. */
static int comm_entries(irb140_co_node *n, irb140_co_entry *e, int cap)
{
    int k = identity_entries(n, e), r;
    if ((r = irb140_co_emcy_entries(&n->emcy, e + k, cap - k)) < 0) return r;
    k += r;
    if ((r = irb140_co_sync_entries(&n->sync, e + k, cap - k)) < 0) return r;
    k += r;
    if ((r = irb140_co_hb_consumer_entries(&n->hbc, e + k, cap - k)) < 0) return r;
    k += r;
    if ((r = irb140_co_hb_producer_entries(&n->hb, e + k, cap - k)) < 0) return r;
    k += r;
    for (int i = 0; i < 2 * IRB140_CO_NODE_PDOS; ++i) {
        irb140_co_pdo *p = i < IRB140_CO_NODE_PDOS ? &n->rpdo[i] : &n->tpdo[i - IRB140_CO_NODE_PDOS];
        if ((r = irb140_co_pdo_comm_entries(p, e + k, cap - k)) < 0) return r;
        k += r;
        if ((r = irb140_co_pdo_map_entries(p, e + k, cap - k)) < 0) return r;
        k += r;
    }
    return k;
}

/* One PDO at its power-on values: the predefined set's COB-ID, the default type and mapping;
   a PDO without a default mapping is not valid (it would send empty frames). */
static int pdo_default(irb140_co_node *n, irb140_co_pdo *p, int is_tpdo, int number,
                       const struct irb140_co_node_pdo_default *d)
{
    if (irb140_co_pdo_init(p, &n->od, is_tpdo, (uint16_t)number, n->cfg.node_id, NULL)) return IRB140_E_INVAL;
    const uint32_t cob = p->cob_id;
    p->cob_id |= IRB140_CO_COBID_INVALID;
    if (d->count && irb140_co_pdo_set_mapping(p, d->map, d->count, NULL)) return IRB140_E_INVAL;
    if (d->transmission) p->transmission = d->transmission;
    p->sync_start = d->sync_start;
    if (d->count) p->cob_id = cob;
    return 0;
}

/* The communication objects' power-on values (init and reset communication, CiA 301 7.3.2).
   The OD entries keep pointing at the same fields. */
static int comm_defaults(irb140_co_node *n, int with_maps, const char **reason)
{
    const irb140_co_node_config *c = &n->cfg;
    if (irb140_co_sync_init(&n->sync, IRB140_CO_COB_SYNC, c->sync_period_us, c->sync_overflow, reason)) return IRB140_E_INVAL;
    n->sync.timeout_us = c->sync_timeout_us;
    if (irb140_co_emcy_init(&n->emcy, c->node_id, 0, 0, reason)) return IRB140_E_INVAL;
    if (irb140_co_hb_producer_init(&n->hb, c->node_id, c->heartbeat_ms, reason)) return IRB140_E_INVAL;
    if (irb140_co_hb_consumer_init(&n->hbc, n->monitors, IRB140_CO_NODE_HB_MONITORS, reason)) return IRB140_E_INVAL;
    for (int i = 0; i < IRB140_CO_NODE_PDOS && !with_maps; ++i)
        if (irb140_co_pdo_init(&n->rpdo[i], &n->od, 0, (uint16_t)(i + 1), c->node_id, reason) ||
            irb140_co_pdo_init(&n->tpdo[i], &n->od, 1, (uint16_t)(i + 1), c->node_id, reason))
            return IRB140_E_INVAL;
    for (int i = 0; i < IRB140_CO_NODE_PDOS && with_maps; ++i)
        if (pdo_default(n, &n->rpdo[i], 0, i + 1, &c->rpdo[i]) || pdo_default(n, &n->tpdo[i], 1, i + 1, &c->tpdo[i]))
            FAIL("node: a default PDO mapping is refused (not mappable, or above 64 bits)");
    n->sync_counter = 0;
    return 0;
}

/* The hooks of every object: the order rules of CiA 301 and the consumer-time floor. */
static void floor_done(void *user, irb140_co_od *od, const irb140_co_entry *e)
{
    (void)od;
    irb140_co_node *n = user;
    if (e->subindex == 0 || e->subindex > IRB140_CO_NODE_HB_MONITORS) return;
    irb140_co_hb_monitor *m = &n->monitors[e->subindex - 1];
    if (m->time_ms && m->time_ms < n->monitor_floor_ms) m->time_ms = n->monitor_floor_ms;
}

static int attach_hooks(irb140_co_node *n)
{
    n->pdos = (irb140_co_pdo_set){n->rpdo, IRB140_CO_NODE_PDOS, n->tpdo, IRB140_CO_NODE_PDOS};
    const irb140_co_hook floor = {0x1016, 0x1016, NULL, floor_done, n};
    if (irb140_co_sync_attach(&n->sync, &n->od) || irb140_co_emcy_attach(&n->emcy, &n->od) ||
        irb140_co_hb_attach(&n->hb, &n->hbc, &n->od) || irb140_co_od_add_hook(&n->od, &floor) ||
        irb140_co_pdo_attach(&n->pdos, &n->od))
        return IRB140_E_RANGE;
    return 0;
}

static int identity_values(irb140_co_node *n, const char **reason)
{
    const irb140_co_node_config *c = &n->cfg;
    const size_t len = c->device_name ? strlen(c->device_name) : 0;
    if (len >= sizeof n->name) FAIL("node: device name (0x1008) longer than its 63 characters");
    memcpy(n->name, c->device_name ? c->device_name : "", len + 1);
    n->name_length = (uint16_t)len;
    n->device_type = c->device_type;
    n->identity_count = 4;
    n->identity[0] = c->vendor_id, n->identity[1] = c->product_code;
    n->identity[2] = c->revision, n->identity[3] = c->serial;
    return 0;
}

int irb140_co_node_init(irb140_co_node *n, const irb140_co_node_config *cfg, const char **reason)
{
    if (!n || !cfg) FAIL("node: NULL argument");
    if (cfg->node_id < 1 || cfg->node_id > IRB140_CO_NODE_MAX) FAIL("node: node id outside 1..127");
    if (cfg->app_count < 0 || cfg->app_count > IRB140_CO_NODE_APP_MAX || (cfg->app_count && !cfg->app))
        FAIL("node: application entries: more than IRB140_CO_NODE_APP_MAX, or NULL");
    memset(n, 0, sizeof *n);
    n->cfg = *cfg;
    n->monitor_ns = -1;
    if (identity_values(n, reason)) return IRB140_E_INVAL;
    if (irb140_co_nmt_init(&n->nmt, cfg->node_id, reason)) return IRB140_E_INVAL;
    if (comm_defaults(n, 0, reason)) return IRB140_E_INVAL;
    int k = comm_entries(n, n->entries, IRB140_CO_NODE_COMM_ENTRIES);
    if (k < 0) FAIL("node: communication entries exceed IRB140_CO_NODE_COMM_ENTRIES");
    for (int i = 0; i < cfg->app_count; ++i) {
        if (cfg->app[i].index < 0x2000) FAIL("node: an application entry below 0x2000 (communication area)");
        n->entries[k++] = cfg->app[i];
    }
    qsort(n->entries, (size_t)k, sizeof n->entries[0], by_index);
    if (irb140_co_od_init(&n->od, n->entries, k, NULL)) FAIL("node: the object dictionary is refused (duplicate entry?)");
    n->od.info = cfg->info;
    if (attach_hooks(n)) FAIL("node: too many write hooks (IRB140_CO_MAX_HOOKS)");
    /* the PDOs resolve their default mappings against the complete dictionary */
    if (comm_defaults(n, 1, reason)) return IRB140_E_INVAL;
    if (irb140_co_sdo_server_init(&n->sdo, &n->od, cfg->node_id, n->sdo_buffer, sizeof n->sdo_buffer, 0))
        FAIL("node: SDO server");
    return 0;
}

int irb140_co_node_reset_comm(irb140_co_node *n)
{
    if (comm_defaults(n, 1, NULL)) return IRB140_E_INVAL;
    irb140_co_sdo_server_init(&n->sdo, &n->od, n->cfg.node_id, n->sdo_buffer, sizeof n->sdo_buffer, 0);
    return 0;
}

uint8_t irb140_co_node_state(const irb140_co_node *n) { return n->nmt.state; }
