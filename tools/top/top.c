/*
 * irb140-top: an lcm-spy-style monitor of a running executive, in a terminal (docs/monitoring.md).
 *
 * Listens to every LCM channel, shows each channel's type (recognised by the message's
 * fingerprint, whatever the channel is called), count, rate and age, and decodes the project's
 * types into one screen: the executive's lifecycle state and fault reason, the current move,
 * per-joint q / q* / error / torque with limit markers, the TCP error, the loop's latency
 * statistics and the drives' states. Refreshes in place; --once, --count N and --json print
 * snapshots for scripts instead.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <time.h>
#include <unistd.h>
#include <lcm/lcm.h>
#include "irb140/model/model.h"
#include "cli.h"
#include "irb140_msg_command_reply_t.h"
#include "irb140_msg_command_t.h"
#include "irb140_msg_controller_state_t.h"
#include "irb140_msg_drive_status_t.h"
#include "irb140_msg_exec_status_t.h"
#include "irb140_msg_joint_state_t.h"
#include "irb140_msg_loop_stats_t.h"
#include "irb140_msg_plant_truth_t.h"
#include "irb140_msg_tcp_pose_t.h"

#define MAX_CHANNELS 128
#define NJ 6
#define STR 128
#define DEG 57.29577951308232 /* 180 / pi */

static const char usage_text[] =
    "Usage: irb140-top [options]\n"
    "\n"
    "Monitor a run over LCM: every channel with its rate, count and age, and the executive's\n"
    "state, move, joints (q, q*, error, torque, limit markers), TCP error and loop timing.\n"
    "\n"
    "  -u, --lcm URL        LCM URL (default udpm://239.255.76.67:7667?ttl=0, or $LCM_DEFAULT_URL)\n"
    "  -i, --interval S     refresh period in s (default 0.5)\n"
    "  -1, --once           print one snapshot after one interval and exit\n"
    "  -n, --count N        print N snapshots, one per interval, and exit\n"
    "  -j, --json           snapshots as JSON, one object per line (implies no screen control)\n"
    "  -m, --model FILE     model file for the joint and torque limits (default: built-in IRB 140)\n"
    "  -h, --help\n"
    "\n"
    "Markers: Q< / Q> joint within 5 % of its range of the lower / upper limit (or past it),\n"
    "T! |tau*| >= 95 % of tau_max, SAT torque saturated, SLEW slew-rate limited, STALE feedback\n"
    "of the last cycle missing.\n"
    "Without --once/--count/--json and on a terminal the screen refreshes in place (Ctrl-C quits);\n"
    "in snapshot modes SIGINT/SIGTERM print a last snapshot and exit 0.\n"
    "\n"
    "Examples:\n"
    "  irb140-top --lcm 'udpm://239.255.76.67:7667?ttl=0'\n"
    "  irb140-top --once --json | python3 -m json.tool\n"
    "  irb140-top --count 10 --interval 1 > top.txt\n";

typedef struct channel {
    char name[STR];
    const char *type;  /* NULL: not one of the project's types */
    long long count, count_prev, bytes, decode_errors;
    double t_first, t_last, rate;
} channel;

typedef struct latency {
    long long count;
    double min, mean, p99, p999, max;
} latency;

typedef struct loop_info {
    int have;
    double window_s, rate_hz;
    latency jitter, wakeup, compute, io_wait;
    long long overruns, frames_lost, frames_late;
} loop_info;

typedef struct top {
    lcm_t *lcm;
    const char *url;
    irb140_model model;
    double t_start, t_prev;
    channel ch[MAX_CHANNELS];
    int nch;
    long long dropped_channels;
    /* latest decoded */
    int have_joint, have_ctrl, have_tcp, have_exec, have_reply;
    struct {
        long long cycle;
        double q[NJ], qd[NJ], torque[NJ], current[NJ];
        int fresh[NJ];
    } joint;
    struct {
        long long cycle;
        int controller, move_index;
        double t, q_des[NJ], qd_des[NJ], error[NJ], tau_cmd[NJ];
        int saturated[NJ], slew[NJ];
    } ctrl;
    struct {
        double desired[7], actual[7], pos_err, ori_err, max_pos_err, max_ori_err;
    } tcp;
    struct {
        int state, controller, running, move_index, move_count;
        char state_name[STR], fault[256], program[STR];
        double program_time, program_duration;
        long long cycles, overruns, frames_lost, accepted, rejected;
    } exec;
    loop_info loop_window, loop_total;
    struct {
        int have, statusword, emcy_code, error_register;
        char state[STR], emcy[STR];
    } drive[NJ];
    struct {
        int seq, kind, accepted;
        char reason[256];
    } reply;
} top;

static volatile sig_atomic_t g_stop;

static double now_s(void) { return cli_monotonic_s(); }

static void copy_str(char *dst, size_t size, const char *src)
{
    snprintf(dst, size, "%s", src ? src : "");
}

static const char *controller_name(int c)
{
    switch (c) {
    case 1: return "CTC";
    case 2: return "PID";
    case 3: return "PD+G";
    default: return "?";
    }
}

static const char *command_name(int k)
{
    static const char *names[] = {"?", "ACTIVATE", "DEACTIVATE", "START", "SWITCH_CONTROLLER", "SET_GAINS",
                                  "QUICK_STOP", "RESET", "SHUTDOWN", "MOVE_TO_START",
                                  "MOVE_JOINTS", "STOP"};
    return k >= 1 && k <= 9 ? names[k] : "?";
}

/* ---- taking the decoded messages ---- */

static void take_joint(top *t, const irb140_msg_joint_state_t *m)
{
    t->have_joint = 1;
    t->joint.cycle = m->cycle;
    for (int i = 0; i < NJ; ++i) {
        t->joint.q[i] = m->q[i];
        t->joint.qd[i] = m->qd[i];
        t->joint.torque[i] = m->torque[i];
        t->joint.current[i] = m->current[i];
        t->joint.fresh[i] = m->fresh[i];
    }
}

static void take_ctrl(top *t, const irb140_msg_controller_state_t *m)
{
    t->have_ctrl = 1;
    t->ctrl.cycle = m->cycle;
    t->ctrl.controller = m->controller;
    t->ctrl.move_index = m->move_index;
    t->ctrl.t = m->t;
    for (int i = 0; i < NJ; ++i) {
        t->ctrl.q_des[i] = m->q_des[i];
        t->ctrl.qd_des[i] = m->qd_des[i];
        t->ctrl.error[i] = m->error[i];
        t->ctrl.tau_cmd[i] = m->tau_cmd[i];
        t->ctrl.saturated[i] = m->saturated[i];
        t->ctrl.slew[i] = m->slew_limited[i];
    }
}

static void take_tcp(top *t, const irb140_msg_tcp_pose_t *m)
{
    t->have_tcp = 1;
    memcpy(t->tcp.desired, m->desired, sizeof t->tcp.desired);
    memcpy(t->tcp.actual, m->actual, sizeof t->tcp.actual);
    t->tcp.pos_err = m->position_error;
    t->tcp.ori_err = m->orientation_error;
    if (m->position_error > t->tcp.max_pos_err) t->tcp.max_pos_err = m->position_error;
    if (m->orientation_error > t->tcp.max_ori_err) t->tcp.max_ori_err = m->orientation_error;
}

static void take_exec(top *t, const irb140_msg_exec_status_t *m)
{
    t->have_exec = 1;
    t->exec.state = m->state;
    copy_str(t->exec.state_name, sizeof t->exec.state_name, m->state_name);
    copy_str(t->exec.fault, sizeof t->exec.fault, m->fault_reason);
    copy_str(t->exec.program, sizeof t->exec.program, m->program);
    t->exec.controller = m->controller;
    t->exec.running = m->running;
    t->exec.move_index = m->move_index;
    t->exec.move_count = m->move_count;
    t->exec.program_time = m->program_time;
    t->exec.program_duration = m->program_duration;
    t->exec.cycles = m->cycles;
    t->exec.overruns = m->overruns;
    t->exec.frames_lost = m->frames_lost;
    t->exec.accepted = m->commands_accepted;
    t->exec.rejected = m->commands_rejected;
}

static void take_latency(latency *l, const irb140_msg_latency_stats_t *s)
{
    l->count = s->count;
    l->min = s->min;
    l->mean = s->mean;
    l->p99 = s->p99;
    l->p999 = s->p999;
    l->max = s->max;
}

static void take_loop(top *t, const irb140_msg_loop_stats_t *m)
{
    loop_info *l = m->since_start ? &t->loop_total : &t->loop_window;
    l->have = 1;
    l->window_s = m->window_s;
    l->rate_hz = m->rate_hz;
    take_latency(&l->jitter, &m->period_jitter);
    take_latency(&l->wakeup, &m->wakeup);
    take_latency(&l->compute, &m->compute);
    take_latency(&l->io_wait, &m->io_wait);
    l->overruns = m->overruns;
    l->frames_lost = m->frames_lost;
    l->frames_late = m->frames_late;
}

static void take_drive(top *t, const irb140_msg_drive_status_t *m)
{
    if (m->node < 1 || m->node > NJ) return;
    int i = m->node - 1;
    t->drive[i].have = 1;
    t->drive[i].statusword = (uint16_t)m->statusword;
    t->drive[i].emcy_code = (uint16_t)m->emcy_code;
    t->drive[i].error_register = (uint8_t)m->error_register;
    copy_str(t->drive[i].state, sizeof t->drive[i].state, m->state_name);
    copy_str(t->drive[i].emcy, sizeof t->drive[i].emcy, m->emcy_name);
}

static void take_reply(top *t, const irb140_msg_command_reply_t *m)
{
    t->have_reply = 1;
    t->reply.seq = m->seq;
    t->reply.kind = m->kind;
    t->reply.accepted = m->accepted;
    copy_str(t->reply.reason, sizeof t->reply.reason, m->reason);
}

static void take_command(top *t, const irb140_msg_command_t *m) { (void)t; (void)m; }
static void take_truth(top *t, const irb140_msg_plant_truth_t *m) { (void)t; (void)m; }

/* One decoder per type: decode, take what the screen needs, free. 0 or -1. */
#define DECODER(T)                                                                      \
    static int decode_##T(top *t, const lcm_recv_buf_t *rb)                            \
    {                                                                                  \
        irb140_msg_##T m;                                                              \
        int n = irb140_msg_##T##_decode(rb->data, 0, (int)rb->data_size, &m);          \
        if (n < 0) return -1;                                                          \
        if (n == (int)rb->data_size) take_##T##_(t, &m);                               \
        irb140_msg_##T##_decode_cleanup(&m);                                           \
        return n == (int)rb->data_size ? 0 : -1;                                       \
    }                                                                                  \
    static int64_t hash_##T(void) { return __irb140_msg_##T##_get_hash(); }

#define take_joint_state_t_ take_joint
#define take_controller_state_t_ take_ctrl
#define take_tcp_pose_t_ take_tcp
#define take_exec_status_t_ take_exec
#define take_loop_stats_t_ take_loop
#define take_drive_status_t_ take_drive
#define take_command_reply_t_ take_reply
#define take_command_t_ take_command
#define take_plant_truth_t_ take_truth
DECODER(joint_state_t)
DECODER(controller_state_t)
DECODER(tcp_pose_t)
DECODER(exec_status_t)
DECODER(loop_stats_t)
DECODER(drive_status_t)
DECODER(command_reply_t)
DECODER(command_t)
DECODER(plant_truth_t)

static const struct {
    const char *name;
    int64_t (*hash)(void);
    int (*decode)(top *, const lcm_recv_buf_t *);
} types[] = {
#define T(x) {#x, hash_##x, decode_##x}
    T(joint_state_t), T(controller_state_t), T(tcp_pose_t),      T(exec_status_t),  T(loop_stats_t),
    T(drive_status_t), T(command_reply_t),   T(command_t),       T(plant_truth_t),
#undef T
};

static channel *find_channel(top *t, const char *name)
{
    for (int i = 0; i < t->nch; ++i)
        if (!strcmp(t->ch[i].name, name)) return &t->ch[i];
    if (t->nch == MAX_CHANNELS) return NULL;
    channel *c = &t->ch[t->nch++];
    memset(c, 0, sizeof *c);
    copy_str(c->name, sizeof c->name, name);
    return c;
}

static void on_message(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    top *t = user;
    double now = now_s();
    channel *c = find_channel(t, chan);
    if (!c) {
        ++t->dropped_channels;
        return;
    }
    if (!c->count) c->t_first = now;
    c->count++;
    c->bytes += rb->data_size;
    c->t_last = now;
    if (rb->data_size < 8) {
        c->type = NULL;
        return;
    }
    const unsigned char *p = rb->data;
    uint64_t fp = 0;
    for (int i = 0; i < 8; ++i) fp = fp << 8 | p[i];
    for (size_t k = 0; k < sizeof types / sizeof types[0]; ++k)
        if ((uint64_t)types[k].hash() == fp) {
            c->type = types[k].name;
            if (types[k].decode(t, rb)) c->decode_errors++;
            return;
        }
    c->type = NULL;
}

/* ---- limits ---- */

enum { M_QLO = 1, M_QHI = 2, M_TAU = 4, M_SAT = 8, M_SLEW = 16, M_STALE = 32 };

static int joint_markers(const top *t, int i)
{
    int m = 0;
    const irb140_link *l = &t->model.link[i];
    if (t->have_joint) {
        double span = l->q_max - l->q_min, q = t->joint.q[i];
        if (q <= l->q_min + 0.05 * span) m |= M_QLO;
        if (q >= l->q_max - 0.05 * span) m |= M_QHI;
        if (!t->joint.fresh[i]) m |= M_STALE;
    }
    if (t->have_ctrl) {
        if (fabs(t->ctrl.tau_cmd[i]) >= 0.95 * l->tau_max) m |= M_TAU;
        if (t->ctrl.saturated[i]) m |= M_SAT;
        if (t->ctrl.slew[i]) m |= M_SLEW;
    }
    return m;
}

static void marker_text(int m, char *out, size_t size)
{
    snprintf(out, size, "%s%s%s%s%s%s", m & M_QLO ? "Q< " : "", m & M_QHI ? "Q> " : "", m & M_TAU ? "T! " : "",
             m & M_SAT ? "SAT " : "", m & M_SLEW ? "SLEW " : "", m & M_STALE ? "STALE" : "");
}

/* A bar of the joint's range with its position: [----|-----]. */
static void range_bar(const top *t, int i, char *out, int width)
{
    const irb140_link *l = &t->model.link[i];
    double f = (t->joint.q[i] - l->q_min) / (l->q_max - l->q_min);
    int k = (int)lround(f * (width - 1));
    if (k < 0) k = 0;
    if (k > width - 1) k = width - 1;
    out[0] = '[';
    for (int j = 0; j < width; ++j) out[1 + j] = j == k ? '|' : '-';
    out[width + 1] = ']';
    out[width + 2] = 0;
}

/* ---- text screen ---- */

static void update_rates(top *t, double now)
{
    double dt = now - t->t_prev;
    for (int i = 0; i < t->nch; ++i) {
        channel *c = &t->ch[i];
        c->rate = dt > 0 ? (double)(c->count - c->count_prev) / dt : 0.0;
        c->count_prev = c->count;
    }
    t->t_prev = now;
}

static void print_latency(FILE *f, const char *name, const latency *l, const char *eol)
{
    fprintf(f, "  %-18s %10lld %9.1f %9.1f %9.1f %9.1f %9.1f%s\n", name, l->count, l->min, l->mean, l->p99, l->p999,
            l->max, eol);
}

static void text_channels(const top *t, FILE *f, double now, const char *eol)
{
    fprintf(f, "%-28s %-20s %10s %9s %9s %6s%s\n", "CHANNEL", "TYPE", "COUNT", "RATE Hz", "AGE s", "ERR", eol);
    for (int i = 0; i < t->nch; ++i) {
        const channel *c = &t->ch[i];
        fprintf(f, "%-28s %-20s %10lld %9.1f %9.2f %6lld%s\n", c->name, c->type ? c->type : "(unknown)", c->count,
                c->rate, now - c->t_last, c->decode_errors, eol);
    }
    if (!t->nch) fprintf(f, "  (no messages yet)%s\n", eol);
    fprintf(f, "%s\n", eol);
}

/* The executive's status and the reply to the last command. */
static void text_exec(const top *t, FILE *f, const char *eol)
{
    if (t->have_exec) {
        fprintf(f, "EXECUTIVE %-11s %s  %s  program \"%s\"", t->exec.state_name, t->exec.running ? "running" : "holding",
                controller_name(t->exec.controller), t->exec.program);
        if (t->exec.move_index >= 0)
            fprintf(f, "  move %d/%d  t %.2f/%.2f s", t->exec.move_index + 1, t->exec.move_count,
                    t->exec.program_time, t->exec.program_duration);
        fprintf(f, "%s\n", eol);
        fprintf(f, "  fault: %s%s\n", t->exec.fault[0] ? t->exec.fault : "-", eol);
        fprintf(f, "  cycles %lld  overruns %lld  frames lost %lld  commands %lld accepted / %lld rejected%s\n",
                t->exec.cycles, t->exec.overruns, t->exec.frames_lost, t->exec.accepted, t->exec.rejected, eol);
    } else {
        fprintf(f, "EXECUTIVE (no IRB140 exec_status_t yet)%s\n", eol);
    }
    if (t->have_reply)
        fprintf(f, "  last reply: seq %d %s %s%s%s%s\n", t->reply.seq, command_name(t->reply.kind),
                t->reply.accepted ? "accepted" : "REJECTED", t->reply.reason[0] ? ": " : "", t->reply.reason, eol);
    fprintf(f, "%s\n", eol);
}

/* The joint table and the TCP error line. */
static void text_joints(const top *t, FILE *f, const char *eol)
{
    fprintf(f, "JOINT %10s %10s %11s %11s %11s  %-13s %s%s\n", "q [deg]", "q* [deg]", "err [mrad]", "tau* [N*m]",
            "tau [N*m]", "range", "limits", eol);
    for (int i = 0; i < t->model.dof && i < NJ; ++i) {
        char bar[32] = "", marks[64];
        if (t->have_joint) range_bar(t, i, bar, 11);
        marker_text(joint_markers(t, i), marks, sizeof marks);
        fprintf(f, "  %d   ", i + 1);
        if (t->have_joint) fprintf(f, "%10.3f ", t->joint.q[i] * DEG); else fprintf(f, "%10s ", "-");
        if (t->have_ctrl)
            fprintf(f, "%10.3f %11.4f %11.3f ", t->ctrl.q_des[i] * DEG, t->ctrl.error[i] * 1e3, t->ctrl.tau_cmd[i]);
        else
            fprintf(f, "%10s %11s %11s ", "-", "-", "-");
        if (t->have_joint) fprintf(f, "%11.3f", t->joint.torque[i]); else fprintf(f, "%11s", "-");
        fprintf(f, "  %-13s %s%s\n", bar, marks, eol);
    }
    if (t->have_tcp)
        fprintf(f, "TCP   error %.3f um (max %.3f um)  orientation %.4f mrad (max %.4f mrad)%s\n", t->tcp.pos_err * 1e6,
                t->tcp.max_pos_err * 1e6, t->tcp.ori_err * 1e3, t->tcp.max_ori_err * 1e3, eol);
    else
        fprintf(f, "TCP   (no tcp_pose_t yet)%s\n", eol);
    fprintf(f, "%s\n", eol);
}

/* The loop's latency tables, of the last window and since the start. */
static void text_loop(const top *t, FILE *f, const char *eol)
{
    const loop_info *ls[2] = {&t->loop_window, &t->loop_total};
    const char *lname[2] = {"last window", "since start"};
    int any = 0;
    for (int k = 0; k < 2; ++k) {
        const loop_info *l = ls[k];
        if (!l->have) continue;
        any = 1;
        fprintf(f, "LOOP %s (%.1f s at %.0f Hz) [us]      count       min      mean       p99     p99.9       max%s\n",
                lname[k], l->window_s, l->rate_hz, eol);
        print_latency(f, "wake-up latency", &l->wakeup, eol);
        print_latency(f, "period jitter", &l->jitter, eol);
        print_latency(f, "compute", &l->compute, eol);
        print_latency(f, "I/O wait", &l->io_wait, eol);
        fprintf(f, "  overruns %lld  frames lost %lld  late %lld%s\n", l->overruns, l->frames_lost, l->frames_late, eol);
    }
    if (!any) fprintf(f, "LOOP  (no loop_stats_t yet)%s\n", eol);
}

/* The drives that reported a status, nothing when none did. */
static void text_drives(const top *t, FILE *f, const char *eol)
{
    int drives = 0;
    for (int i = 0; i < NJ; ++i) drives |= t->drive[i].have;
    if (!drives) return;
    fprintf(f, "%s\nDRIVES%s\n", eol, eol);
    for (int i = 0; i < NJ; ++i) {
        if (!t->drive[i].have) continue;
        fprintf(f, "  %d  %-24s sw 0x%04x", i + 1, t->drive[i].state, (unsigned)t->drive[i].statusword);
        if (t->drive[i].emcy_code)
            fprintf(f, "  EMCY 0x%04x %s", (unsigned)t->drive[i].emcy_code, t->drive[i].emcy);
        fprintf(f, "%s\n", eol);
    }
}

/* One screen; ansi: redraw in place (each line ends with erase-to-end-of-line). */
static void render_text(const top *t, FILE *f, double now, int ansi)
{
    const char *eol = ansi ? "\033[K" : "";
    time_t wall = time(NULL);
    char clock[32];
    strftime(clock, sizeof clock, "%H:%M:%S", localtime(&wall));
    if (ansi) fputs("\033[H", f);
    fprintf(f, "irb140-top  %s  %s  up %.1f s%s\n%s\n", t->url, clock, now - t->t_start, eol, eol);
    text_channels(t, f, now, eol);
    text_exec(t, f, eol);
    text_joints(t, f, eol);
    text_loop(t, f, eol);
    text_drives(t, f, eol);
    if (t->dropped_channels) fprintf(f, "(%lld messages on channels past %d not shown)%s\n", t->dropped_channels, MAX_CHANNELS, eol);
    if (ansi) fputs("\033[J", f);
    else fputs("\n", f);
    fflush(f);
}

/* ---- JSON ---- */

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; ++s) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\') fprintf(f, "\\%c", ch);
        else if (ch < 0x20) fprintf(f, "\\u%04x", ch);
        else fputc(ch, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double x)
{
    if (isfinite(x)) fprintf(f, "%.17g", x);
    else fputs("null", f);
}

static void json_vec(FILE *f, const double *x, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; ++i) {
        if (i) fputc(',', f);
        json_num(f, x[i]);
    }
    fputc(']', f);
}

static void json_latency(FILE *f, const char *name, const latency *l)
{
    fprintf(f, "\"%s\":{\"count\":%lld,\"min\":", name, l->count);
    json_num(f, l->min);
    fputs(",\"mean\":", f);
    json_num(f, l->mean);
    fputs(",\"p99\":", f);
    json_num(f, l->p99);
    fputs(",\"p999\":", f);
    json_num(f, l->p999);
    fputs(",\"max\":", f);
    json_num(f, l->max);
    fputc('}', f);
}

static void json_loop(FILE *f, const loop_info *l)
{
    if (!l->have) {
        fputs("null", f);
        return;
    }
    fputs("{\"window_s\":", f);
    json_num(f, l->window_s);
    fputs(",\"rate_hz\":", f);
    json_num(f, l->rate_hz);
    fputc(',', f);
    json_latency(f, "wakeup", &l->wakeup);
    fputc(',', f);
    json_latency(f, "period_jitter", &l->jitter);
    fputc(',', f);
    json_latency(f, "compute", &l->compute);
    fputc(',', f);
    json_latency(f, "io_wait", &l->io_wait);
    fprintf(f, ",\"overruns\":%lld,\"frames_lost\":%lld,\"frames_late\":%lld}", l->overruns, l->frames_lost,
            l->frames_late);
}

/* x, or null when its message has not come yet. */
static void json_num_if(FILE *f, int have, double x)
{
    if (have) json_num(f, x);
    else fputs("null", f);
}

static void json_channels(const top *t, FILE *f, double now)
{
    fputc('[', f);
    for (int i = 0; i < t->nch; ++i) {
        const channel *c = &t->ch[i];
        if (i) fputc(',', f);
        fputs("{\"name\":", f);
        json_str(f, c->name);
        fputs(",\"type\":", f);
        if (c->type) json_str(f, c->type); else fputs("null", f);
        fprintf(f, ",\"count\":%lld,\"bytes\":%lld,\"decode_errors\":%lld,\"rate_hz\":", c->count, c->bytes,
                c->decode_errors);
        json_num(f, c->rate);
        fputs(",\"age_s\":", f);
        json_num(f, now - c->t_last);
        fputc('}', f);
    }
    fputc(']', f);
}

static void json_exec(const top *t, FILE *f)
{
    if (!t->have_exec) {
        fputs("null", f);
        return;
    }
    fprintf(f, "{\"state\":%d,\"state_name\":", t->exec.state);
    json_str(f, t->exec.state_name);
    fputs(",\"fault_reason\":", f);
    json_str(f, t->exec.fault);
    fputs(",\"controller\":", f);
    json_str(f, controller_name(t->exec.controller));
    fputs(",\"program\":", f);
    json_str(f, t->exec.program);
    fprintf(f, ",\"running\":%s,\"move_index\":%d,\"move_count\":%d,\"program_time\":", t->exec.running ? "true" : "false",
            t->exec.move_index, t->exec.move_count);
    json_num(f, t->exec.program_time);
    fputs(",\"program_duration\":", f);
    json_num(f, t->exec.program_duration);
    fprintf(f, ",\"cycles\":%lld,\"overruns\":%lld,\"frames_lost\":%lld,\"commands_accepted\":%lld,"
               "\"commands_rejected\":%lld}",
            t->exec.cycles, t->exec.overruns, t->exec.frames_lost, t->exec.accepted, t->exec.rejected);
}

static void json_reply(const top *t, FILE *f)
{
    if (!t->have_reply) {
        fputs("null", f);
        return;
    }
    fprintf(f, "{\"seq\":%d,\"kind\":", t->reply.seq);
    json_str(f, command_name(t->reply.kind));
    fprintf(f, ",\"accepted\":%s,\"reason\":", t->reply.accepted ? "true" : "false");
    json_str(f, t->reply.reason);
    fputc('}', f);
}

/* Joint i (0-based): feedback, command, limits and markers. */
static void json_joint(const top *t, FILE *f, int i)
{
    const irb140_link *l = &t->model.link[i];
    int m = joint_markers(t, i);
    fprintf(f, "{\"joint\":%d,\"q\":", i + 1);
    json_num_if(f, t->have_joint, t->joint.q[i]);
    fputs(",\"qd\":", f);
    json_num_if(f, t->have_joint, t->joint.qd[i]);
    fputs(",\"torque\":", f);
    json_num_if(f, t->have_joint, t->joint.torque[i]);
    fputs(",\"q_des\":", f);
    json_num_if(f, t->have_ctrl, t->ctrl.q_des[i]);
    fputs(",\"error\":", f);
    json_num_if(f, t->have_ctrl, t->ctrl.error[i]);
    fputs(",\"tau_cmd\":", f);
    json_num_if(f, t->have_ctrl, t->ctrl.tau_cmd[i]);
    fputs(",\"q_min\":", f);
    json_num(f, l->q_min);
    fputs(",\"q_max\":", f);
    json_num(f, l->q_max);
    fputs(",\"tau_max\":", f);
    json_num(f, l->tau_max);
    fprintf(f, ",\"near_lower_limit\":%s,\"near_upper_limit\":%s,\"near_torque_limit\":%s,\"saturated\":%s,"
               "\"slew_limited\":%s,\"stale\":%s}",
            m & M_QLO ? "true" : "false", m & M_QHI ? "true" : "false", m & M_TAU ? "true" : "false",
            m & M_SAT ? "true" : "false", m & M_SLEW ? "true" : "false", m & M_STALE ? "true" : "false");
}

static void json_tcp(const top *t, FILE *f)
{
    if (!t->have_tcp) {
        fputs("null", f);
        return;
    }
    fputs("{\"position_error\":", f);
    json_num(f, t->tcp.pos_err);
    fputs(",\"orientation_error\":", f);
    json_num(f, t->tcp.ori_err);
    fputs(",\"max_position_error\":", f);
    json_num(f, t->tcp.max_pos_err);
    fputs(",\"max_orientation_error\":", f);
    json_num(f, t->tcp.max_ori_err);
    fputs(",\"desired\":", f);
    json_vec(f, t->tcp.desired, 7);
    fputs(",\"actual\":", f);
    json_vec(f, t->tcp.actual, 7);
    fputc('}', f);
}

/* The drives that reported a status. */
static void json_drives(const top *t, FILE *f)
{
    fputc('[', f);
    int first = 1;
    for (int i = 0; i < NJ; ++i) {
        if (!t->drive[i].have) continue;
        if (!first) fputc(',', f);
        first = 0;
        fprintf(f, "{\"node\":%d,\"state\":", i + 1);
        json_str(f, t->drive[i].state);
        fprintf(f, ",\"statusword\":%d,\"emcy_code\":%d,\"emcy_name\":", t->drive[i].statusword, t->drive[i].emcy_code);
        json_str(f, t->drive[i].emcy);
        fputc('}', f);
    }
    fputc(']', f);
}

/* One snapshot as one line of JSON (docs/monitoring.md lists the fields). */
static void render_json(const top *t, FILE *f, double now)
{
    fputs("{\"url\":", f);
    json_str(f, t->url);
    fputs(",\"uptime_s\":", f);
    json_num(f, now - t->t_start);
    fputs(",\"channels\":", f);
    json_channels(t, f, now);
    fputs(",\"exec\":", f);
    json_exec(t, f);
    fputs(",\"last_reply\":", f);
    json_reply(t, f);
    fputs(",\"joints\":[", f);
    for (int i = 0; i < t->model.dof && i < NJ; ++i) {
        if (i) fputc(',', f);
        json_joint(t, f, i);
    }
    fputs("],\"tcp\":", f);
    json_tcp(t, f);
    fputs(",\"loop\":{\"window\":", f);
    json_loop(f, &t->loop_window);
    fputs(",\"since_start\":", f);
    json_loop(f, &t->loop_total);
    fputs("},\"drives\":", f);
    json_drives(t, f);
    fputs("}\n", f);
    fflush(f);
}

/* ---- main ---- */

typedef struct top_args {
    const char *url, *model_path;
    double interval;   /* s */
    long count;        /* snapshots to print, 0: until stopped */
    int json;
} top_args;

/* -1: go on; otherwise the exit status (0 after --help, 2 for a usage error). */
static int parse_args(int argc, char **argv, top_args *a)
{
    static const struct option longs[] = {
        {"lcm", required_argument, 0, 'u'},   {"interval", required_argument, 0, 'i'},
        {"once", no_argument, 0, '1'},        {"count", required_argument, 0, 'n'},
        {"json", no_argument, 0, 'j'},        {"model", required_argument, 0, 'm'},
        {"help", no_argument, 0, 'h'},        {0, 0, 0, 0}};
    int c;
    a->url = getenv("LCM_DEFAULT_URL");
    if (!a->url || !*a->url) a->url = "udpm://239.255.76.67:7667?ttl=0";
    while ((c = getopt_long(argc, argv, "u:i:1n:jm:h", longs, NULL)) != -1) {
        char *end;
        switch (c) {
        case 'u': a->url = optarg; break;
        case 'i':
            errno = 0;
            a->interval = strtod(optarg, &end);
            if (end == optarg || *end || errno || !(a->interval >= 0.01 && a->interval <= 3600)) {
                fprintf(stderr, "irb140-top: --interval: '%s' is not a period in [0.01, 3600] s\n", optarg);
                return 2;
            }
            break;
        case '1': a->count = 1; break;
        case 'n':
            errno = 0;
            a->count = strtol(optarg, &end, 10);
            if (end == optarg || *end || errno || a->count < 1) {
                fprintf(stderr, "irb140-top: --count: '%s' is not a count >= 1\n", optarg);
                return 2;
            }
            break;
        case 'j': a->json = 1; break;
        case 'm': a->model_path = optarg; break;
        case 'h': fputs(usage_text, stdout); return 0;
        default: fputs(usage_text, stderr); return 2;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "irb140-top: unexpected argument '%s' (try --help)\n", argv[optind]);
        return 2;
    }
    return -1;
}

/* The model for the limits, and the LCM subscription to every channel. 0 or 1. */
static int open_top(top *t, const top_args *a)
{
    t->url = a->url;
    if (cli_load_model("irb140-top", a->model_path, &t->model)) return 1;
    t->lcm = lcm_create(a->url);
    if (!t->lcm) {
        fprintf(stderr, "irb140-top: cannot open LCM at '%s'\n", a->url);
        return 1;
    }
    lcm_subscribe(t->lcm, ".*", on_message, t);
    return 0;
}

static void snapshot(top *t, double now, int json, int ansi)
{
    update_rates(t, now);
    if (json) render_json(t, stdout, now);
    else render_text(t, stdout, now, ansi);
}

/* Handle messages and print a snapshot every interval until a signal or the count. 0 or 1. */
static int watch(top *t, const top_args *a, int interactive)
{
    int fd = lcm_get_fileno(t->lcm);
    t->t_start = t->t_prev = now_s();
    double next = t->t_start + a->interval;
    long printed = 0;
    while (!g_stop) {
        double now = now_s();
        if (now >= next) {
            snapshot(t, now, a->json, interactive);
            if (a->count && ++printed >= a->count) break;
            while (next <= now) next += a->interval;
            continue;
        }
        double wait = next - now;
        struct timeval tv = {(time_t)wait, (suseconds_t)((wait - floor(wait)) * 1e6)};
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        int r = select(fd + 1, &fds, NULL, NULL, &tv);
        if (r < 0 && errno != EINTR) {
            perror("irb140-top: select");
            return 1;
        }
        if (r > 0 && lcm_handle(t->lcm) != 0) {
            fprintf(stderr, "irb140-top: lcm_handle failed\n");
            return 1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    top_args a = {NULL, NULL, 0.5, 0, 0};
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    static top t;
    if (open_top(&t, &a)) return 1;

    /* SA_RESTART: a snapshot being written is finished, not cut */
    if (cli_stop_on_signals("irb140-top", &g_stop, 1)) return 1;

    int interactive = !a.json && !a.count && isatty(STDOUT_FILENO);
    if (interactive) fputs("\033[?1049h\033[?25l\033[H\033[2J", stdout);
    rc = watch(&t, &a, interactive);
    if (interactive) {
        fputs("\033[?25h\033[?1049l", stdout);
    } else if (g_stop) {
        /* Snapshot modes: a signal prints the state at that moment. */
        snapshot(&t, now_s(), a.json, 0);
    }
    fflush(stdout);
    lcm_destroy(t.lcm);
    return rc;
}
