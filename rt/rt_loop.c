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
    if (drive_bus_now_ns() < t_ns - early_ns) sleep_until(t_ns - early_ns);
    while (drive_bus_now_ns() < t_ns) cpu_relax();
}

void loop_window_reset(loop_window *w)
{
    timing_stats_reset(&w->period_jitter);
    timing_stats_reset(&w->wakeup);
    timing_stats_reset(&w->compute);
    timing_stats_reset(&w->io_wait);
    w->overruns = w->skipped = w->cycles = 0;
    w->seconds = 0.0;
}

void loop_window_merge(loop_window *into, const loop_window *w)
{
    timing_stats_merge(&into->period_jitter, &w->period_jitter);
    timing_stats_merge(&into->wakeup, &w->wakeup);
    timing_stats_merge(&into->compute, &w->compute);
    timing_stats_merge(&into->io_wait, &w->io_wait);
    into->overruns += w->overruns;
    into->skipped += w->skipped;
    into->cycles += w->cycles;
    into->seconds += w->seconds;
}

const loop_window *rt_loop_last_window(const rt_loop *loop, int64_t *seq)
{
    int64_t s = __atomic_load_n(&loop->seq, __ATOMIC_ACQUIRE);
    if (seq) *seq = s;
    return &loop->window[s & 1];
}

/* The scripted commands of --activate / --start, issued from inside the loop. */
static void auto_commands(rt_loop *loop)
{
    executive *ex = loop->ex;
    exec_command cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.seq = -1;
    if (loop->auto_activate && ex->lc.state == LC_INACTIVE && ex->cycle > 2) {
        int ready = 1;
        for (int i = 0; i < ex->model->dof; ++i)
            if (!ex->bus->joint[i].fresh) ready = 0;
        if (ready) {
            cmd.kind = EXEC_CMD_ACTIVATE;
            exec_apply_command(ex, &cmd);
            loop->auto_activate = 0;
        }
        return;
    }
    if (loop->auto_start && !loop->auto_activate && ex->lc.state == LC_ACTIVE && !ex->enabling &&
        !ex->move_to_start && !ex->lc.running) {
        double far = 0.0;
        for (int i = 0; i < ex->model->dof; ++i)
            far = fmax(far, fabs(ex->bus->joint[i].q - ex->traj->seg[0].q0[i]));
        cmd.kind = far > ex->p.start_tolerance ? EXEC_CMD_MOVE_TO_START : EXEC_CMD_START;
        exec_apply_command(ex, &cmd);
        if (cmd.kind == EXEC_CMD_START) loop->auto_start = 0;
    }
}

int rt_loop_run(rt_loop *loop)
{
    executive *ex = loop->ex;
    const int64_t period = (int64_t)llround(1e9 / ex->p.rate_hz);
    if (loop->window_s <= 0.0) loop->window_s = 1.0;
    loop_window_reset(&loop->total);
    loop_window_reset(&loop->window[0]);
    loop_window_reset(&loop->window[1]);
    loop_window *w = &loop->window[(loop->seq + 1) & 1];

    const int64_t t_start = drive_bus_now_ns();
    int64_t next = t_start + period, prev_wake = 0, window_start = t_start;
    int disable_cycles = -1; /* >= 0: counting down the cycles that carry the disable */
    int done_hold = 0;
    int rc = 0;
    for (;;) {
        if (!ex->p.lockstep) wake_at(next, loop->wake_early_ns);
        const int64_t wake = drive_bus_now_ns();
        if (!ex->p.lockstep) {
            timing_stats_add(&w->wakeup, (double)(wake - next) / 1e3);
            if (prev_wake) timing_stats_add(&w->period_jitter, fabs((double)(wake - prev_wake - period)) / 1e3);
        }
        prev_wake = wake;
        const int64_t deadline = ex->p.lockstep ? wake + (int64_t)ex->p.lockstep_timeout_us * 1000
                                                : next + (int64_t)(ex->p.feedback_fraction * (double)period);
        int64_t io = 0, compute = 0;
        const int move_before = ex->rec.move; /* the move a stall that ends in this cycle hit */
        int fresh = exec_cycle(ex, deadline, &io, &compute);
        if (fresh < 0) {
            rc = fresh;
            break;
        }
        timing_stats_add(&w->io_wait, (double)io / 1e3);
        timing_stats_add(&w->compute, (double)compute / 1e3);
        w->cycles++;

        const int64_t end = drive_bus_now_ns();
        if (!ex->p.lockstep) {
            /* a stall: this cycle woke up, or ended, three quarters of a period or more past its
               deadline (the plant has then integrated the next period: docs/plant.md) */
            const int64_t held = (wake - next > end - next - period) ? wake - next : end - next - period;
            if (held * 4 >= 3 * period) exec_note_stall(ex, (double)held / 1e9, move_before);
            next += period;
            if (end > next) {
                /* overrun: skip to the first deadline still ahead */
                w->overruns++;
                int64_t behind = (end - next) / period + 1;
                w->skipped += behind;
                next += behind * period;
                exec_skip_cycles(ex, behind);
            }
        }
        auto_commands(loop);

        /* windows of statistics for the publisher */
        const double elapsed_window = (double)(end - window_start) / 1e9;
        if (elapsed_window >= loop->window_s) {
            w->seconds = elapsed_window;
            loop_window_merge(&loop->total, w);
            __atomic_store_n(&loop->seq, loop->seq + 1, __ATOMIC_RELEASE);
            w = &loop->window[(loop->seq + 1) & 1];
            loop_window_reset(w);
            window_start = end;
        }

        /* stopping: carry the disable to the drives for a few cycles, then leave */
        if (disable_cycles < 0) {
            /* lockstep: simulated time, so that a run is the same on any machine */
            const double run_s = ex->p.lockstep ? (double)ex->cycle / ex->p.rate_hz : (double)(end - t_start) / 1e9;
            int want_stop = loop->stop || loop->shutdown_requested ||
                            (loop->duration_s > 0.0 && run_s >= loop->duration_s);
            if (loop->exit_when_done && ex->moves_done > 0 && ++done_hold > (int)(0.2 * ex->p.rate_hz)) want_stop = 1;
            if (loop->exit_when_done && ex->lc.state == LC_FAULT) want_stop = 1;
            if (want_stop) {
                exec_request_disable(ex);
                disable_cycles = 5;
            }
        } else if (disable_cycles-- == 0) {
            break;
        }
    }
    w->seconds = (double)(drive_bus_now_ns() - window_start) / 1e9;
    loop_window_merge(&loop->total, w);
    loop->exit_status = ex->lc.state == LC_FAULT ? 1 : 0;
    return rc;
}
