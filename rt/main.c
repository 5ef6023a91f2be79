/*
 * irb140-rt: the fixed-rate control executive (docs/executive.md).
 * Reads the six drives over CAN each cycle, runs CTC, PID or PD+G on the program's
 * reference, writes the torque commands back; telemetry and commands over LCM.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "irb140/irb140.h"
#include "irb140/trajectory/program.h"
#include "irb140/drive/drive.h"
#include "irb140/drive/busload.h"
#include "cli.h"
#include "lcm_bridge.h"
#include "canopen_setup.h"
#include "rt_options.h"
#include "rt_setup.h"
#include "rt_summary.h"

#define RECORDS 4096
#define COMMANDS 64

static volatile sig_atomic_t g_stop;

/* Everything the run needs, loaded and checked before the loop starts. */
typedef struct setup {
    irb140_model model;
    irb140_drive_profile drives;
    irb140_program program;
    irb140_trajectory traj;
    irb140_controller_config cfg[4];
} setup;

static void print_error(const char *what, const irb140_error *err)
{
    char msg[800];
    irb140_error_format(err, msg, sizeof msg);
    fprintf(stderr, "irb140-rt: %s: %s\n", what, msg);
}

static int load_drives(const rt_options *o, setup *s)
{
    if (o->drives)
        return cli_load_drive_profile("irb140-rt", o->drives, o->profile ? o->profile : "ideal", &s->drives) ? -1 : 0;
    if (o->profile && strcmp(o->profile, "ideal")) {
        fprintf(stderr, "irb140-rt: --profile %s needs --drives FILE\n", o->profile);
        return -1;
    }
    irb140_drive_profile_ideal(s->model.dof, &s->drives);
    return 0;
}

static int load_setup(const rt_options *o, setup *s)
{
    irb140_error err;
    memset(&err, 0, sizeof err);
    if (cli_load_model("irb140-rt", o->model, &s->model) ||
        (o->payload && cli_add_payload("irb140-rt", o->payload, &s->model)) || load_drives(o, s))
        return -1;
    if (o->program) {
        if (irb140_program_load(o->program, &s->program, &err)) {
            print_error("program", &err);
            return -1;
        }
    } else {
        irb140_program_thesis(&s->program, o->waits);
    }
    irb140_trajectory_violation viol;
    if (irb140_trajectory_build(&s->model, &s->program, NULL, &s->traj, &viol, &err)) {
        print_error("program check", &err);
        return -1;
    }
    /* `speed: max` moves: timed now (setup), or the program is refused before it starts */
    if (cli_time_optimal("irb140-rt", &s->model, &s->traj)) return -1;
    irb140_controller_config_ctc(&s->cfg[IRB140_CTRL_CTC], &s->model, o->omega);
    irb140_controller_config_pid_thesis(&s->cfg[IRB140_CTRL_PID], &s->model);
    irb140_controller_config_pdg(&s->cfg[IRB140_CTRL_PDG], &s->model, NULL, NULL);
    return 0;
}

typedef struct loop_thread {
    rt_loop *loop;
    rt_options *opt;
    int rc;
    volatile int done;
    volatile int setup_done; /* the loop thread's real-time setup is over */
    volatile int go;         /* the owner has dropped root (if asked): start cycling */
} loop_thread;

/* Provided by rt/alloc_count.c in irb140-rt-alloccheck only. */
void rt_alloc_count_arm(void) __attribute__((weak));
long rt_alloc_count_get(void) __attribute__((weak));

static void *loop_main(void *arg)
{
    loop_thread *t = arg;
    rt_setup_request req = {t->opt->priority, t->opt->cpu, t->opt->user ? 2 : 1, 256 * 1024, t->opt->cpu_latency};
    rt_setup_result res;
    rt_setup_apply(&req, &res);
    rt_setup_report(&req, &res, stderr);
    __atomic_store_n(&t->setup_done, 1, __ATOMIC_RELEASE);
    while (!__atomic_load_n(&t->go, __ATOMIC_ACQUIRE)) usleep(1000);
    if (rt_alloc_count_arm) rt_alloc_count_arm(); /* from here on the loop must not allocate */
    t->rc = rt_loop_run(t->loop);
    __atomic_store_n(&t->done, 1, __ATOMIC_RELEASE);
    return NULL;
}

/* Open the bus; the rate must fit the configured bit rates (worst case, stuffing included). */
static int open_bus(const rt_options *o, const setup *s, rt_drive_bus *bus)
{
    static rt_co_master master;
    if (!o->private_protocol) return rt_co_setup(o, s->model.dof, &master, bus);
    int rc = rt_drive_bus_open(bus, o->bus, &s->drives, o->lockstep, o->rate);
    if (rc) {
        fprintf(stderr, "irb140-rt: irb140_can_open(%s): %s%s%s\n", o->bus ? o->bus : "auto", irb140_strerror(rc),
                rc == IRB140_E_SYSTEM ? ": " : "", rc == IRB140_E_SYSTEM ? strerror(errno) : "");
        return -1;
    }
    const irb140_can_timing timing = {o->nominal_bitrate, o->data_bitrate};
    if (irb140_busload_check(&timing, s->model.dof, o->rate, 0.9) == 0) return 0;
    irb140_busload bl;
    irb140_busload_cycle(&timing, IRB140_LAYOUT_PROTOCOL, s->model.dof, o->rate, 0.1, 0.9, &bl);
    const int virtual_bus = irb140_can_backend_of(bus->bus) == IRB140_CAN_BACKEND_UDP;
    fprintf(stderr, "irb140-rt: %s: --rate %g Hz does not fit CAN FD %g/%g Mbit/s: a cycle takes %.0f us (%.0f%%), "
                    "at most %.0f Hz at 90%% load\n", o->ignore_busload && virtual_bus ? "warning" : "error",
            o->rate, o->nominal_bitrate / 1e6, o->data_bitrate / 1e6, bl.cycle_time * 1e6, bl.utilisation * 100,
            bl.max_rate);
    if (o->ignore_busload && virtual_bus) return 0;
    if (o->ignore_busload) fprintf(stderr, "irb140-rt: --ignore-busload applies to the user-space bus only\n");
    rt_drive_bus_close(bus);
    return -1;
}

static void print_banner(const rt_options *o, const setup *s, const rt_drive_bus *bus)
{
    char law[80];
    snprintf(law, sizeof law, "%s", o->controller == IRB140_CTRL_CTC ? "CTC" : o->controller == IRB140_CTRL_PID ? "PID" : "PD+G");
    if (o->feedforward || (bus->canopen && bus->canopen->mode == IRB140_BUS_CSP && !o->controller_given))
        snprintf(law, sizeof law, "drive loops + model feed-forward (%s)", o->feedforward ? o->feedforward : "all");
    if (bus->canopen) {
        printf("irb140-rt: bus file %s (%d buses), CiA 402 %s, %s at %g Hz%s, program \"%s\" (%d segments, %.1f s)\n",
               o->bus_file ? o->bus_file : "(built in)", bus->canopen->cfg.bus_count, irb140_bus_mode_name(bus->canopen->mode), law, o->rate,
               o->lockstep ? " lockstep" : "", s->program.name, s->traj.count, s->traj.duration);
        fflush(stdout);
        return;
    }
    printf("irb140-rt: bus %s (%s), %s at %g Hz%s, program \"%s\" (%d segments, %.1f s)\n", irb140_can_spec(bus->bus),
           irb140_can_backend_name(bus->bus), law, o->rate, o->lockstep ? " lockstep" : "", s->program.name,
           s->traj.count, s->traj.duration);
    fflush(stdout);
}

/* The executive, its rings to the LCM thread and the loop's settings. */
typedef struct run {
    rt_executive ex;
    rt_loop loop;
    rt_spsc_ring records, commands, replies;
    rt_exec_record record_storage[RECORDS];
    rt_exec_command command_storage[COMMANDS];
    rt_exec_reply reply_storage[COMMANDS];
} run;

/* CSP and CSV: the drives close the loops. In CSP, unless a law is asked for, the torque offset
   is the model's feed-forward, led by each drive's current-loop lag (the drive file's T_c). CSV
   keeps the law's torque unless --feedforward asks (no position loop would be left: the drives'
   velocity loop alone lets the position drift, docs/results.md). */
static int feedforward_params(const rt_options *o, const setup *s, const rt_drive_bus *bus, rt_exec_params *p)
{
    const int own_loops = bus->canopen && bus->canopen->mode != IRB140_BUS_CST;
    if (o->feedforward && !own_loops) {
        fprintf(stderr, "irb140-rt: --feedforward needs --mode CSP or CSV (in CST the law's torque is the command)\n");
        return -1;
    }
    irb140_feedforward_config_default(&p->ff, &s->model);
    if (o->feedforward) irb140_feedforward_terms_parse(o->feedforward, &p->ff.terms); /* checked with the options */
    for (int i = 0; i < s->model.dof; ++i) p->ff.lag[i] = s->drives.joint[i].current_time_constant;
    p->feedforward = o->feedforward || (own_loops && bus->canopen->mode == IRB140_BUS_CSP && !o->controller_given);
    return 0;
}

static int make_executive(const rt_options *o, setup *s, rt_drive_bus *bus, run *r)
{
    rt_spsc_ring_init(&r->records, r->record_storage, sizeof(rt_exec_record), RECORDS);
    rt_spsc_ring_init(&r->commands, r->command_storage, sizeof(rt_exec_command), COMMANDS);
    rt_spsc_ring_init(&r->replies, r->reply_storage, sizeof(rt_exec_reply), COMMANDS);
    rt_exec_params p;
    rt_exec_params_default(&p);
    p.rate_hz = o->rate;
    p.lockstep = o->lockstep;
    if (!o->private_protocol) p.lockstep_timeout_us = (long)o->lockstep_guard_ms * 1000;
    p.telemetry_every = o->telemetry_every;
    if (o->missing_limit > 0) p.missing_limit = o->missing_limit;
    if (feedforward_params(o, s, bus, &p)) return -1;
    if (rt_exec_init(&r->ex, &s->model, &s->traj, s->cfg, o->controller, &p, bus, &r->commands, &r->replies, &r->records)) {
        fprintf(stderr, "irb140-rt: executive setup failed\n");
        return -1;
    }
    r->loop.ex = &r->ex;
    r->loop.duration_s = o->duration;
    r->loop.auto_activate = o->activate;
    r->loop.auto_start = o->start;
    r->loop.exit_when_done = o->exit_when_done;
    r->loop.window_s = 1.0 / o->stats_hz;
    r->loop.wake_early_ns = (int64_t)(o->wake_early_us * 1e3);
    return 0;
}

/* Start the loop thread with SIGINT/SIGTERM blocked: it inherits the mask, so its cycle never
   sees EINTR; the main thread turns the signals into loop.stop. */
static int start_loop_thread(loop_thread *lt, pthread_t *thread)
{
    sigset_t stop_signals, previous;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, &previous);
    int rc = pthread_create(thread, NULL, loop_main, lt);
    pthread_sigmask(SIG_SETMASK, &previous, NULL);
    if (rc != 0) {
        fprintf(stderr, "irb140-rt: pthread_create: %s\n", strerror(rc));
        return -1;
    }
    pthread_setname_np(*thread, "irb140-loop"); /* a name for ps/top/perf; failure is harmless */
    return 0;
}

/* root was needed for SCHED_FIFO, mlockall and affinity only: leave it once they are done. */
static int drop_root_after_setup(const char *user, loop_thread *lt)
{
    while (!__atomic_load_n(&lt->setup_done, __ATOMIC_ACQUIRE)) usleep(1000);
    if (rt_drop_root(user, stderr) != 0) return -1;
    printf("irb140-rt: dropped root: running as %s\n", user);
    fflush(stdout);
    return 0;
}

static const char *check_user(const char *user)
{
    if (user && geteuid() != 0) {
        fprintf(stderr, "irb140-rt: --user %s: not running as root, nothing to drop\n", user);
        return NULL;
    }
    if (!user && geteuid() == 0)
        fprintf(stderr, "irb140-rt: warning: running as root; --user NAME drops root after the real-time setup\n");
    return user;
}

/* Serve LCM until the loop ends; a line per second from the windows of the last second. */
static void serve_until_done(const rt_options *o, run *r, rt_bridge *bridge, loop_thread *lt)
{
    const int64_t windows_per_line = (int64_t)(o->stats_hz + 0.5) > 0 ? (int64_t)(o->stats_hz + 0.5) : 1;
    int64_t printed_seq = 0;
    static rt_loop_window second;
    while (!__atomic_load_n(&lt->done, __ATOMIC_ACQUIRE)) {
        if (g_stop) r->loop.stop = 1;
        rt_bridge_poll(bridge, 5);
        int64_t seq;
        const rt_loop_window *w = rt_loop_last_window(&r->loop, &seq);
        if (seq == printed_seq) continue;
        if (printed_seq == 0 || (seq - 1) % windows_per_line == 0) rt_loop_window_reset(&second);
        rt_loop_window_merge(&second, w);
        printed_seq = seq;
        if (!o->quiet && seq % windows_per_line == 0) rt_summary_print_second(stdout, &r->ex, &second);
    }
}

/* Tables, then the exit status: 0 done, 1 bus failure, 3 ended in FAULT. */
static int finish(run *r, const loop_thread *lt)
{
    rt_summary_print_moves(stdout, &r->ex);
    rt_summary_print_loop(stdout, &r->ex, &r->loop.total);
    if (rt_alloc_count_get) printf("loop thread allocator calls after start: %ld\n", rt_alloc_count_get());
    if (lt->rc) {
        fprintf(stderr, "irb140-rt: bus failure: %s\n", irb140_strerror(lt->rc));
        return 1;
    }
    if (r->loop.exit_status) {
        fprintf(stderr, "irb140-rt: ended in FAULT: %s\n", r->ex.lc.reason);
        return 3;
    }
    return 0;
}

/* This thread (LCM, statistics) and every thread started from now on keep off the loop's CPU;
   the loop thread inherits the mask and then pins itself. */
static void keep_off_loop_cpu(int cpu)
{
    const int off = rt_keep_off_cpu(cpu);
    if (off < 0)
        fprintf(stderr, "warning: sched_setaffinity(all CPUs but %d) refused: %s; the LCM thread may share the loop's CPU\n",
                cpu, strerror(errno));
    else if (off > 0)
        fprintf(stderr, "warning: CPU %d is the only CPU allowed: the LCM thread shares it with the loop\n", cpu);
}

int main(int argc, char **argv)
{
    static rt_options o;
    const int parsed = rt_options_parse(argc, argv, &o);
    if (parsed) return parsed > 0 ? 0 : 2;
    keep_off_loop_cpu(o.cpu);
    static setup s;
    static rt_drive_bus bus;
    static run r;
    if (load_setup(&o, &s) || open_bus(&o, &s, &bus)) return 1;
    print_banner(&o, &s, &bus);
    if (make_executive(&o, &s, &bus, &r)) return 1;
    char err[256];
    rt_bridge_config bc = {o.lcm, o.log, &s.model, s.program.name, 10.0, 50.0, 20};
    rt_bridge *bridge = rt_bridge_create(&bc, &r.ex, &r.loop, &r.commands, &r.replies, &r.records, err, sizeof err);
    if (!bridge) {
        fprintf(stderr, "irb140-rt: %s\n", err);
        return 1;
    }
    if (o.log) printf("irb140-rt: LCM log %s\n", o.log);
    if (cli_stop_on_signals("irb140-rt", &g_stop, 0)) return 1;
    o.user = check_user(o.user);
    loop_thread lt = {&r.loop, &o, 0, 0, 0, 0};
    pthread_t thread;
    if (start_loop_thread(&lt, &thread)) return 1;
    if (o.user && drop_root_after_setup(o.user, &lt)) {
        r.loop.stop = 1;
        __atomic_store_n(&lt.go, 1, __ATOMIC_RELEASE);
        pthread_join(thread, NULL);
        rt_bridge_destroy(bridge);
        rt_drive_bus_close(&bus);
        return 1;
    }
    __atomic_store_n(&lt.go, 1, __ATOMIC_RELEASE);
    serve_until_done(&o, &r, bridge, &lt);
    pthread_join(thread, NULL);
    rt_bridge_finish(bridge);
    rt_bridge_destroy(bridge);
    const int status = finish(&r, &lt);
    rt_drive_bus_close(&bus);
    return status;
}
