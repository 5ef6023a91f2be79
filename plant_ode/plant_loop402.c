/* irb140-plant on a CANopen network (plant_loop402.h). */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include "cli.h"
#include "irb140/canopen/eds.h"
#include "plant_loop402.h"

static plant402 g_net; /* large (six nodes' dictionaries): static, one per process */

static int64_t ns_of(double s) { return (int64_t)llround(s * 1e9); }

static int load_bus_file(const plant_loop *p, irb140_bus_config *cfg)
{
    irb140_error err;
    char msg[600];
    const int loaded = p->opt.bus_file ? irb140_bus_config_load(p->opt.bus_file, cfg, &err)
                                       : irb140_bus_config_builtin(cfg, &err);
    if (loaded ||
        (p->opt.bus && irb140_bus_config_set_specs(cfg, p->opt.bus, &err))) {
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "irb140-plant: %s\n", msg);
        return 1;
    }
    return 0;
}

/* One control period with the drives' loops: commands, physics, feedback, truth. */
static void advance(plant_loop *p, plant402 *n)
{
    plant402_command(n);
    plant_sim_period(&p->sim);
    ++p->periods;
    plant402_feedback(n, ns_of(p->sim.t));
    if (p->truth) plant_truth_row(p->truth, &p->sim);
    if (p->lcm.lcm && p->periods % (unsigned long long)p->opt.truth_every == 0) plant_lcm_publish(&p->lcm, &p->sim);
}

/* A SYNC on bus b. Lockstep: the cycle's last SYNC advances one period and answers every
   bus. Real time: the periods due by now, then the answer on b. */
static void on_sync(plant_loop *p, plant402 *n, int b, const irb140_can_frame *f)
{
    if (p->opt.lockstep) {
        if (!plant402_cycle_complete(n)) return;
        advance(p, n);
        for (int k = 0; k < n->cfg.bus_count; ++k) plant402_answer(n, k, ns_of(p->sim.t));
        return;
    }
    if (b == 0) plant_clock_note_sync_delay(&p->clock, f->timestamp_ns, p->sim.t);
    const unsigned long long due = plant_clock_sync(&p->clock, cli_monotonic_s(), p->periods);
    while (p->periods < due) advance(p, n);
    plant402_answer(n, b, ns_of(p->sim.t));
}

/* Wait for frames on every bus (poll), at most wait_s. Returns the poll result. */
static int wait_frames(const plant402 *n, double wait_s)
{
    struct pollfd fds[IRB140_BUS_MAX];
    for (int b = 0; b < n->cfg.bus_count; ++b) fds[b] = (struct pollfd){irb140_can_fd(n->bus[b]), POLLIN, 0};
    return poll(fds, (nfds_t)n->cfg.bus_count, (int)ceil(wait_s * 1e3));
}

static int receive_all(plant_loop *p, plant402 *n)
{
    irb140_can_frame frames[16];
    for (int b = 0; b < n->cfg.bus_count; ++b) {
        const int k = irb140_can_receive_batch(n->bus[b], frames, 16, 0);
        if (k == IRB140_E_SYSTEM) {
            if (errno == EINTR || errno == EAGAIN) continue;
            perror("irb140-plant: recvmmsg");
            return 1;
        }
        for (int j = 0; j < k; ++j)
            if (plant402_take(n, b, &frames[j], ns_of(p->sim.t), ns_of(cli_monotonic_s())))
                on_sync(p, n, b, &frames[j]);
    }
    return 0;
}

static int run(plant_loop *p, plant402 *n, volatile sig_atomic_t *stop)
{
    plant_clock_init(&p->clock, p->node.period, cli_monotonic_s());
    while (!*stop) {
        if (p->opt.duration > 0 && p->sim.t >= p->opt.duration - 1e-9) break;
        const double wait = p->opt.lockstep ? 0.005 : fmax(0.0, fmin(p->clock.next_tick - cli_monotonic_s(), 0.005));
        if (wait_frames(n, wait) < 0 && errno != EINTR) { perror("irb140-plant: poll"); return 1; }
        if (receive_all(p, n)) return 1;
        if (!p->opt.lockstep) {
            plant_clock_follow_grid(&p->clock, p->periods);
            while (plant_clock_tick_due(&p->clock)) {
                advance(p, n);
                plant_clock_ticked(&p->clock, p->periods);
            }
        }
        plant402_process(n, ns_of(p->sim.t), ns_of(cli_monotonic_s()));
    }
    return 0;
}

int plant_loop402_run(plant_loop *p, volatile sig_atomic_t *stop)
{
    irb140_bus_config cfg;
    if (load_bus_file(p, &cfg)) return 1;
    plant402 *n = &g_net;
    if (plant402_init(n, &p->sim, &cfg, p->opt.lockstep, p->node.period, p->opt.verbose, p->opt.sync_timeout_ms * 1e-3,
                      p->opt.heartbeat_floor_ms) ||
        plant402_open(n))
        return 1;
    for (int b = 0; b < cfg.bus_count; ++b)
        fprintf(stderr, "irb140-plant: CANopen bus %s %s: %d drives\n", cfg.bus[b].name, irb140_can_spec(n->bus[b]),
                cfg.bus[b].node_count);
    fprintf(stderr, "irb140-plant: %s, %.0f Hz, profile %s, drives boot to PRE-OPERATIONAL\n",
            p->opt.lockstep ? "lockstep" : "real time", p->opt.rate, p->opt.profile);
    plant402_boot(n, ns_of(p->sim.t));
    const int rc = run(p, n, stop);
    if (!p->opt.lockstep) plant_clock_report(&p->clock);
    if (p->opt.verbose)
        fprintf(stderr, "irb140-plant: stopped after %llu periods, %llu SYNC, %llu frames dropped\n", p->periods,
                n->syncs, n->dropped);
    plant402_close(n);
    return rc;
}

int plant_loop402_export_eds(plant_loop *p, const char *path)
{
    irb140_bus_config cfg;
    if (load_bus_file(p, &cfg)) return 1;
    plant402 *n = &g_net;
    if (plant402_init(n, &p->sim, &cfg, 0, p->node.period, 0, 0.0, 0)) return 1;
    /* fixed dates: the committed models/irb140-drive.eds equals a fresh export */
    const irb140_co_eds_file_info info = {.file_name = "irb140-drive.eds",
                                          .description = "IRB 140 joint drive: CiA 402 servo drive (CSP, CSV, CST)",
                                          .created_by = "irb140-plant --export-eds", .date = "01-01-2027",
                                          .time = "12:00PM"};
    irb140_error err;
    if (irb140_co_eds_export(&n->drive[0].node.od, &info, path, &err)) {
        char msg[600];
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "irb140-plant: %s\n", msg);
        return 1;
    }
    return 0;
}
