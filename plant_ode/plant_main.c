/*
 * irb140-plant: the simulated arm and its six drives on a CAN bus (docs/plant.md).
 *
 * Lockstep (--lockstep): each SYNC advances the plant by exactly one control period with
 * the commands latched so far, then the six drives answer with feedback and the plant sends
 * TIME (CiA 301) with the simulated time, which ends the cycle's answer: deterministic and
 * as fast as the executive goes. Real time (default): wall time drives the physics, one period
 * per period of CLOCK_MONOTONIC, with the periods' boundaries locked to the SYNC stream
 * (sync_clock.h). A free-running clock instead would answer with a state up to one period
 * old, at a phase set by chance at start (q̇·T ≈ 1 mm of TCP error at 1 m/s).
 * Watchdog: once SYNC has been seen, --watchdog periods without SYNC fault every drive
 * (EMCY 0x8130), which engages the brakes (drive_node.h).
 *
 * --bus-file: the drives are CiA 301/402 slaves on the file's CANopen buses instead
 * (plant_loop402.c, drive_node402.c, plant_axis.c); --export-eds writes their EDS.
 * Units: options (plant_options.c), the drives' protocol (drive_node.c), the clock
 * (sync_clock.c), truth on LCM (truth_lcm.c), the loop (plant_loop.c), --bench (plant_bench.c).
 */
#include <signal.h>
#include "cli.h"
#include "plant_bench.h"
#include "plant_loop.h"
#include "plant_loop402.h"

static volatile sig_atomic_t g_stop = 0;

int main(int argc, char **argv)
{
    static plant_loop p;
    int rc = plant_options_parse(argc, argv, &p.opt);
    if (rc) return rc;
    if (cli_stop_on_signals("irb140-plant", &g_stop, 0)) return 1;
    plant_ode_init();
    rc = plant_loop_setup(&p);
    if (!rc && p.opt.export_eds) rc = plant_loop402_export_eds(&p, p.opt.export_eds);
    else if (!rc && !p.opt.private_protocol && p.opt.bench > 0) rc = plant_bench402_run(&p);
    else if (!rc && !p.opt.private_protocol) rc = plant_loop402_run(&p, &g_stop);
    else if (!rc) rc = p.opt.bench > 0 ? plant_bench_run(&p) : plant_loop_run_bus(&p, &g_stop);
    if (plant_loop_close(&p)) rc = 1;
    plant_ode_close();
    return rc;
}
