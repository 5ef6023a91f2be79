/*
 * check_log: read an executive's LCM log (irb140-rt --log, lcm_eventlog format) to its end and
 * print what the fault-injection scripts assert on, one "key value" per line:
 *
 *   events N / complete 1|0 (read to the end of the file) / order_ok 1|0 (event numbers and
 *   times increase) / last_channel CH / channel CH N
 *   states A>B>...            lifecycle states in the order they were entered
 *   fault_reason TEXT          the first FAULT's reason;  fault_cycle C  (its cycle)
 *   last_fresh_cycle C         the last cycle before the fault with feedback from every drive
 *   fault_after C              fault_cycle − last_fresh_cycle
 *   max_run_recovered R        longest run of consecutive cycles without a drive's feedback that
 *                              ended with feedback again before the fault (all drives)
 *   run_at_fault R             the longest run still open at the fault's cycle
 *   cycle_gaps N               joint_state records missing from the log (ring overflow)
 *   nonfinite N                non-finite q, q̇, τ in joint_state / controller_state
 *   tau_outside_active N       controller_state records with τ ≠ 0 while not ACTIVE
 *   min_window_rate HZ         lowest cycles/s of a LOOP_STATS window (real time)
 *   final_stats overruns O frames_lost L frames_late T cycles C seconds S
 *   last_status STATE accepted A rejected R
 *   offprogram_ref_step cycles N dq X dqd Y dqdd Z
 *                              largest change of the reference (q_des, qd_des, qdd_des, any
 *                              joint, rad·) from one cycle to the next while ACTIVE and outside
 *                              the program (holds, online moves, stops; N such cycle pairs)
 * Exit status 0 when the log could be read to its end, 1 otherwise.
 */
#define _GNU_SOURCE
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "irb140_msg_controller_state_t.h"
#include "irb140_msg_exec_status_t.h"
#include "irb140_msg_joint_state_t.h"
#include "irb140_msg_loop_stats_t.h"

#define MAXCH 32
#define MAXTR 256

typedef struct transition {
    int64_t cycle;
    int state;
} transition;

typedef struct result {
    long events;
    int order_ok;
    char last_channel[64];
    char channels[MAXCH][64];
    long channel_count[MAXCH];
    int nch;
    transition tr[MAXTR];
    char tr_name[MAXTR][24];
    int ntr;
    char fault_reason[256];
    int64_t fault_cycle;
    int64_t last_fresh_cycle;
    int max_run_recovered, run_at_fault;
    long cycle_gaps, nonfinite, tau_outside_active;
    long ref_pairs;
    double ref_dq, ref_dqd, ref_dqdd;
    double min_window_rate;
    int have_final;
    int64_t overruns, frames_lost, frames_late, final_cycles;
    double final_seconds;
    char last_state[24];
    int64_t accepted, rejected;
} result;

static int state_at(const result *r, int64_t cycle)
{
    int s = -1;
    for (int k = 0; k < r->ntr; ++k)
        if (r->tr[k].cycle <= cycle) s = r->tr[k].state;
    return s;
}

/* What one read of the log carries from event to event. */
typedef struct pass_state {
    int64_t prev_num, prev_time, prev_cycle;
    int run[6]; /* current run of cycles without each drive's feedback */
} pass_state;

static void count_event(result *r, pass_state *ps, const lcm_eventlog_event_t *ev)
{
    const char *ch = ev->channel;
    r->events++;
    if (ev->eventnum <= ps->prev_num || ev->timestamp < ps->prev_time) r->order_ok = 0;
    ps->prev_num = ev->eventnum;
    ps->prev_time = ev->timestamp;
    snprintf(r->last_channel, sizeof r->last_channel, "%s", ch);
    int k;
    for (k = 0; k < r->nch && strcmp(r->channels[k], ch); ++k) {
    }
    if (k == r->nch && r->nch < MAXCH) snprintf(r->channels[r->nch++], 64, "%s", ch);
    if (k < MAXCH) r->channel_count[k]++;
}

static void on_exec_status(result *r, const lcm_eventlog_event_t *ev)
{
    irb140_msg_exec_status_t st;
    if (irb140_msg_exec_status_t_decode(ev->data, 0, ev->datalen, &st) < 0) return;
    if ((r->ntr == 0 || r->tr[r->ntr - 1].state != st.state) && r->ntr < MAXTR) {
        r->tr[r->ntr].cycle = st.cycles - 1;
        r->tr[r->ntr].state = st.state;
        snprintf(r->tr_name[r->ntr], 24, "%s", st.state_name);
        r->ntr++;
        if (st.state == IRB140_MSG_EXEC_STATUS_T_FAULT && r->fault_cycle < 0) {
            r->fault_cycle = st.cycles - 1;
            snprintf(r->fault_reason, sizeof r->fault_reason, "%s", st.fault_reason);
        }
    }
    snprintf(r->last_state, sizeof r->last_state, "%s", st.state_name);
    r->accepted = st.commands_accepted;
    r->rejected = st.commands_rejected;
    irb140_msg_exec_status_t_decode_cleanup(&st);
}

static void on_loop_stats(result *r, const lcm_eventlog_event_t *ev)
{
    irb140_msg_loop_stats_t ls;
    if (irb140_msg_loop_stats_t_decode(ev->data, 0, ev->datalen, &ls) < 0) return;
    if (ls.since_start) {
        r->have_final = 1;
        r->overruns = ls.overruns;
        r->frames_lost = ls.frames_lost;
        r->frames_late = ls.frames_late;
        r->final_cycles = ls.compute.count;
        r->final_seconds = ls.window_s;
    } else if (ls.window_s > 0.05 && ls.wakeup.count > 0) {
        double rate = (double)ls.wakeup.count / ls.window_s;
        if (r->min_window_rate < 0 || rate < r->min_window_rate) r->min_window_rate = rate;
    }
    irb140_msg_loop_stats_t_decode_cleanup(&ls);
}

/* Runs of cycles without a drive's feedback, up to the fault. */
static void track_missing_runs(result *r, pass_state *ps, const irb140_msg_joint_state_t *js, int i)
{
    if (r->fault_cycle >= 0 && js->cycle > r->fault_cycle) return;
    if (!js->fresh[i]) {
        ps->run[i]++;
    } else {
        if (ps->run[i] > r->max_run_recovered && (r->fault_cycle < 0 || js->cycle < r->fault_cycle))
            r->max_run_recovered = ps->run[i];
        ps->run[i] = 0;
    }
    if (js->cycle == r->fault_cycle && ps->run[i] > r->run_at_fault) r->run_at_fault = ps->run[i];
}

static void on_joint_state(result *r, pass_state *ps, const lcm_eventlog_event_t *ev)
{
    irb140_msg_joint_state_t js;
    if (irb140_msg_joint_state_t_decode(ev->data, 0, ev->datalen, &js) < 0) return;
    if (ps->prev_cycle >= 0 && js.cycle != ps->prev_cycle + 1) r->cycle_gaps += js.cycle - ps->prev_cycle - 1;
    ps->prev_cycle = js.cycle;
    int all = 1;
    for (int i = 0; i < 6; ++i) {
        if (!isfinite(js.q[i]) || !isfinite(js.qd[i]) || !isfinite(js.torque[i])) r->nonfinite++;
        if (!js.fresh[i]) all = 0;
        track_missing_runs(r, ps, &js, i);
    }
    if (all && (r->fault_cycle < 0 || js.cycle < r->fault_cycle)) r->last_fresh_cycle = js.cycle;
}

/* The reference's step from the previous cycle's record, outside the program while ACTIVE. */
static void reference_step(result *r, const irb140_msg_controller_state_t *cs)
{
    static irb140_msg_controller_state_t prev;
    static int have;
    const int active = IRB140_MSG_EXEC_STATUS_T_ACTIVE;
    if (have && cs->cycle == prev.cycle + 1 && prev.move_index < 0 && cs->move_index < 0 &&
        state_at(r, prev.cycle) == active && state_at(r, cs->cycle) == active) {
        r->ref_pairs++;
        for (int i = 0; i < 6; ++i) {
            r->ref_dq = fmax(r->ref_dq, fabs(cs->q_des[i] - prev.q_des[i]));
            r->ref_dqd = fmax(r->ref_dqd, fabs(cs->qd_des[i] - prev.qd_des[i]));
            r->ref_dqdd = fmax(r->ref_dqdd, fabs(cs->qdd_des[i] - prev.qdd_des[i]));
        }
    }
    prev = *cs;
    have = 1;
}

static void on_controller_state(result *r, const lcm_eventlog_event_t *ev)
{
    irb140_msg_controller_state_t cs;
    if (irb140_msg_controller_state_t_decode(ev->data, 0, ev->datalen, &cs) < 0) return;
    reference_step(r, &cs);
    int nonzero = 0;
    for (int i = 0; i < 6; ++i) {
        if (!isfinite(cs.tau_cmd[i]) || !isfinite(cs.tau_raw[i])) r->nonfinite++;
        if (cs.tau_cmd[i] != 0.0) nonzero = 1;
    }
    const int s = state_at(r, cs.cycle);
    if (nonzero && s >= 0 && s != IRB140_MSG_EXEC_STATUS_T_ACTIVE) r->tau_outside_active++;
}

/* pass 0: channels, states, stats; pass 1: per-cycle checks against the transitions */
static int pass(const char *path, int which, result *r, long *size_read)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (!log) return -1;
    pass_state ps = {-1, 0, -1, {0}};
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        const char *ch = ev->channel;
        if (which == 0) {
            count_event(r, &ps, ev);
            if (!strcmp(ch, "IRB140_EXEC_STATUS")) on_exec_status(r, ev);
            else if (!strcmp(ch, "IRB140_LOOP_STATS")) on_loop_stats(r, ev);
        } else {
            if (!strcmp(ch, "IRB140_JOINT_STATE")) on_joint_state(r, &ps, ev);
            else if (!strcmp(ch, "IRB140_CONTROLLER_STATE")) on_controller_state(r, ev);
        }
        lcm_eventlog_free_event(ev);
    }
    *size_read = ftell(log->f);
    lcm_eventlog_destroy(log);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: check_log FILE.lcm\n");
        return 2;
    }
    static result r;
    memset(&r, 0, sizeof r);
    r.order_ok = 1;
    r.fault_cycle = -1;
    r.last_fresh_cycle = -1;
    r.min_window_rate = -1;
    long read0 = 0, read1 = 0;
    if (pass(argv[1], 0, &r, &read0) || pass(argv[1], 1, &r, &read1)) {
        fprintf(stderr, "check_log: cannot open %s\n", argv[1]);
        return 1;
    }
    struct stat sb;
    const int complete = stat(argv[1], &sb) == 0 && (long)sb.st_size == read0 && r.events > 0;
    printf("events %ld\ncomplete %d\norder_ok %d\nlast_channel %s\n", r.events, complete, r.order_ok, r.last_channel);
    for (int k = 0; k < r.nch; ++k) printf("channel %s %ld\n", r.channels[k], r.channel_count[k]);
    printf("states ");
    for (int k = 0; k < r.ntr; ++k) printf("%s%s", k ? ">" : "", r.tr_name[k]);
    printf("\nfault_reason %s\nfault_cycle %lld\nlast_fresh_cycle %lld\nfault_after %lld\n", r.fault_reason,
           (long long)r.fault_cycle, (long long)r.last_fresh_cycle,
           (long long)(r.fault_cycle >= 0 ? r.fault_cycle - r.last_fresh_cycle : -1));
    printf("max_run_recovered %d\nrun_at_fault %d\ncycle_gaps %ld\nnonfinite %ld\ntau_outside_active %ld\n",
           r.max_run_recovered, r.run_at_fault, r.cycle_gaps, r.nonfinite, r.tau_outside_active);
    printf("min_window_rate %.1f\n", r.min_window_rate);
    if (r.have_final)
        printf("final_stats overruns %lld frames_lost %lld frames_late %lld cycles %lld seconds %.3f\n",
               (long long)r.overruns, (long long)r.frames_lost, (long long)r.frames_late, (long long)r.final_cycles,
               r.final_seconds);
    printf("last_status %s accepted %lld rejected %lld\n", r.last_state, (long long)r.accepted, (long long)r.rejected);
    printf("offprogram_ref_step cycles %ld dq %.6g dqd %.6g dqdd %.6g\n", r.ref_pairs, r.ref_dq, r.ref_dqd, r.ref_dqdd);
    return complete ? 0 : 1;
}
