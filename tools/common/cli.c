/* Shared pieces of the command-line programs (cli.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "cli.h"

int cli_load_model(const char *program, const char *path, irb140_model *model)
{
    if (!path) {
        irb140_model_reference(model);
        return 0;
    }
    irb140_error err;
    int rc = irb140_model_load(path, model, &err);
    if (rc) {
        char msg[800];
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "%s: cannot load model '%s': %s\n", program, path, msg);
    }
    return rc;
}

int cli_time_optimal(const char *program, const irb140_model *model, irb140_trajectory *traj)
{
    if (traj->pending == 0) return 0;
    const int grid = 400;
    const size_t len = irb140_timing_workspace_doubles(grid, traj->pending);
    irb140_timing_workspace ws;
    irb140_data d;
    irb140_error err;
    memset(&err, 0, sizeof err);
    irb140_data_init(&d);
    double *mem = malloc(len * sizeof *mem); /* kept: the trajectory points into it */
    int rc = mem ? irb140_timing_workspace_init(&ws, mem, len, grid, traj->pending) : IRB140_E_NOMEM;
    if (!rc) rc = irb140_timing_apply(model, &d, traj, 0, &ws, 0, &err);
    if (rc) {
        char msg[800];
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "%s: time-optimal move refused: %s\n", program, msg[0] ? msg : irb140_strerror(rc));
        free(mem);
    }
    return rc;
}

int cli_load_drive_profile(const char *program, const char *path, const char *name,
                           irb140_drive_profile *profile)
{
    irb140_error err;
    int rc = irb140_drive_profile_load(path, name, profile, &err);
    if (rc) {
        char msg[800];
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "%s: cannot load drive profile '%s' of '%s': %s\n", program,
                name ? name : "(default)", path ? path : "(none)", msg);
    }
    return rc;
}

int cli_add_payload(const char *program, const char *path, irb140_model *model)
{
    irb140_error err;
    irb140_inertial p;
    int rc = irb140_payload_load(path, &p, &err);
    if (rc == 0) {
        model->payload = p;
        rc = irb140_model_finalize(model, &err);
    }
    if (rc) {
        char msg[800];
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "%s: cannot add payload '%s': %s\n", program, path, msg);
    }
    return rc;
}

static int64_t clock_us(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts); /* cannot fail for these two clocks */
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

double cli_monotonic_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int64_t cli_monotonic_us(void) { return clock_us(CLOCK_MONOTONIC); }
int64_t cli_realtime_us(void) { return clock_us(CLOCK_REALTIME); }

static volatile sig_atomic_t *stop_flag;

static void on_stop_signal(int sig)
{
    (void)sig;
    if (stop_flag) *stop_flag = 1;
}

int cli_stop_on_signals(const char *program, volatile sig_atomic_t *flag, int restart)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sa.sa_flags = restart ? SA_RESTART : 0;
    sigemptyset(&sa.sa_mask);
    stop_flag = flag;
    if (sigaction(SIGINT, &sa, NULL) || sigaction(SIGTERM, &sa, NULL)) {
        fprintf(stderr, "%s: sigaction: %s\n", program, strerror(errno));
        return -1;
    }
    return 0;
}
