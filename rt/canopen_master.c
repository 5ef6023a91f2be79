/* The master's setup: the network from the bus file, the buses, the boot of every node
   (canopen_master.h). */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include "irb140/canopen/canopen.h"
#include "irb140/canopen/nmt.h"
#include "irb140/drive/cia402.h"
#include "canopen_config.h"
#include "canopen_master.h"

int64_t rt_co_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* Node i+1's place in the network and its PDO codecs. */
static int node_setup(rt_co_master *m, int i, char *why, size_t size)
{
    rt_co_node *n = &m->node[i];
    const irb140_bus_drives *d = &m->cfg.drives;
    n->id = (uint8_t)(i + 1);
    n->bus = irb140_bus_config_bus_of(&m->cfg, n->id, &n->position);
    if (n->bus < 0) {
        snprintf(why, size, "node %u (joint %d): on no bus of the bus file", n->id, i + 1);
        return -1;
    }
    char reason[160];
    n->rpdo_count = d->rpdo_count[m->mode];
    for (int k = 0; k < n->rpdo_count; ++k)
        if (rt_pdo_map_build(&d->rpdo[m->mode][k], 0, n->id, n->position, &n->rpdo[k], reason, sizeof reason)) {
            snprintf(why, size, "node %u: RPDO%d (%s): %s", n->id, k + 1, irb140_bus_mode_name(m->mode), reason);
            return -1;
        }
    n->tpdo_count = d->tpdo_count;
    for (int k = 0; k < n->tpdo_count; ++k)
        if (rt_pdo_map_build(&d->tpdo[k], 1, n->id, n->position, &n->tpdo[k], reason, sizeof reason)) {
            snprintf(why, size, "node %u: TPDO%d: %s", n->id, k + 1, reason);
            return -1;
        }
    if (n->rpdo_count < 1 || rt_pdo_map_slot(&n->rpdo[0], IRB140_402_CONTROLWORD) < 0) {
        snprintf(why, size, "node %u: RPDO1 in %s must map the control word 6040h", n->id, irb140_bus_mode_name(m->mode));
        return -1;
    }
    return 0;
}

static int open_buses(rt_co_master *m, char *why, size_t size)
{
    for (int b = 0; b < m->cfg.bus_count; ++b) {
        irb140_can_options opt;
        memset(&opt, 0, sizeof opt);
        int rc = irb140_can_open(&m->bus[b], m->cfg.bus[b].spec, &opt);
        if (!rc) rc = irb140_can_set_error_mask(m->bus[b], IRB140_CAN_ERR_DEFAULT_MASK);
        if (rc) {
            snprintf(why, size, "bus %s: irb140_can_open(%s): %s", m->cfg.bus[b].name, m->cfg.bus[b].spec,
                     irb140_strerror(rc));
            return -1;
        }
    }
    return 0;
}

int rt_co_master_open(rt_co_master *m, const irb140_bus_config *cfg, irb140_bus_mode mode, int dof, double rate_hz,
                      int lockstep, char *why, size_t size)
{
    memset(m, 0, sizeof *m);
    m->cfg = *cfg;
    m->mode = mode;
    m->rate_hz = rate_hz;
    m->period_ns = llround(1e9 / rate_hz);
    m->lockstep = lockstep;
    m->node_count = dof;
    for (int i = 0; i < dof; ++i)
        if (node_setup(m, i, why, size)) return -1;
    const char *reason = NULL;
    if (irb140_co_hb_producer_init(&m->hb, cfg->master_node_id, cfg->master_heartbeat_ms, &reason) ||
        irb140_co_hb_consumer_init(&m->hbc, m->monitors, dof, &reason)) {
        snprintf(why, size, "master heartbeat: %s", reason ? reason : "bad settings");
        return -1;
    }
    for (int i = 0; i < dof; ++i)
        irb140_co_hb_consumer_set(&m->hbc, i, IRB140_CO_HB_ENTRY(i + 1, cfg->heartbeat_timeout_ms), &reason);
    if (open_buses(m, why, size)) {
        rt_co_master_close(m);
        return -1;
    }
    return 0;
}

void rt_co_master_close(rt_co_master *m)
{
    for (int b = 0; b < IRB140_BUS_MAX; ++b) {
        if (m->bus[b]) irb140_can_close(m->bus[b]);
        m->bus[b] = NULL;
    }
}

const rt_co_node *rt_co_master_node(const rt_co_master *m, int joint)
{
    return joint >= 0 && joint < m->node_count ? &m->node[joint] : NULL;
}

static int send_nmt(rt_co_master *m, int bus, uint8_t cs, uint8_t node, char *why, size_t size)
{
    irb140_can_frame f;
    const char *reason = NULL;
    int rc = irb140_co_nmt_encode(cs, node, &f, &reason);
    if (!rc) rc = irb140_can_send(m->bus[bus], &f);
    if (rc) snprintf(why, size, "node %u: NMT 0x%02X: %s", node, cs, reason ? reason : irb140_strerror(rc));
    return rc ? -1 : 0;
}

/* Reset communication of every node of bus b, then wait for all their boot-ups. */
static int reset_and_wait_bootup(rt_co_master *m, int b, char *why, size_t size)
{
    int pending[IRB140_MAX_DOF] = {0}, left = 0;
    for (int i = 0; i < m->node_count; ++i)
        if (m->node[i].bus == b) {
            if (send_nmt(m, b, IRB140_CO_NMT_RESET_COMMUNICATION, m->node[i].id, why, size)) return -1;
            pending[i] = 1;
            ++left;
        }
    const int64_t end = rt_co_now_ns() + (int64_t)m->cfg.boot_timeout_ms * 1000000;
    while (left > 0) {
        const int64_t now = rt_co_now_ns();
        irb140_can_frame f;
        if (now >= end) break;
        if (irb140_can_receive(m->bus[b], &f, (long)((end - now) / 1000) + 1) != 0) continue;
        uint8_t node, state;
        if (irb140_co_heartbeat_decode(&f, &node, &state, NULL) != 0 || state != IRB140_CO_STATE_BOOTUP) continue;
        if (node >= 1 && node <= m->node_count && pending[node - 1]) {
            pending[node - 1] = 0;
            --left;
        }
    }
    for (int i = 0; i < m->node_count; ++i)
        if (pending[i]) {
            snprintf(why, size, "node %u (bus %s): no boot-up (0x%03X, state 0) within %u ms of NMT reset communication",
                     i + 1, m->cfg.bus[b].name, 0x700 + i + 1, m->cfg.boot_timeout_ms);
            return -1;
        }
    return 0;
}

/* 0x1000 and 0x1018.1..3 against the bus file. */
static int check_identity(const rt_co_master *m, rt_co_sdo_ctx *c)
{
    const irb140_bus_drives *d = &m->cfg.drives;
    static const char *const names[] = {"device type", "vendor id", "product code", "revision"};
    const uint16_t index[] = {0x1000, 0x1018, 0x1018, 0x1018};
    const uint32_t want[] = {d->device_type, d->vendor_id, d->product_code, d->revision_major};
    for (int k = 0; k < 4; ++k) {
        uint32_t v;
        if (rt_co_sdo_read(c, index[k], (uint8_t)k, 4, &v)) return -1;
        const uint32_t got = k == 3 ? v >> 16 : v;
        if (got != want[k]) {
            snprintf(c->why, c->size, "node %u: %04Xh.%d (%s%s) is 0x%X, expected 0x%X (bus file)", c->node, index[k], k,
                     names[k], k == 3 ? ", major = high 16 bits" : "", got, want[k]);
            return -1;
        }
    }
    return 0;
}

/* The scaling objects and the factors from them. */
static int read_scaling(rt_co_node *n, rt_co_sdo_ctx *c)
{
    if (rt_co_sdo_read(c, IRB140_402_ENCODER_RESOLUTION, 1, 4, &n->encoder_increments) ||
        rt_co_sdo_read(c, IRB140_402_ENCODER_RESOLUTION, 2, 4, &n->encoder_revolutions) ||
        rt_co_sdo_read(c, IRB140_402_GEAR_RATIO, 1, 4, &n->gear_motor) ||
        rt_co_sdo_read(c, IRB140_402_GEAR_RATIO, 2, 4, &n->gear_shaft) ||
        rt_co_sdo_read(c, IRB140_402_RATED_TORQUE, 0, 4, &n->rated_torque_mNm))
        return -1;
    int uses_current = 0;
    for (int k = 0; k < n->tpdo_count; ++k) uses_current |= rt_pdo_map_slot(&n->tpdo[k], IRB140_402_CURRENT_ACTUAL) >= 0;
    if (uses_current && rt_co_sdo_read(c, IRB140_402_RATED_CURRENT, 0, 4, &n->rated_current_mA)) return -1;
    if (!n->encoder_increments || !n->encoder_revolutions || !n->gear_motor || !n->gear_shaft || !n->rated_torque_mNm) {
        snprintf(c->why, c->size, "node %u: a scaling object is 0 (608Fh %u/%u, 6091h %u/%u, 6076h %u), expected nonzero",
                 n->id, n->encoder_increments, n->encoder_revolutions, n->gear_motor, n->gear_shaft, n->rated_torque_mNm);
        return -1;
    }
    const double gear = (double)n->gear_motor / (double)n->gear_shaft;
    n->rad_per_increment = 2.0 * M_PI * (double)n->encoder_revolutions / (double)n->encoder_increments / gear;
    n->nm_per_permille = (double)n->rated_torque_mNm * 1e-6 * gear;
    return 0;
}

int rt_co_master_boot(rt_co_master *m, char *why, size_t size)
{
    for (int b = 0; b < m->cfg.bus_count; ++b)
        if (reset_and_wait_bootup(m, b, why, size)) return -1;
    for (int i = 0; i < m->node_count; ++i) {
        rt_co_node *n = &m->node[i];
        rt_co_sdo_ctx c = {m->bus[n->bus], n->id, (int64_t)m->cfg.sdo_timeout_ms * 1000000, m->verbose, why, size};
        if (check_identity(m, &c) || rt_co_config_node(m, n, &c) || read_scaling(n, &c)) return -1;
    }
    /* what came during the boot (boot-ups, PRE-OPERATIONAL heartbeats) is not the loop's */
    for (int b = 0; b < m->cfg.bus_count; ++b) {
        irb140_can_frame f;
        while (irb140_can_receive(m->bus[b], &f, 0) == 0) {
        }
    }
    for (int i = 0; i < m->node_count; ++i)
        if (send_nmt(m, m->node[i].bus, IRB140_CO_NMT_START, m->node[i].id, why, size)) return -1;
    m->start_ns = m->lockstep ? 0 : rt_co_now_ns();
    return 0;
}
