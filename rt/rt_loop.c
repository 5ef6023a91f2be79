#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>
#include "rt_loop.h"

static void sleep_until(int64_t t_ns)
{
    struct timespec ts = {(time_t)(t_ns / 1000000000LL), (long)(t_ns % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
    }
}

static inline void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    __asm__ __volatile__("yield");
#endif
}

/* Sleep to `early_ns` before t_ns, then spin to t_ns (clock_gettime is a vDSO call: no system call). */
static void wake_at(int64_t t_ns, int64_t early_ns)
{
    if (early_ns <= 0) {
        sleep_until(t_ns);
        return;
    }
    if (rt_drive_bus_now_ns() < t_ns - early_ns) sleep_until(t_ns - early_ns);
    while (rt_drive_bus_now_ns() < t_ns) cpu_relax();
}

void rt_loop_window_reset(rt_loop_window *w)
{
    rt_timing_stats_reset(&w->period_jitter);
    rt_timing_stats_reset(&w->wakeup);
    rt_timing_stats_reset(&w->compute);
    rt_timing_stats_reset(&w->io_wait);
    w->overruns = w->skipped = w->cycles = 0;
    w->seconds = 0.0;
}

void rt_loop_window_merge(rt_loop_window *into, const rt_loop_window *w)
{
    rt_timing_stats_merge(&into->period_jitter, &w->period_jitter);
    rt_timing_stats_merge(&into->wakeup, &w->wakeup);
    rt_timing_stats_merge(&into->compute, &w->compute);
    rt_timing_stats_merge(&into->io_wait, &w->io_wait);
    into->overruns += w->overruns;
    into->skipped += w->skipped;
    into->cycles += w->cycles;
    into->seconds += w->seconds;
}

const rt_loop_window *rt_loop_last_window(const rt_loop *loop, int64_t *seq)
{
    int64_t s = __atomic_load_n(&loop->seq, __ATOMIC_ACQUIRE);
    if (seq) *seq = s;
    return &loop->window[s & 1];
}

/* The scripted commands of --activate / --start, issued from inside the loop. */
static void auto_commands(rt_loop *loop)
{
    rt_executive *ex = loop->ex;
    rt_exec_command cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.seq = -1;
    if (loop->auto_activate && ex->lc.state == RT_LC_INACTIVE && ex->cycle > 2) {
        int ready = 1;
        for (int i = 0; i < ex->model->dof; ++i)
            if (!ex->bus->joint[i].fresh) ready = 0;
        if (ready) {
            cmd.kind = RT_EXEC_CMD_ACTIVATE;
            rt_exec_apply_command(ex, &cmd);
            loop->auto_activate = 0;
        }
        return;
    }
    if (loop->auto_start && !loop->auto_activate && ex->lc.state == RT_LC_ACTIVE && !ex->enabling &&
        !ex->online && !ex->lc.running) {
        double far = 0.0;
        for (int i = 0; i < ex->model->dof; ++i)
            far = fmax(far, fabs(ex->bus->joint[i].q - ex->traj->seg[0].q0[i]));
        cmd.kind = far > ex->p.start_tolerance ? RT_EXEC_CMD_MOVE_TO_START : RT_EXEC_CMD_START;
        rt_exec_apply_command(ex, &cmd);
        if (cmd.kind == RT_EXEC_CMD_START) loop->auto_start = 0;
    }
}

/* The loop's schedule and its stopping sequence. */
typedef struct loop_clock {
    int64_t period, t_start, next, prev_wake, window_start; /* ns, CLOCK_MONOTONIC */
    int disable_cycles;         /* >= 0: counting down the cycles that carry the disable */
    int done_hold;              /* cycles since the program completed (exit_when_done) */
    rt_loop_window *w;             /* the window being filled */
} loop_clock;

/* Real time: sleep (and spin) to the deadline and measure the wake-up; returns the wake time. */
static int64_t wait_for_deadline(rt_loop *loop, loop_clock *c)
{
    const rt_executive *ex = loop->ex;
    if (!ex->p.lockstep) wake_at(c->next, loop->wake_early_ns);
    const int64_t wake = rt_drive_bus_now_ns();
    if (!ex->p.lockstep) {
        rt_timing_stats_add(&c->w->wakeup, (double)(wake - c->next) / 1e3);
        if (c->prev_wake) rt_timing_stats_add(&c->w->period_jitter, fabs((double)(wake - c->prev_wake - c->period)) / 1e3);
    }
    c->prev_wake = wake;
    return wake;
}

/* Real time: stalls and the overrun policy, from when the cycle woke and ended. */
static void keep_schedule(rt_loop *loop, loop_clock *c, int64_t wake, int64_t end, int move_before)
{
    rt_executive *ex = loop->ex;
    if (ex->p.lockstep) return;
    /* a stall: this cycle woke up, or ended, three quarters of a period or more past its
       deadline (the plant has then integrated the next period: docs/plant.md) */
    const int64_t held = (wake - c->next > end - c->next - c->period) ? wake - c->next : end - c->next - c->period;
    if (held * 4 >= 3 * c->period) rt_exec_note_stall(ex, (double)held / 1e9, move_before);
    c->next += c->period;
    if (end > c->next) {
        /* overrun: skip to the first deadline still ahead */
        c->w->overruns++;
        int64_t behind = (end - c->next) / c->period + 1;
        c->w->skipped += behind;
        c->next += behind * c->period;
        rt_exec_skip_cycles(ex, behind);
    }
}

/* Windows of statistics for the publisher. */
static void publish_window(rt_loop *loop, loop_clock *c, int64_t end)
{
    const double elapsed_window = (double)(end - c->window_start) / 1e9;
    if (elapsed_window < loop->window_s) return;
    c->w->seconds = elapsed_window;
    rt_loop_window_merge(&loop->total, c->w);
    __atomic_store_n(&loop->seq, loop->seq + 1, __ATOMIC_RELEASE);
    c->w = &loop->window[(loop->seq + 1) & 1];
    rt_loop_window_reset(c->w);
    c->window_start = end;
}

/* Stopping: carry the disable to the drives for a few cycles, then leave (returns 1). */
static int stopping(rt_loop *loop, loop_clock *c, int64_t end)
{
    rt_executive *ex = loop->ex;
    if (c->disable_cycles >= 0) return c->disable_cycles-- == 0;
    /* lockstep: simulated time, so that a run is the same on any machine */
    const double run_s = ex->p.lockstep ? (double)ex->cycle / ex->p.rate_hz : (double)(end - c->t_start) / 1e9;
    int want_stop = loop->stop || loop->shutdown_requested || (loop->duration_s > 0.0 && run_s >= loop->duration_s);
    if (loop->exit_when_done && ex->moves_done > 0 && ++c->done_hold > (int)(0.2 * ex->p.rate_hz)) want_stop = 1;
    if (loop->exit_when_done && ex->lc.state == RT_LC_FAULT) want_stop = 1;
    if (want_stop) {
        rt_exec_request_disable(ex);
        c->disable_cycles = 5;
    }
    return 0;
}

int rt_loop_run(rt_loop *loop)
{
    rt_executive *ex = loop->ex;
    if (loop->window_s <= 0.0) loop->window_s = 1.0;
    rt_loop_window_reset(&loop->total);
    rt_loop_window_reset(&loop->window[0]);
    rt_loop_window_reset(&loop->window[1]);
    loop_clock c = {0};
    c.period = (int64_t)llround(1e9 / ex->p.rate_hz);
    c.w = &loop->window[(loop->seq + 1) & 1];
    c.t_start = c.window_start = rt_drive_bus_now_ns();
    c.next = c.t_start + c.period;
    c.disable_cycles = -1;
    int rc = 0;
    for (;;) {
        const int64_t wake = wait_for_deadline(loop, &c);
        const int64_t deadline = ex->p.lockstep ? wake + (int64_t)ex->p.lockstep_timeout_us * 1000
                                                : c.next + (int64_t)(ex->p.feedback_fraction * (double)c.period);
        int64_t io = 0, compute = 0;
        const int move_before = ex->rec.move; /* the move a stall that ends in this cycle hit */
        const int fresh = rt_exec_cycle(ex, deadline, &io, &compute);
        if (fresh < 0) {
            rc = fresh;
            break;
        }
        rt_timing_stats_add(&c.w->io_wait, (double)io / 1e3);
        rt_timing_stats_add(&c.w->compute, (double)compute / 1e3);
        c.w->cycles++;
        const int64_t end = rt_drive_bus_now_ns();
        keep_schedule(loop, &c, wake, end, move_before);
        auto_commands(loop);
        publish_window(loop, &c, end);
        if (stopping(loop, &c, end)) break;
    }
    c.w->seconds = (double)(rt_drive_bus_now_ns() - c.window_start) / 1e9;
    rt_loop_window_merge(&loop->total, c.w);
    loop->exit_status = ex->lc.state == RT_LC_FAULT ? 1 : 0;
    return rc;
}
