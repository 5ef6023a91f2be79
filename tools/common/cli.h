/*
 * What every command-line program of the project does the same way: load a model or a drive
 * profile and say why not, read the clocks, stop on SIGINT/SIGTERM. Programs only, never the
 * library: these print to stderr.
 */
#ifndef IRB140_CLI_H
#define IRB140_CLI_H

#include <signal.h>
#include <stdint.h>
#include "irb140/model/model.h"
#include "irb140/drive/drive.h"
#include "irb140/timing/timing.h"

/*
 * Load the model file at path (NULL: the built-in reference model). On failure prints
 * "program: cannot load model 'path': <reason>" and returns the library's error code.
 */
int cli_load_model(const char *program, const char *path, irb140_model *model);

/*
 * Time the `speed: max` / percentage moves of a built trajectory (timing.h, grid 400 per move)
 * for `model`, when it has any: the workspace is allocated here, during setup, and kept for
 * the process's life (the trajectory samples its tables). On a refusal prints
 * "program: time-optimal move refused: <move, joint, instant, limit>" and returns the code.
 */
int cli_time_optimal(const char *program, const irb140_model *model, irb140_trajectory *traj);

/* Load profile `name` of the drive file at path, printing like cli_load_model on failure. */
int cli_load_drive_profile(const char *program, const char *path, const char *name,
                           irb140_drive_profile *profile);

/*
 * Put the payload file at path (docs/model-file.md) on the model's flange, replacing its
 * payload, and finalize the model. Prints like cli_load_model on failure.
 */
int cli_add_payload(const char *program, const char *path, irb140_model *model);

/* CLOCK_MONOTONIC in seconds, and in microseconds. */
double cli_monotonic_s(void);
int64_t cli_monotonic_us(void);
/* CLOCK_REALTIME in microseconds since the epoch (LCM's utime). */
int64_t cli_realtime_us(void);

/*
 * Set *flag to 1 on SIGINT and SIGTERM. restart: SA_RESTART (a write in progress finishes).
 * Returns 0, or -1 after printing "program: sigaction: <reason>".
 */
int cli_stop_on_signals(const char *program, volatile sig_atomic_t *flag, int restart);

#endif
