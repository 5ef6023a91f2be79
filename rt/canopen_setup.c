/* irb140-rt --bus-file (canopen_setup.h). */
#include <stdio.h>
#include <string.h>
#include "irb140/drive/busload.h"
#include "canopen_setup.h"
#include "drive_bus_canopen.h"

/* The frames of one bus per cycle (busload.h): SYNC, RPDOs, TPDOs, heartbeats. Lockstep's
   TIME is the simulation's, not the network's, and is left out. */
static int bus_schedule(const rt_co_master *m, int b, irb140_busload_frame *f, int cap)
{
    const irb140_bus_config *c = &m->cfg;
    int nodes = 0, n = 0;
    for (int i = 0; i < m->node_count; ++i) nodes += m->node[i].bus == b;
    const rt_co_node *any = NULL;
    for (int i = 0; i < m->node_count; ++i)
        if (m->node[i].bus == b) any = &m->node[i];
    if (!any) return 0;
    const double cycles_per_ms = m->rate_hz / 1000.0;
    f[n++] = (irb140_busload_frame){"SYNC", c->sync_counter_overflow ? 1 : 0, 0, 0, 0, 1, 1, 0};
    for (int k = 0; k < any->rpdo_count && n < cap; ++k)
        f[n++] = (irb140_busload_frame){"RPDO", any->rpdo[k].length, 0, 0, 0, nodes, 1, 0};
    for (int k = 0; k < any->tpdo_count && n < cap; ++k)
        f[n++] = (irb140_busload_frame){"TPDO", any->tpdo[k].length, 0, 0, 0, nodes,
                                        any->tpdo[k].transmission <= 240 ? any->tpdo[k].transmission : 1,
                                        any->tpdo[k].sync_start != 0};
    if (n + 3 > cap) return n;
    f[n++] = (irb140_busload_frame){"master heartbeat", 1, 0, 0, 0, 1, c->master_heartbeat_ms * cycles_per_ms, 0};
    f[n++] = (irb140_busload_frame){"heartbeats", 1, 0, 0, 0, nodes, c->drives.heartbeat_ms * cycles_per_ms, 0};
    return n;
}

int rt_co_busload_report(const rt_co_master *m, FILE *out)
{
    int ok = 0;
    const double period_us = 1e6 / m->rate_hz;
    for (int b = 0; b < m->cfg.bus_count; ++b) {
        irb140_busload_frame frames[16];
        const int n = bus_schedule(m, b, frames, 16);
        const irb140_can_timing timing = {(double)m->cfg.bus[b].bitrate, 0.0};
        irb140_busload_schedule s;
        if (irb140_busload_schedule_of(&timing, frames, n, m->rate_hz, 1.0, &s) != 0) {
            fprintf(stderr, "irb140-rt: bus %s: the bus load could not be computed\n", m->cfg.bus[b].name);
            return -1;
        }
        const int fits = s.worst_cycle * 1e6 <= period_us;
        /* In lockstep the cycle ends at the plant's TIME, not at a deadline: a schedule that
           would not fit in real time is said, not refused. */
        const char *verdict = fits ? "" : m->lockstep ? ": the worst cycle would not fit in real time" : ": the worst cycle does not fit";
        fprintf(fits ? out : stderr,
                "irb140-rt: %sbus %s (%s, %.0f kbit/s): cycle mean %.1f us, worst %.1f us of the %.1f us period "
                "(%.0f%%)%s; at most %.0f Hz\n",
                fits ? "" : m->lockstep ? "warning: " : "error: ", m->cfg.bus[b].name, m->cfg.bus[b].spec,
                m->cfg.bus[b].bitrate / 1e3, s.mean_cycle * 1e6, s.worst_cycle * 1e6, period_us, s.utilisation * 100,
                verdict, s.max_rate);
        if (!fits && !m->lockstep) ok = -1;
    }
    return ok;
}

static int load(const rt_options *o, irb140_bus_config *cfg, irb140_bus_mode *mode)
{
    irb140_error err;
    memset(&err, 0, sizeof err);
    char msg[800];
    const int loaded = o->bus_file ? irb140_bus_config_load(o->bus_file, cfg, &err) : irb140_bus_config_builtin(cfg, &err);
    if (loaded || (o->bus && irb140_bus_config_set_specs(cfg, o->bus, &err))) {
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "irb140-rt: bus file: %s\n", msg);
        return -1;
    }
    *mode = cfg->drives.mode;
    if (o->mode) {
        int found = 0;
        for (int k = 0; k < IRB140_BUS_MODES; ++k)
            if (!strcmp(o->mode, irb140_bus_mode_name((irb140_bus_mode)k))) {
                *mode = (irb140_bus_mode)k;
                found = 1;
            }
        if (!found) {
            fprintf(stderr, "irb140-rt: --mode: '%s' is not CST, CSP or CSV\n", o->mode);
            return -1;
        }
    }
    return 0;
}

int rt_co_setup(const rt_options *o, int dof, rt_co_master *m, rt_drive_bus *db)
{
    static irb140_bus_config cfg;
    irb140_bus_mode mode;
    char why[400];
    if (load(o, &cfg, &mode)) return -1;
    if (rt_co_master_open(m, &cfg, mode, dof, o->rate, o->lockstep, why, sizeof why)) {
        fprintf(stderr, "irb140-rt: %s\n", why);
        return -1;
    }
    if (rt_co_busload_report(m, stdout)) {
        int virtual_buses = 1;
        for (int b = 0; b < cfg.bus_count; ++b)
            virtual_buses &= irb140_can_backend_of(m->bus[b]) == IRB140_CAN_BACKEND_UDP;
        if (!o->ignore_busload || !virtual_buses) {
            if (o->ignore_busload) fprintf(stderr, "irb140-rt: --ignore-busload applies to the user-space bus only\n");
            rt_co_master_close(m);
            return -1;
        }
        fprintf(stderr, "irb140-rt: warning: --ignore-busload: running the user-space buses anyway\n");
    }
    m->verbose = o->verbose_boot;
    if (rt_co_master_boot(m, why, sizeof why)) {
        fprintf(stderr, "irb140-rt: boot: %s\n", why);
        rt_co_master_close(m);
        return -1;
    }
    printf("irb140-rt: %d drives booted and configured (%s), NMT start sent\n", dof, irb140_bus_mode_name(mode));
    rt_co_bus_attach(db, m, dof, o->lockstep, o->rate);
    return 0;
}
