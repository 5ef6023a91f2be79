/*
 * irb140-plant's command line (usage: irb140-plant --help, docs/plant.md).
 */
#ifndef IRB140_PLANT_OPTIONS_H
#define IRB140_PLANT_OPTIONS_H

#include "irb140/irb140.h"

typedef struct plant_options {
    const char *bus, *model, *drives, *profile, *truth, *integrator, *lcm_url;
    const char *bus_file;   /* CANopen network (irb140-bus/1) of the CiA 402 drives; NULL: built in */
    int private_protocol;
    const char *payload;    /* --payload: a payload file on the flange (docs/model-file.md) */   /* --private-protocol: the former drive protocol instead of CANopen */
    const char *export_eds; /* write the CiA 402 drive's EDS here and exit */
    double sync_timeout_ms; /* CiA 402 drives: no SYNC this long is EMCY 0x8100; 0: 1.5 periods */
    int heartbeat_floor_ms; /* CiA 402 drives, lockstep: least wall-clock master-heartbeat time */
    int truth_every;     /* LCM truth every N-th period */
    double rate;         /* Hz, control rate */
    double inner_step;   /* s, ODE step; 0: chosen by integrator and profile (plant_loop_setup) */
    double duration;     /* s of simulated time; 0: until signalled */
    double bench;        /* s of simulated time for --bench; 0: run on the bus */
    int lockstep, watchdog, verbose, have_q0;
    unsigned long long seed;
    double q0[IRB140_MAX_DOF]; /* rad */
} plant_options;

/* Parse argv into *o (defaults first). Returns 0, or 2 after printing why (usage error).
   --help prints the usage on stdout and exits 0. */
int plant_options_parse(int argc, char **argv, plant_options *o);

#endif
