/*
 * irb140-cmd: send one command to the executive over LCM and print its reply.
 * Exit status: 0 accepted, 1 rejected, 2 usage, 3 no reply in time.
 */
#define _GNU_SOURCE
#include <getopt.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <time.h>
#include <unistd.h>
#include "cli.h"
#include "irb140_msg_command_t.h"
#include "irb140_msg_command_reply_t.h"
#include "irb140_msg_exec_status_t.h"

static const char usage_text[] =
    "Usage: irb140-cmd [options] COMMAND [ARGS]\n"
    "\n"
    "Commands: activate, deactivate, start, move-to-start, quick-stop, reset, shutdown,\n"
    "          switch ctc|pid|pdg, omega W (CTC gains, all joints), status (print the executive's status),\n"
    "          move-joints D1,..,D6 (online jerk-limited move to these joint angles, degrees;\n"
    "          retargets a running one), stop (a program or move decelerates to rest)\n"
    "\n"
    "  -u, --lcm URL        LCM URL (default udpm://239.255.76.67:7667?ttl=0)\n"
    "  -t, --timeout S      seconds to wait for the reply (default 2)\n"
    "      --seq N          sequence number (default: the process id)\n"
    "      --raw HEX        publish these bytes on the command channel instead (for tests)\n"
    "      --wait-state S   after the reply, wait until the executive reports state S (e.g. ACTIVE)\n"
    "      --wait-drives    before sending, wait until the executive reports every drive's state\n"
    "  -h, --help\n"
    "\n"
    "Examples:\n"
    "  irb140-cmd activate && irb140-cmd start\n"
    "  irb140-cmd --wait-drives --wait-state ACTIVE activate   (right after starting irb140-rt)\n"
    "  irb140-cmd switch pid\n"
    "  irb140-cmd omega 50\n"
    "  irb140-cmd --wait-state INACTIVE reset\n";

typedef struct state {
    int32_t seq;
    int got_reply;
    int accepted;
    char reason[256];
    char state[32];
    int running;
    char fault[256];
    int drives_reporting, drives;
} state;

static void on_reply(const lcm_recv_buf_t *rbuf, const char *channel, const irb140_msg_command_reply_t *msg, void *user)
{
    (void)rbuf;
    (void)channel;
    state *s = user;
    if (msg->seq != s->seq && msg->seq != -1) return;
    s->got_reply = 1;
    s->accepted = msg->accepted;
    snprintf(s->reason, sizeof s->reason, "%s", msg->reason);
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, const irb140_msg_exec_status_t *msg, void *user)
{
    (void)rbuf;
    (void)channel;
    state *s = user;
    snprintf(s->state, sizeof s->state, "%s", msg->state_name);
    snprintf(s->fault, sizeof s->fault, "%s", msg->fault_reason);
    s->running = msg->running;
    s->drives_reporting = msg->drives_reporting;
    s->drives = msg->drives;
}

typedef struct cmd_options {
    const char *url, *raw, *wait_state;
    double timeout;
    int wait_drives;
} cmd_options;

static int run(lcm_t *lcm, state *s, const irb140_msg_command_t *cmd, int status_only, const cmd_options *o);

static double now_s(void) { return cli_monotonic_s(); }

static int parse_hex(const char *hex, unsigned char *out, int max)
{
    int n = 0;
    for (const char *p = hex; *p && n < max; p += 2) {
        unsigned v;
        if (!p[1] || sscanf(p, "%2x", &v) != 1) return -1;
        out[n++] = (unsigned char)v;
    }
    return n;
}

/* Returns -1 to go on, or the exit status (0 after --help, 2 on a bad option). */
static int parse_options(int argc, char **argv, cmd_options *o, state *s)
{
    enum { O_SEQ = 256, O_RAW, O_WAIT, O_WAIT_DRIVES };
    static const struct option longs[] = {{"lcm", required_argument, 0, 'u'}, {"timeout", required_argument, 0, 't'},
                                          {"seq", required_argument, 0, O_SEQ}, {"raw", required_argument, 0, O_RAW},
                                          {"wait-state", required_argument, 0, O_WAIT},
                                          {"wait-drives", no_argument, 0, O_WAIT_DRIVES}, {"help", no_argument, 0, 'h'},
                                          {0, 0, 0, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "+u:t:h", longs, NULL)) != -1) {
        switch (c) {
        case 'u': o->url = optarg; break;
        case 't': o->timeout = atof(optarg); break;
        case O_SEQ: s->seq = atoi(optarg); break;
        case O_RAW: o->raw = optarg; break;
        case O_WAIT: o->wait_state = optarg; break;
        case O_WAIT_DRIVES: o->wait_drives = 1; break;
        case 'h': fputs(usage_text, stdout); return 0;
        default: fputs(usage_text, stderr); return 2;
        }
    }
    return -1;
}

/* COMMAND [ARG] into *cmd; 0, or 2 (usage) after saying why. */
static int parse_command(const char *what, const char *arg, irb140_msg_command_t *cmd, int *status_only)
{
    static const struct { const char *name; int kind; } simple[] = {
        {"activate", IRB140_MSG_COMMAND_T_ACTIVATE}, {"deactivate", IRB140_MSG_COMMAND_T_DEACTIVATE},
        {"start", IRB140_MSG_COMMAND_T_START}, {"move-to-start", IRB140_MSG_COMMAND_T_MOVE_TO_START},
        {"quick-stop", IRB140_MSG_COMMAND_T_QUICK_STOP}, {"reset", IRB140_MSG_COMMAND_T_RESET},
        {"shutdown", IRB140_MSG_COMMAND_T_SHUTDOWN}, {"stop", IRB140_MSG_COMMAND_T_STOP}};
    for (size_t k = 0; k < sizeof simple / sizeof simple[0]; ++k)
        if (!strcmp(what, simple[k].name)) cmd->kind = (int8_t)simple[k].kind;
    if (!strcmp(what, "status")) {
        *status_only = 1;
    } else if (!strcmp(what, "switch") && arg) {
        cmd->kind = IRB140_MSG_COMMAND_T_SWITCH_CONTROLLER;
        cmd->controller = !strcmp(arg, "ctc") ? 1 : !strcmp(arg, "pid") ? 2 : !strcmp(arg, "pdg") ? 3 : 0;
        if (!cmd->controller) {
            fprintf(stderr, "irb140-cmd: switch: '%s' is not ctc, pid or pdg\n", arg);
            return 2;
        }
    } else if (!strcmp(what, "omega") && arg) {
        cmd->kind = IRB140_MSG_COMMAND_T_SET_GAINS;
        cmd->controller = IRB140_MSG_COMMAND_T_CTC;
        /* strtod accepts nan and inf: the executive, not this tool, is what must refuse them */
        double w = strtod(arg, NULL);
        for (int i = 0; i < 6; ++i) cmd->omega[i] = w;
    } else if (!strcmp(what, "move-joints") && arg) {
        cmd->kind = IRB140_MSG_COMMAND_T_MOVE_JOINTS;
        /* like omega, only the count is checked here: the executive refuses NaN or out-of-range */
        const char *at = arg;
        for (int i = 0; i < 6; ++i) {
            char *end;
            cmd->q[i] = strtod(at, &end) * M_PI / 180.0;
            if (end == at || (i < 5 && *end != ',') || (i == 5 && *end)) {
                fprintf(stderr, "irb140-cmd: move-joints: '%s' is not six comma-separated angles in degrees\n", arg);
                return 2;
            }
            at = end + 1;
        }
    } else if (!cmd->kind) {
        fprintf(stderr, "irb140-cmd: unknown command '%s' (try --help)\n", what);
        return 2;
    }
    return 0;
}

int main(int argc, char **argv)
{
    cmd_options o = {"udpm://239.255.76.67:7667?ttl=0", NULL, NULL, 2.0, 0};
    state s;
    memset(&s, 0, sizeof s);
    s.seq = (int32_t)getpid();
    const int parsed = parse_options(argc, argv, &o, &s);
    if (parsed >= 0) return parsed;
    irb140_msg_command_t cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.program = "";
    cmd.seq = s.seq;
    const char *what = optind < argc ? argv[optind] : NULL;
    int status_only = 0;
    if (!o.raw && !what) {
        fputs(usage_text, stderr);
        return 2;
    }
    if (!o.raw && parse_command(what, optind + 1 < argc ? argv[optind + 1] : NULL, &cmd, &status_only)) return 2;
    lcm_t *lcm = lcm_create(o.url);
    if (!lcm) {
        fprintf(stderr, "irb140-cmd: lcm_create(%s) failed\n", o.url);
        return 2;
    }
    irb140_msg_command_reply_t_subscription_t *sub_reply =
        irb140_msg_command_reply_t_subscribe(lcm, "IRB140_COMMAND_REPLY", on_reply, &s);
    irb140_msg_exec_status_t_subscription_t *sub_status =
        irb140_msg_exec_status_t_subscribe(lcm, "IRB140_EXEC_STATUS", on_status, &s);
    int rc = run(lcm, &s, &cmd, status_only, &o);
    irb140_msg_command_reply_t_unsubscribe(lcm, sub_reply);
    irb140_msg_exec_status_t_unsubscribe(lcm, sub_status);
    lcm_destroy(lcm);
    return rc;
}

/* Handles LCM until the status satisfies done(s) or timeout s pass; returns done(s). */
static int wait_status(lcm_t *lcm, state *s, int (*done)(const state *), double timeout)
{
    const double end = now_s() + timeout;
    while (!done(s) && now_s() < end) lcm_handle_timeout(lcm, 50);
    return done(s);
}

static const char *wanted_state;
static int any_status(const state *s) { return s->state[0] != 0; }
static int in_wanted_state(const state *s) { return !strcmp(s->state, wanted_state); }
static int all_drives_known(const state *s) { return s->drives > 0 && s->drives_reporting == s->drives; }

static int print_status(lcm_t *lcm, state *s, double timeout)
{
    if (!wait_status(lcm, s, any_status, timeout)) {
        fprintf(stderr, "irb140-cmd: no status from the executive within %.1f s\n", timeout);
        return 3;
    }
    printf("state %s%s%s%s\n", s->state, s->running ? " running" : "", s->fault[0] ? ": " : "", s->fault);
    return 0;
}

static int send_command(lcm_t *lcm, state *s, const irb140_msg_command_t *cmd, const char *raw)
{
    if (!raw) {
        irb140_msg_command_t_publish(lcm, "IRB140_COMMAND", cmd);
        return 0;
    }
    unsigned char bytes[4096];
    int n = parse_hex(raw, bytes, sizeof bytes);
    if (n < 0) {
        fprintf(stderr, "irb140-cmd: --raw: not hex\n");
        return 2;
    }
    s->seq = -1;
    lcm_publish(lcm, "IRB140_COMMAND", bytes, (unsigned)n);
    return 0;
}

static int run(lcm_t *lcm, state *s, const irb140_msg_command_t *cmd, int status_only, const cmd_options *o)
{
    if (status_only) return print_status(lcm, s, o->timeout);
    if (o->wait_drives && !wait_status(lcm, s, all_drives_known, o->timeout)) {
        fprintf(stderr, "irb140-cmd: %d of %d drives reported within %.1f s%s\n", s->drives_reporting, s->drives,
                o->timeout, s->state[0] ? "" : " (no status from the executive)");
        return 3;
    }
    int rc = send_command(lcm, s, cmd, o->raw);
    if (rc) return rc;
    const double end = now_s() + o->timeout;
    while (!s->got_reply && now_s() < end) lcm_handle_timeout(lcm, 50);
    if (!s->got_reply) {
        fprintf(stderr, "irb140-cmd: no reply within %.1f s (is irb140-rt running on %s?)\n", o->timeout, o->url);
        return 3;
    }
    printf("%s%s%s\n", s->accepted ? "accepted" : "rejected", s->reason[0] ? ": " : "", s->reason);
    wanted_state = o->wait_state;
    if (s->accepted && o->wait_state && !wait_status(lcm, s, in_wanted_state, o->timeout)) {
        fprintf(stderr, "irb140-cmd: state is %s, not %s, after %.1f s\n", s->state[0] ? s->state : "unknown",
                o->wait_state, o->timeout);
        return 3;
    }
    return s->accepted ? 0 : 1;
}
