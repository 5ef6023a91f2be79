/* The master's SDO downloads and their read-back (canopen_config.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "irb140/canopen/canopen.h"
#include "irb140/canopen/sdo.h"
#include "irb140/drive/cia402.h"
#include "canopen_config.h"

/* The reason of a failed transfer: the abort code's text, or the bus's error. */
static int transfer_failed(rt_co_sdo_ctx *c, const irb140_co_sdo_client *cl, int rc, const char *what,
                           uint16_t index, uint8_t sub, const char *expected)
{
    if (rc == IRB140_E_TIMEOUT || rc == IRB140_E_INVAL)
        snprintf(c->why, c->size, "node %u: SDO %s %04Xh.%u: abort 0x%08X (%s)%s, expected %s", c->node, what, index,
                 sub, cl->abort_code, irb140_co_abort_text(cl->abort_code),
                 rc == IRB140_E_TIMEOUT ? ": no answer in time" : cl->aborted_by_server ? " from the drive" : "",
                 expected);
    else
        snprintf(c->why, c->size, "node %u: SDO %s %04Xh.%u: %s, expected %s", c->node, what, index, sub,
                 irb140_strerror(rc), expected);
    return -1;
}

int rt_co_sdo_read(rt_co_sdo_ctx *c, uint16_t index, uint8_t sub, int bytes, uint32_t *value)
{
    irb140_co_sdo_client cl;
    uint8_t buf[8] = {0};
    irb140_co_sdo_client_init(&cl, c->node, c->timeout_ns);
    int rc = irb140_co_sdo_client_transfer_blocking(&cl, c->bus, IRB140_CO_SDO_UPLOAD, index, sub, buf, sizeof buf,
                                                    c->timeout_ns);
    char expected[48];
    snprintf(expected, sizeof expected, "%d bytes", bytes);
    if (rc) return transfer_failed(c, &cl, rc, "upload", index, sub, expected);
    if ((int)cl.length != bytes) {
        snprintf(c->why, c->size, "node %u: SDO upload %04Xh.%u: %u bytes, expected %d", c->node, index, sub,
                 cl.length, bytes);
        return -1;
    }
    *value = 0;
    for (int k = 0; k < bytes; ++k) *value |= (uint32_t)buf[k] << (8 * k);
    return 0;
}

int rt_co_sdo_write_checked(rt_co_sdo_ctx *c, uint16_t index, uint8_t sub, int bytes, uint32_t value)
{
    uint8_t buf[4];
    for (int k = 0; k < 4; ++k) buf[k] = (uint8_t)(value >> (8 * k));
    irb140_co_sdo_client cl;
    irb140_co_sdo_client_init(&cl, c->node, c->timeout_ns);
    if (c->verbose) printf("irb140-rt: node %u: %04Xh.%u = 0x%X\n", c->node, index, sub, value);
    int rc = irb140_co_sdo_client_transfer_blocking(&cl, c->bus, IRB140_CO_SDO_DOWNLOAD, index, sub, buf,
                                                    (uint32_t)bytes, c->timeout_ns);
    char expected[48];
    snprintf(expected, sizeof expected, "0x%X accepted", value);
    if (rc) return transfer_failed(c, &cl, rc, "download", index, sub, expected);
    uint32_t back = 0;
    if (rt_co_sdo_read(c, index, sub, bytes, &back)) return -1;
    const uint32_t mask = bytes == 4 ? 0xFFFFFFFFu : (1u << (8 * bytes)) - 1u;
    if ((back & mask) != (value & mask)) {
        snprintf(c->why, c->size, "node %u: %04Xh.%u reads back 0x%X, expected 0x%X (as written)", c->node, index, sub,
                 back, value & mask);
        return -1;
    }
    return 0;
}

int rt_co_interpolation_period(double rate_hz, uint8_t *value, int8_t *index)
{
    const double period_us = 1e6 / rate_hz;
    const long us = lround(period_us);
    if (fabs(period_us - (double)us) > 1e-6) return -1;
    if (us % 1000 == 0 && us / 1000 <= 255) {
        *value = (uint8_t)(us / 1000);
        *index = -3;
    } else if (us <= 255) {
        *value = (uint8_t)us;
        *index = -6;
    } else if (us % 100 == 0 && us / 100 <= 255) {
        *value = (uint8_t)(us / 100);
        *index = -4;
    } else {
        return -1;
    }
    return 0;
}

/* 0x1006/0x1019 (0x1019 may change only while 0x1006 is 0, CiA 301 7.5.2.26), heartbeats. */
static int config_communication(const rt_co_master *m, const rt_co_node *n, rt_co_sdo_ctx *c)
{
    const irb140_bus_config *cfg = &m->cfg;
    const uint32_t period_us = (uint32_t)llround(1e6 / m->rate_hz);
    if (rt_co_sdo_write_checked(c, 0x1006, 0, 4, 0) || rt_co_sdo_write_checked(c, 0x1019, 0, 1, cfg->sync_counter_overflow) ||
        rt_co_sdo_write_checked(c, 0x1006, 0, 4, period_us))
        return -1;
    (void)n;
    return rt_co_sdo_write_checked(c, 0x1017, 0, 2, cfg->drives.heartbeat_ms) ||
                   rt_co_sdo_write_checked(c, 0x1016, 1, 4,
                                           IRB140_CO_HB_ENTRY(cfg->master_node_id, cfg->drives.master_timeout_ms))
               ? -1
               : 0;
}

/* Fault reactions, following error, mode, interpolation period (CiA 402). */
static int config_profile(const rt_co_master *m, rt_co_sdo_ctx *c)
{
    const irb140_bus_drives *d = &m->cfg.drives;
    uint8_t ip_value;
    int8_t ip_index;
    if (rt_co_interpolation_period(m->rate_hz, &ip_value, &ip_index)) {
        snprintf(c->why, c->size, "node %u: 60C2h: the period of %g Hz is no value · 10^-3, -4 or -6 s of 1..255",
                 c->node, m->rate_hz);
        return -1;
    }
    return rt_co_sdo_write_checked(c, IRB140_402_ABORT_CONNECTION_OPTION, 0, 2, (uint16_t)d->abort_connection_option) ||
                   rt_co_sdo_write_checked(c, IRB140_402_QUICK_STOP_OPTION, 0, 2, (uint16_t)d->quick_stop_option) ||
                   rt_co_sdo_write_checked(c, IRB140_402_FAULT_REACTION_OPTION, 0, 2, (uint16_t)d->fault_reaction_option) ||
                   rt_co_sdo_write_checked(c, IRB140_402_FOLLOWING_ERROR_WINDOW, 0, 4, d->following_error_window) ||
                   rt_co_sdo_write_checked(c, IRB140_402_FOLLOWING_ERROR_TIMEOUT, 0, 2, d->following_error_timeout_ms) ||
                   rt_co_sdo_write_checked(c, IRB140_402_MODES_OF_OPERATION, 0, 1,
                                           (uint8_t)irb140_bus_mode_cia402(m->mode)) ||
                   rt_co_sdo_write_checked(c, IRB140_402_INTERPOLATION_PERIOD, 1, 1, ip_value) ||
                   rt_co_sdo_write_checked(c, IRB140_402_INTERPOLATION_PERIOD, 2, 1, (uint8_t)ip_index)
               ? -1
               : 0;
}

/* One PDO (CiA 301 7.5.2.35..38): invalid, mapping cleared, entries, count, transmission type,
   (TPDO) sync start, valid. comm = 0x1400/0x1800 + n, map = comm + 0x200. */
static int config_pdo(const rt_pdo_map *p, uint16_t comm, int is_tpdo, rt_co_sdo_ctx *c)
{
    const uint16_t map = (uint16_t)(comm + 0x200);
    if (rt_co_sdo_write_checked(c, comm, 1, 4, p->cob_id | IRB140_CO_COBID_INVALID) ||
        rt_co_sdo_write_checked(c, map, 0, 1, 0))
        return -1;
    for (int k = 0; k < p->count; ++k)
        if (rt_co_sdo_write_checked(c, map, (uint8_t)(k + 1), 4, rt_pdo_map_entry_value(p, k))) return -1;
    if (rt_co_sdo_write_checked(c, map, 0, 1, (uint32_t)p->count) ||
        rt_co_sdo_write_checked(c, comm, 2, 1, p->transmission))
        return -1;
    if (is_tpdo && rt_co_sdo_write_checked(c, comm, 6, 1, p->sync_start)) return -1;
    return rt_co_sdo_write_checked(c, comm, 1, 4, p->cob_id);
}

int rt_co_config_node(const rt_co_master *m, const rt_co_node *n, rt_co_sdo_ctx *c)
{
    if (config_communication(m, n, c) || config_profile(m, c)) return -1;
    for (int k = 0; k < n->rpdo_count; ++k)
        if (config_pdo(&n->rpdo[k], (uint16_t)(0x1400 + k), 0, c)) return -1;
    for (int k = 0; k < n->tpdo_count; ++k)
        if (config_pdo(&n->tpdo[k], (uint16_t)(0x1800 + k), 1, c)) return -1;
    return 0;
}
