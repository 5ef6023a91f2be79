/*
 * irb140-fake-controller: a scripted executive for the plant's integration tests. It starts
 * irb140-plant on a user-space bus, sends SYNC + commands, and checks the answers:
 *   lockstep (ideal profile): six feedback frames per SYNC with its counter; the CiA 402
 *     enable sequence; gravity compensation holds the arm; SYNC stopped -> six EMCY "SYNC
 *     lost", drives in FAULT with brakes holding; fault reset; clean stop on SIGTERM.
 *   realtime (realistic profile): the same at 1 kHz on the plant's own clock; the arm falls
 *     under gravity against friction; the watchdog fires; simulated time follows wall time.
 * Exit status 0 when every check passes; messages name the failed check.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "irb140/irb140.h"
#include "irb140/can/can.h"
#include "irb140/drive/drive.h"
#include "irb140/drive/drive_protocol.h"
#include "cli.h"

#define N 6
#define CHECK(cond, ...) do { if (!(cond)) { fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
    fprintf(stderr, __VA_ARGS__); fputc('\n', stderr); cleanup(); exit(1); } } while (0)

static pid_t g_plant = -1;
static irb140_can_bus *g_bus;
static irb140_drive_profile g_prof;
static irb140_model g_model;
static uint8_t g_counter;
static long g_syncs;
static int g_emcy[N + 1];
static uint16_t g_emcy_code[N + 1];

static void cleanup(void)
{
    if (g_plant > 0) { kill(g_plant, SIGKILL); waitpid(g_plant, NULL, 0); g_plant = -1; }
}

typedef struct fbset {
    irb140_drive_feedback fb[N + 1];
    int seen[N + 1]; /* feedback frames of this SYNC per node */
    double q[N];
    int got;
} fbset;

static void note_emcy(const irb140_can_frame *f)
{
    int node;
    irb140_drive_emcy e;
    if (irb140_drive_decode_emcy(f, &node, &e, NULL) == 0) { ++g_emcy[node]; g_emcy_code[node] = e.code; }
}

/* SYNC, then collect the six feedback frames of this counter. Returns how many arrived. */
static int sync_cycle(fbset *s, double timeout)
{
    irb140_can_frame f;
    irb140_drive_encode_sync(++g_counter, &f);
    ++g_syncs;
    CHECK(irb140_can_send(g_bus, &f) == 0, "send SYNC");
    memset(s, 0, sizeof *s);
    const double end = cli_monotonic_s() + timeout;
    while (s->got < N && cli_monotonic_s() < end) {
        int rc = irb140_can_receive(g_bus, &f, 2000);
        if (rc == IRB140_E_TIMEOUT) continue;
        CHECK(rc == 0, "receive: %s", irb140_strerror(rc));
        int node;
        irb140_drive_feedback fb;
        if (irb140_drive_decode_feedback(&f, &node, &fb, NULL) == 0) {
            if (fb.sync_counter != g_counter) continue; /* a late answer to an earlier SYNC */
            /* exactly one answer per drive and SYNC: a second one, or one from a node that is
             * not a drive, would be counted as another drive's */
            CHECK(node >= 1 && node <= N, "feedback from node %d, not a drive 1..%d", node, N);
            CHECK(!s->seen[node], "a second feedback frame from node %d for SYNC counter %u", node,
                  (unsigned)g_counter);
            s->seen[node] = 1;
            s->fb[node] = fb;
            s->q[node - 1] = irb140_drive_position_of_encoder(&g_prof.joint[node - 1], fb.position);
            ++s->got;
        } else {
            note_emcy(&f);
        }
    }
    return s->got;
}

static void send_commands(uint16_t cw, const double *current)
{
    for (int i = 0; i < N; ++i) {
        irb140_drive_command c = {cw, current ? current[i] : 0.0, g_counter};
        irb140_can_frame f;
        const char *why;
        CHECK(irb140_drive_encode_command(i + 1, &c, &f, &why) == 0, "encode command: %s", why);
        CHECK(irb140_can_send(g_bus, &f) == 0, "send command");
    }
}

static void all_in_state(const fbset *s, irb140_drive_state st, const char *when)
{
    for (int i = 1; i <= N; ++i)
        CHECK(irb140_drive_state_of_statusword(s->fb[i].statusword) == st,
              "%s: drive %d is '%s' (status 0x%04x), expected '%s'", when, i,
              irb140_drive_state_name(irb140_drive_state_of_statusword(s->fb[i].statusword)),
              s->fb[i].statusword, irb140_drive_state_name(st));
}

/* Extra arguments for the plant (--plant-arg, repeatable). */
#define MAX_PLANT_ARGS 16
static const char *g_plant_args[MAX_PLANT_ARGS];
static int g_n_plant_args;

static void start_plant(const char *plant, const char *bus, const char *model, const char *drives,
                        const char *profile, const char *truth, int lockstep)
{
    g_plant = fork();
    CHECK(g_plant >= 0, "fork: %s", strerror(errno));
    if (g_plant == 0) {
        const char *args[24 + MAX_PLANT_ARGS] = {
            plant, "--private-protocol", "--bus", bus, "--model", model, "--drives", drives, "--profile", profile,
            "--truth", truth, "--watchdog", "20", "--q0", "0,-10,20,0,30,0", "--seed", "7",
            lockstep ? "--lockstep" : "--rate", lockstep ? "-v" : "1000"};
        int n = 20;
        for (int i = 0; i < g_n_plant_args; ++i) args[n++] = g_plant_args[i];
        args[n] = NULL;
        execv(plant, (char *const *)args);
        perror("execl irb140-plant");
        _exit(127);
    }
    /* the plant's boot-up heartbeats tell us it is listening */
    const double end = cli_monotonic_s() + 10.0;
    int seen = 0;
    irb140_can_frame f;
    while (!seen && cli_monotonic_s() < end) {
        if (irb140_can_receive(g_bus, &f, 10000) == 0 && irb140_drive_node_of(f.id, IRB140_COB_HEARTBEAT)) seen = 1;
    }
    CHECK(seen, "no heartbeat from the plant within 10 s");
}

static void stop_plant(void)
{
    CHECK(kill(g_plant, SIGTERM) == 0, "kill");
    int status;
    CHECK(waitpid(g_plant, &status, 0) == g_plant, "waitpid");
    g_plant = -1;
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "plant did not stop cleanly (status 0x%x)", status);
}

static long count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    CHECK(f, "truth file %s: %s", path, strerror(errno));
    long n = 0;
    int c, data = 0;
    char first = 0;
    while ((c = fgetc(f)) != EOF) {
        if (!first) first = (char)c;
        if (c == '\n') { n += data; data = 0; first = 0; }
        else if (first != '#') data = 1;
    }
    fclose(f);
    return n;
}

static void gravity_currents(const double *q, double *cur);

/* CiA 402 enable sequence; the last command already carries gravity compensation. */
static void enable(fbset *s)
{
    double cur[N];
    const uint16_t seq[] = {IRB140_CW_CMD_SHUTDOWN, IRB140_CW_CMD_SWITCH_ON, IRB140_CW_CMD_ENABLE_OPERATION};
    const irb140_drive_state after[] = {IRB140_DS_READY_TO_SWITCH_ON, IRB140_DS_SWITCHED_ON,
                                        IRB140_DS_OPERATION_ENABLED};
    CHECK(sync_cycle(s, 1.0) == N, "first SYNC: %d feedback frames", s->got);
    all_in_state(s, IRB140_DS_SWITCH_ON_DISABLED, "at start");
    for (int k = 0; k < 3; ++k) {
        gravity_currents(s->q, cur);
        send_commands(seq[k], k == 2 ? cur : NULL);
        usleep(2000);
        CHECK(sync_cycle(s, 1.0) == N, "enable step %d: %d feedback frames", k, s->got);
        all_in_state(s, after[k], "enable sequence");
    }
    for (int i = 1; i <= N; ++i) CHECK(!(s->fb[i].statusword & IRB140_SW_BRAKE), "brake %d still engaged", i);
}

static void gravity_currents(const double *q, double *cur)
{
    irb140_data d;
    double g[N];
    irb140_gravity(&g_model, &d, q, g);
    for (int i = 0; i < N; ++i) cur[i] = irb140_drive_current_of_torque(&g_prof.joint[i], g[i]);
}

static void expect_watchdog(double within)
{
    memset(g_emcy, 0, sizeof g_emcy);
    const double end = cli_monotonic_s() + within;
    irb140_can_frame f;
    int nodes = 0;
    while (nodes < N && cli_monotonic_s() < end) {
        if (irb140_can_receive(g_bus, &f, 5000) == 0) note_emcy(&f);
        nodes = 0;
        for (int i = 1; i <= N; ++i) nodes += g_emcy[i] > 0 && g_emcy_code[i] == IRB140_EMCY_SYNC_LOST;
    }
    CHECK(nodes == N, "EMCY SYNC lost from %d of 6 drives within %.1f s", nodes, within);
}

static void faulted_and_braked(fbset *s)
{
    double q0[N];
    CHECK(sync_cycle(s, 1.0) == N, "after watchdog: %d feedback frames", s->got);
    all_in_state(s, IRB140_DS_FAULT, "after watchdog");
    memcpy(q0, s->q, sizeof q0);
    for (int i = 1; i <= N; ++i) {
        CHECK(s->fb[i].statusword & IRB140_SW_BRAKE, "drive %d: brake not engaged in fault", i);
        CHECK(s->fb[i].statusword & IRB140_SW_SYNC_LOST, "drive %d: SYNC-lost bit not set", i);
    }
    const double push[N] = {1, 1, 1, 0.2, 0.2, 0.1};
    for (int k = 0; k < 50; ++k) {
        send_commands(IRB140_CW_CMD_ENABLE_OPERATION, push); /* illegal in FAULT: ignored */
        usleep(1000);
        CHECK(sync_cycle(s, 1.0) == N, "in fault: %d feedback frames", s->got);
    }
    for (int i = 0; i < N; ++i)
        CHECK(fabs(s->q[i] - q0[i]) < 2e-3, "joint %d moved %.3g rad while braked", i + 1, s->q[i] - q0[i]);
    all_in_state(s, IRB140_DS_FAULT, "commands in fault");
    send_commands(IRB140_CW_CMD_DISABLE_VOLTAGE, NULL);
    usleep(2000);
    sync_cycle(s, 1.0);
    send_commands(IRB140_CW_CMD_FAULT_RESET, NULL);
    usleep(2000);
    CHECK(sync_cycle(s, 1.0) == N, "after fault reset");
    all_in_state(s, IRB140_DS_SWITCH_ON_DISABLED, "after fault reset");
}

static void scenario_lockstep(void)
{
    fbset s;
    enable(&s);
    double q0[N], cur[N];
    memcpy(q0, s.q, sizeof q0);
    CHECK(fabs(q0[1] + 10 * 3.14159265 / 180) < 1e-4, "initial q2 %.6f", q0[1]);
    for (int k = 0; k < 500; ++k) {
        gravity_currents(s.q, cur);
        send_commands(IRB140_CW_CMD_ENABLE_OPERATION, cur);
        CHECK(sync_cycle(&s, 1.0) == N, "cycle %d: %d feedback frames", k, s.got);
    }
    for (int i = 0; i < N; ++i)
        CHECK(fabs(s.q[i] - q0[i]) < 2e-3, "gravity compensation: joint %d drifted %.3g rad", i + 1, s.q[i] - q0[i]);
    /* lockstep: no SYNC, no motion; then the watchdog (20 periods of 1 ms) */
    expect_watchdog(2.0);
    faulted_and_braked(&s);
}

static void scenario_realtime(void)
{
    fbset s;
    enable(&s);
    double q0[N];
    memcpy(q0, s.q, sizeof q0);
    int complete = 0;
    const int cycles = 300;
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    const double t0 = cli_monotonic_s();
    for (int k = 0; k < cycles; ++k) {
        next.tv_nsec += 1000000;
        if (next.tv_nsec >= 1000000000) { next.tv_nsec -= 1000000000; ++next.tv_sec; }
        complete += sync_cycle(&s, 0.0008) == N;
        send_commands(IRB140_CW_CMD_ENABLE_OPERATION, NULL);
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
    }
    const double wall = cli_monotonic_s() - t0;
    CHECK(complete >= cycles * 9 / 10, "only %d of %d SYNC answered completely in time", complete, cycles);
    CHECK(sync_cycle(&s, 1.0) == N, "final feedback");
    /* zero current: joint 3 falls under gravity against friction and rotor inertia */
    CHECK(fabs(s.q[2] - q0[2]) > 0.05, "joint 3 did not fall (moved %.3g rad)", s.q[2] - q0[2]);
    expect_watchdog(2.0);
    faulted_and_braked(&s);
    fprintf(stderr, "realtime: %d cycles in %.3f s wall\n", cycles, wall);
}

int main(int argc, char **argv)
{
    static const struct option longs[] = {
        {"scenario", required_argument, 0, 'c'}, {"plant", required_argument, 0, 'p'},
        {"bus", required_argument, 0, 'b'},      {"model", required_argument, 0, 'm'},
        {"drives", required_argument, 0, 'd'},   {"truth", required_argument, 0, 't'},
        {"plant-arg", required_argument, 0, 'a'}, {0, 0, 0, 0}};
    const char *scenario = "lockstep", *plant = NULL, *bus = IRB140_CAN_UDP_DEFAULT, *model = NULL,
               *drives = NULL, *truth = "truth.txt";
    int c;
    while ((c = getopt_long(argc, argv, "c:p:b:m:d:t:a:", longs, NULL)) != -1) {
        switch (c) {
        case 'c': scenario = optarg; break;
        case 'p': plant = optarg; break;
        case 'b': bus = optarg; break;
        case 'm': model = optarg; break;
        case 'd': drives = optarg; break;
        case 't': truth = optarg; break;
        case 'a':
            if (g_n_plant_args == MAX_PLANT_ARGS) { fprintf(stderr, "too many --plant-arg\n"); return 2; }
            g_plant_args[g_n_plant_args++] = optarg;
            break;
        default: return 2;
        }
    }
    if (!plant || !model || !drives) { fprintf(stderr, "usage: --plant EXE --model FILE --drives FILE\n"); return 2; }
    const int lockstep = !strcmp(scenario, "lockstep");
    const char *profile = lockstep ? "ideal" : "realistic";
    CHECK(cli_load_model("irb140-fake-controller", model, &g_model) == 0, "model %s", model);
    CHECK(cli_load_drive_profile("irb140-fake-controller", drives, profile, &g_prof) == 0, "drives %s", drives);
    irb140_can_options o = {.fd_frames = 1};
    int rc = irb140_can_open(&g_bus, bus, &o);
    if (rc == IRB140_E_SYSTEM) { perror("irb140-fake-controller: open bus"); return 1; }
    CHECK(rc == 0, "open bus %s: %s", bus, irb140_strerror(rc));
    irb140_can_filter f[3];
    CHECK(irb140_can_set_filters(g_bus, f, irb140_drive_filters_executive(f)) == 0, "filters");
    start_plant(plant, bus, model, drives, profile, truth, lockstep);
    const double t0 = cli_monotonic_s();
    if (lockstep) scenario_lockstep(); else scenario_realtime();
    const double wall = cli_monotonic_s() - t0;
    stop_plant();
    const long rows = count_lines(truth);
    if (lockstep) {
        CHECK(rows == g_syncs, "lockstep: %ld truth rows for %ld SYNC", rows, g_syncs);
    } else {
        CHECK(rows > 0.8 * wall * 1000 && rows < 1.2 * wall * 1000 + 50,
              "realtime: %ld periods simulated in %.3f s wall", rows, wall);
    }
    irb140_can_close(g_bus);
    fprintf(stderr, "%s: all checks passed (%ld SYNC, %ld truth rows)\n", scenario, g_syncs, rows);
    return 0;
}
