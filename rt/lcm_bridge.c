#define _GNU_SOURCE
#include <lcm/lcm.h>
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "lcm_bridge.h"
#include "lifecycle.h"
#include "irb140_msg_command_reply_t.h"
#include "irb140_msg_controller_state_t.h"
#include "irb140_msg_drive_status_t.h"
#include "irb140_msg_exec_status_t.h"
#include "irb140_msg_joint_state_t.h"
#include "irb140_msg_loop_stats_t.h"
#include "irb140_msg_tcp_pose_t.h"
#include "irb140/drive/drive_protocol.h"

#define BRIDGE_BUFFER 65536
#define STATS_BINS 200

struct rt_bridge {
    rt_bridge_config cfg;
    lcm_t *lcm;
    lcm_eventlog_t *log;
    int64_t log_events;
    rt_executive *ex;
    rt_loop *loop;
    rt_spsc_ring *commands, *replies, *records;
    unsigned char buf[BRIDGE_BUFFER];
    rt_exec_record last;
    int have_last;
    int last_state;
    int64_t last_status_us;
    int64_t stats_seq;
    uint16_t last_statusword[IRB140_MAX_DOF];
    uint16_t last_emcy[IRB140_MAX_DOF];
    double tokens;
    int64_t tokens_us;
    int64_t rejected_early;
};

static int64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* Publish encoded bytes and log them. */
static void emit(rt_bridge *b, const char *channel, int len)
{
    if (len <= 0) return;
    lcm_publish(b->lcm, channel, b->buf, (unsigned)len);
    if (b->log) {
        lcm_eventlog_event_t ev;
        memset(&ev, 0, sizeof ev);
        ev.eventnum = b->log_events++;
        ev.timestamp = now_us();
        ev.channellen = (int32_t)strlen(channel);
        ev.datalen = len;
        ev.channel = (char *)channel;
        ev.data = b->buf;
        lcm_eventlog_write_event(b->log, &ev);
    }
}

#define EMIT(b, type, channel, msgp) emit((b), (channel), type##_encode((b)->buf, 0, BRIDGE_BUFFER, (msgp)))

static void publish_reply(rt_bridge *b, int32_t seq, int kind, int accepted, const char *reason)
{
    irb140_msg_command_reply_t r;
    r.utime = now_us();
    r.seq = seq;
    r.kind = (int8_t)kind;
    r.accepted = accepted ? 1 : 0;
    r.reason = (char *)(reason ? reason : "");
    EMIT(b, irb140_msg_command_reply_t, RT_BRIDGE_CH_REPLY, &r);
}

/* ---- command validation ------------------------------------------------------------- */

static int finite_in(const double *x, int n, double lo, double hi, int strict_lo)
{
    for (int i = 0; i < n; ++i) {
        if (!isfinite(x[i]) || x[i] > hi) return i + 1;
        if (strict_lo ? !(x[i] > lo) : !(x[i] >= lo)) return i + 1;
    }
    return 0;
}

/* What every command must satisfy; the gains of SET_GAINS are checked below. */
static int validate_kind(const irb140_msg_command_t *msg, char *reason, size_t size)
{
    if (msg->kind < RT_EXEC_CMD_ACTIVATE || msg->kind > RT_EXEC_CMD_STOP) {
        snprintf(reason, size, "unknown command kind %d", msg->kind);
        return -1;
    }
    if (msg->program && msg->program[0]) {
        snprintf(reason, size, "programs are fixed at start (--program); a running executive does not load files");
        return -1;
    }
    if (msg->kind != RT_EXEC_CMD_SWITCH_CONTROLLER && msg->kind != RT_EXEC_CMD_SET_GAINS) return 0;
    if (msg->controller < IRB140_CTRL_CTC || msg->controller > IRB140_CTRL_PDG) {
        snprintf(reason, size, "controller %d is not 1 (CTC), 2 (PID) or 3 (PD+G)", msg->controller);
        return -1;
    }
    return 0;
}

/* CTC: ω per joint gives Kp = ω², Kd = 2ω (critical damping). */
static int ctc_gains(const irb140_msg_command_t *msg, int n, irb140_controller_config *cfg, char *reason, size_t size)
{
    int bad;
    if ((bad = finite_in(msg->omega, n, 1e-3, 2000.0, 0))) {
        snprintf(reason, size, "omega[%d] = %g is not in [0.001, 2000] rad/s", bad - 1, msg->omega[bad - 1]);
        return -1;
    }
    for (int i = 0; i < n; ++i) {
        cfg->kp[i] = msg->omega[i] * msg->omega[i];
        cfg->kd[i] = 2.0 * msg->omega[i];
    }
    return 0;
}

/* The ranges of PID/PD+G gains; PID also ki and the derivative filter n. */
static int check_pid_ranges(const irb140_msg_command_t *msg, int n, char *reason, size_t size)
{
    int bad;
    if ((bad = finite_in(msg->kp, n, 1e-6, 1e7, 0))) {
        snprintf(reason, size, "kp[%d] = %g is not in [1e-6, 1e7]", bad - 1, msg->kp[bad - 1]);
        return -1;
    }
    if ((bad = finite_in(msg->kd, n, 0.0, 1e6, 0))) {
        snprintf(reason, size, "kd[%d] = %g is not in [0, 1e6]", bad - 1, msg->kd[bad - 1]);
        return -1;
    }
    if (msg->controller != IRB140_CTRL_PID) return 0;
    if ((bad = finite_in(msg->ki, n, 0.0, 1e8, 0))) {
        snprintf(reason, size, "ki[%d] = %g is not in [0, 1e8]", bad - 1, msg->ki[bad - 1]);
        return -1;
    }
    if ((bad = finite_in(msg->n, n, 0.0, 1e5, 1))) {
        snprintf(reason, size, "n[%d] = %g is not in (0, 1e5] rad/s", bad - 1, msg->n[bad - 1]);
        return -1;
    }
    return 0;
}

/* PID / PD+G gains; PID's anti-windup gain follows from ki and kd (or kp). */
static int pid_gains(const irb140_msg_command_t *msg, int n, irb140_controller_config *cfg, char *reason, size_t size)
{
    if (check_pid_ranges(msg, n, reason, size)) return -1;
    for (int i = 0; i < n; ++i) {
        cfg->kp[i] = msg->kp[i];
        cfg->kd[i] = msg->kd[i];
        if (msg->controller != IRB140_CTRL_PID) continue;
        cfg->ki[i] = msg->ki[i];
        cfg->n[i] = msg->n[i];
        cfg->kaw[i] = (cfg->ki[i] > 0 && cfg->kd[i] > 0) ? sqrt(cfg->ki[i] / cfg->kd[i]) : cfg->ki[i] / cfg->kp[i];
        if (!isfinite(cfg->kaw[i])) {
            snprintf(reason, size, "joint %d: ki %g with kd %g gives no finite anti-windup gain", i + 1, cfg->ki[i],
                     cfg->kd[i]);
            return -1;
        }
    }
    return 0;
}

/* MOVE_JOINTS: every target finite and inside its joint's range. */
static int joint_target(const irb140_msg_command_t *msg, const irb140_model *model, double *q, char *reason,
                        size_t size)
{
    for (int i = 0; i < model->dof; ++i) {
        const irb140_link *l = &model->link[i];
        if (!isfinite(msg->q[i]) || msg->q[i] < l->q_min || msg->q[i] > l->q_max) {
            snprintf(reason, size, "q[%d] = %g rad is outside joint %d's range [%g, %g] rad", i, msg->q[i], i + 1,
                     l->q_min, l->q_max);
            return -1;
        }
        q[i] = msg->q[i];
    }
    return 0;
}

int rt_bridge_validate_command(const irb140_msg_command_t *msg, const irb140_model *model,
                            const irb140_controller_config current[4], rt_exec_command *out, char *reason,
                            int reason_size)
{
    memset(out, 0, sizeof *out);
    out->seq = msg->seq;
    out->kind = msg->kind;
    out->controller = msg->controller;
    const size_t size = (size_t)reason_size;
    if (validate_kind(msg, reason, size)) return -1;
    if (msg->kind == RT_EXEC_CMD_MOVE_JOINTS) return joint_target(msg, model, out->q, reason, size);
    if (msg->kind != RT_EXEC_CMD_SET_GAINS) return 0;
    irb140_controller_config cfg = current[msg->controller];
    const int rc = msg->controller == IRB140_CTRL_CTC ? ctc_gains(msg, model->dof, &cfg, reason, size)
                                                      : pid_gains(msg, model->dof, &cfg, reason, size);
    if (rc) return -1;
    out->cfg = cfg;
    return 0;
}

/*
 * Check the variable-length part before LCM's generated decoder sees it: that decoder
 * allocates the `program` string's length before checking it against the buffer (a
 * negative length copies through NULL, a huge one is allocated and leaked). command_t's
 * layout: 8-byte hash, utime, seq, kind, then the string (int32 length with its NUL,
 * bytes), then controller and six 6-double arrays.
 */
static int command_bytes_sane(const unsigned char *d, unsigned n)
{
    enum { HEAD = 8 + 8 + 4 + 1, TAIL = 1 + 6 * 6 * 8 };
    if (n < HEAD + 4 + 1 + TAIL || n > 4096) return 0;
    const int32_t len = (int32_t)((uint32_t)d[HEAD] << 24 | (uint32_t)d[HEAD + 1] << 16 |
                                  (uint32_t)d[HEAD + 2] << 8 | (uint32_t)d[HEAD + 3]);
    return len >= 1 && (unsigned)len <= n - (HEAD + 4) - TAIL;
}

static int take_token(rt_bridge *b)
{
    const int64_t t = now_us();
    b->tokens += (double)(t - b->tokens_us) / 1e6 * b->cfg.command_rate;
    if (b->tokens > b->cfg.command_burst) b->tokens = b->cfg.command_burst;
    b->tokens_us = t;
    if (b->tokens < 1.0) return 0;
    b->tokens -= 1.0;
    return 1;
}

static void on_command(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    rt_bridge *b = user;
    irb140_msg_command_t msg;
    memset(&msg, 0, sizeof msg);
    char reason[200];
    if (!take_token(b)) {
        b->rejected_early++;
        publish_reply(b, -1, 0, 0, "rate limit: too many commands");
        return;
    }
    int used = command_bytes_sane(rbuf->data, rbuf->data_size)
                   ? irb140_msg_command_t_decode(rbuf->data, 0, (int)rbuf->data_size, &msg)
                   : -1;
    if (used < 0) {
        irb140_msg_command_t_decode_cleanup(&msg); /* a decode that failed after the string */
        snprintf(reason, sizeof reason,
                 "malformed command: %u bytes do not decode as irb140_msg.command_t (wrong type hash or truncated)",
                 rbuf->data_size);
        b->rejected_early++;
        publish_reply(b, -1, 0, 0, reason);
        return;
    }
    if ((unsigned)used != rbuf->data_size) {
        snprintf(reason, sizeof reason, "malformed command: %u bytes, of which only %d belong to the message",
                 rbuf->data_size, used);
        b->rejected_early++;
        publish_reply(b, msg.seq, msg.kind, 0, reason);
        irb140_msg_command_t_decode_cleanup(&msg);
        return;
    }
    rt_exec_command cmd;
    if (rt_bridge_validate_command(&msg, b->cfg.model, b->ex->cfg, &cmd, reason, sizeof reason) != 0) {
        b->rejected_early++;
        publish_reply(b, msg.seq, msg.kind, 0, reason);
    } else if (cmd.kind == RT_EXEC_CMD_SHUTDOWN) {
        b->loop->shutdown_requested = 1;
        publish_reply(b, msg.seq, msg.kind, 1, "");
    } else if (!rt_spsc_ring_push(b->commands, &cmd)) {
        b->rejected_early++;
        publish_reply(b, msg.seq, msg.kind, 0, "command queue full");
    }
    irb140_msg_command_t_decode_cleanup(&msg);
}

/* ---- telemetry out ------------------------------------------------------------------ */

static void publish_joint_state(rt_bridge *b, const rt_exec_record *r, int n)
{
    irb140_msg_joint_state_t js;
    memset(&js, 0, sizeof js);
    js.utime = r->utime;
    js.cycle = r->cycle;
    for (int i = 0; i < n; ++i) {
        js.q[i] = r->q[i];
        js.qd[i] = r->qd[i];
        js.current[i] = r->current[i];
        js.torque[i] = r->torque[i];
        js.statusword[i] = (int16_t)r->statusword[i];
        js.fresh[i] = r->fresh[i];
    }
    EMIT(b, irb140_msg_joint_state_t, RT_BRIDGE_CH_JOINT, &js);
}

static void publish_controller_state(rt_bridge *b, const rt_exec_record *r, int n)
{
    irb140_msg_controller_state_t cs;
    memset(&cs, 0, sizeof cs);
    cs.utime = r->utime;
    cs.cycle = r->cycle;
    cs.controller = (int8_t)r->controller;
    cs.move_index = r->move;
    cs.t = r->t;
    for (int i = 0; i < n; ++i) {
        cs.q_des[i] = r->q_des[i];
        cs.qd_des[i] = r->qd_des[i];
        cs.qdd_des[i] = r->qdd_des[i];
        cs.error[i] = r->q_des[i] - r->q[i];
        cs.tau_raw[i] = r->tau_raw[i];
        cs.tau_cmd[i] = r->tau_cmd[i];
        cs.saturated[i] = (r->saturated >> i) & 1u;
        cs.slew_limited[i] = (r->slew_limited >> i) & 1u;
    }
    EMIT(b, irb140_msg_controller_state_t, RT_BRIDGE_CH_CONTROLLER, &cs);
}

static void publish_tcp_pose(rt_bridge *b, const rt_exec_record *r)
{
    irb140_msg_tcp_pose_t tp;
    tp.utime = r->utime;
    tp.cycle = r->cycle;
    memcpy(tp.desired, r->pose_des, sizeof tp.desired);
    memcpy(tp.actual, r->pose, sizeof tp.actual);
    tp.position_error = r->position_error;
    tp.orientation_error = r->orientation_error;
    EMIT(b, irb140_msg_tcp_pose_t, RT_BRIDGE_CH_TCP, &tp);
}

/* A drive's status goes out when its status word or EMCY code changed. */
static void publish_drive_changes(rt_bridge *b, const rt_exec_record *r, int n)
{
    for (int i = 0; i < n; ++i) {
        if (r->statusword[i] == b->last_statusword[i] && r->emcy_code[i] == b->last_emcy[i]) continue;
        b->last_statusword[i] = r->statusword[i];
        b->last_emcy[i] = r->emcy_code[i];
        irb140_msg_drive_status_t ds;
        ds.utime = r->utime;
        ds.node = (int8_t)(i + 1);
        ds.statusword = (int16_t)r->statusword[i];
        irb140_drive_state st = irb140_drive_state_of_statusword(r->statusword[i]);
        ds.state_name = (char *)(st < IRB140_DS_COUNT ? irb140_drive_state_name(st) : "unknown");
        ds.emcy_code = (int16_t)r->emcy_code[i];
        ds.emcy_name = (char *)irb140_drive_emcy_name(r->emcy_code[i]);
        ds.error_register = 0;
        EMIT(b, irb140_msg_drive_status_t, RT_BRIDGE_CH_DRIVE, &ds);
    }
}

static void publish_record(rt_bridge *b, const rt_exec_record *r)
{
    const int n = b->cfg.model->dof;
    publish_joint_state(b, r, n);
    publish_controller_state(b, r, n);
    if (r->running) publish_tcp_pose(b, r);
    publish_drive_changes(b, r, n);
}

static void publish_status(rt_bridge *b)
{
    const rt_exec_record *r = &b->last;
    const rt_executive *ex = b->ex;
    irb140_msg_exec_status_t st;
    st.utime = now_us();
    st.state = (int8_t)r->state;
    st.state_name = (char *)rt_lifecycle_state_name((rt_lifecycle_state)r->state);
    st.fault_reason = (char *)r->reason;
    st.controller = (int8_t)r->controller;
    st.program = (char *)(b->cfg.program_name ? b->cfg.program_name : "");
    st.running = r->running ? 1 : 0;
    st.move_index = r->move;
    st.move_count = ex->traj->count;
    st.program_time = r->t;
    st.program_duration = ex->traj->duration;
    st.cycles = r->cycle + 1;
    int64_t seq;
    (void)rt_loop_last_window(b->loop, &seq);
    st.overruns = b->loop->total.overruns;
    st.frames_lost = (int64_t)r->frames_lost;
    st.commands_accepted = r->commands_accepted;
    st.commands_rejected = r->commands_rejected + b->rejected_early;
    st.drives_reporting = (int8_t)r->drives_reporting;
    st.drives = (int8_t)r->drives;
    EMIT(b, irb140_msg_exec_status_t, RT_BRIDGE_CH_STATUS, &st);
    b->last_status_us = st.utime;
    b->last_state = r->state;
}

static void fill_latency(irb140_msg_latency_stats_t *o, const rt_timing_stats *s)
{
    o->count = s->count;
    o->min = s->count ? s->min : 0.0;
    o->mean = rt_timing_stats_mean(s);
    o->p99 = rt_timing_stats_percentile(s, 0.99);
    o->p999 = rt_timing_stats_percentile(s, 0.999);
    o->max = s->count ? s->max : 0.0;
}

static void publish_stats(rt_bridge *b, const rt_loop_window *w, int since_start)
{
    static int64_t hist[STATS_BINS];
    irb140_msg_loop_stats_t ls;
    ls.utime = now_us();
    ls.since_start = since_start ? 1 : 0;
    ls.window_s = w->seconds;
    ls.rate_hz = b->ex->p.rate_hz;
    fill_latency(&ls.period_jitter, &w->period_jitter);
    fill_latency(&ls.wakeup, &w->wakeup);
    fill_latency(&ls.compute, &w->compute);
    fill_latency(&ls.io_wait, &w->io_wait);
    ls.overruns = w->overruns;
    ls.frames_lost = b->have_last ? (int64_t)b->last.frames_lost : 0;
    ls.frames_late = b->have_last ? (int64_t)b->last.frames_late : 0;
    /* 200 bins of 5 µs; the last one holds everything above 995 µs */
    const int per = (int)(5.0 / RT_TIMING_BIN_US);
    memset(hist, 0, sizeof hist);
    for (int k = 0; k < RT_TIMING_BINS; ++k) {
        int bin = k / per;
        if (bin >= STATS_BINS) bin = STATS_BINS - 1;
        hist[bin] += w->wakeup.bins[k];
    }
    ls.n_bins = STATS_BINS;
    ls.bin_width_us = 5.0;
    ls.wakeup_histogram = hist;
    EMIT(b, irb140_msg_loop_stats_t, RT_BRIDGE_CH_STATS, &ls);
}

rt_bridge *rt_bridge_create(const rt_bridge_config *cfg, rt_executive *ex, rt_loop *loop, rt_spsc_ring *commands,
                          rt_spsc_ring *replies, rt_spsc_ring *records, char *err, int err_size)
{
    rt_bridge *b = calloc(1, sizeof *b);
    if (!b) {
        snprintf(err, (size_t)err_size, "out of memory");
        return NULL;
    }
    b->cfg = *cfg;
    if (b->cfg.status_hz <= 0) b->cfg.status_hz = 10.0;
    if (b->cfg.command_rate <= 0) b->cfg.command_rate = 50.0;
    if (b->cfg.command_burst <= 0) b->cfg.command_burst = 20;
    b->ex = ex;
    b->loop = loop;
    b->commands = commands;
    b->replies = replies;
    b->records = records;
    b->tokens = b->cfg.command_burst;
    b->tokens_us = now_us();
    b->last_state = -1;
    b->lcm = lcm_create(cfg->url);
    if (!b->lcm) {
        snprintf(err, (size_t)err_size, "lcm_create(\"%s\") failed", cfg->url ? cfg->url : "(default)");
        free(b);
        return NULL;
    }
    if (cfg->log_path) {
        b->log = lcm_eventlog_create(cfg->log_path, "w");
        if (!b->log) {
            snprintf(err, (size_t)err_size, "lcm_eventlog_create(\"%s\") failed", cfg->log_path);
            lcm_destroy(b->lcm);
            free(b);
            return NULL;
        }
    }
    lcm_subscribe(b->lcm, RT_BRIDGE_CH_COMMAND, on_command, b);
    return b;
}

void rt_bridge_poll(rt_bridge *b, int timeout_ms)
{
    lcm_handle_timeout(b->lcm, timeout_ms);
    rt_exec_reply rep;
    while (rt_spsc_ring_pop(b->replies, &rep)) publish_reply(b, rep.seq, rep.kind, rep.accepted, rep.reason);
    rt_exec_record r;
    while (rt_spsc_ring_pop(b->records, &r)) {
        publish_record(b, &r);
        b->last = r;
        b->have_last = 1;
        if (r.state != b->last_state) publish_status(b);
    }
    if (b->have_last && now_us() - b->last_status_us >= (int64_t)(1e6 / b->cfg.status_hz)) publish_status(b);
    int64_t seq;
    const rt_loop_window *w = rt_loop_last_window(b->loop, &seq);
    if (seq != b->stats_seq) {
        b->stats_seq = seq;
        publish_stats(b, w, 0);
    }
}

void rt_bridge_finish(rt_bridge *b)
{
    rt_bridge_poll(b, 0);
    publish_stats(b, &b->loop->total, 1);
    if (b->have_last) publish_status(b);
}

void rt_bridge_destroy(rt_bridge *b)
{
    if (!b) return;
    if (b->log) lcm_eventlog_destroy(b->log);
    lcm_destroy(b->lcm);
    free(b);
}
