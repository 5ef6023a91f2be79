#include <math.h>
#include "rt_summary.h"
#include "drive_bus_canopen.h"

void rt_summary_print_second(FILE *out, const rt_executive *ex, const rt_loop_window *w)
{
    fprintf(out, "t %6.1f s  %-10s %s  cycles %5lld  wake p99 %6.1f us  io p99 %6.1f us  compute p99 %6.1f us  "
                 "overruns %lld  lost %llu\n",
            ex->cycle / ex->p.rate_hz, rt_lifecycle_state_name(ex->lc.state), ex->lc.running ? "running" : "holding",
            (long long)w->cycles, rt_timing_stats_percentile(&w->wakeup, 0.99), rt_timing_stats_percentile(&w->io_wait, 0.99),
            rt_timing_stats_percentile(&w->compute, 0.99), (long long)w->overruns,
            (unsigned long long)ex->bus->count.frames_lost);
    fflush(out);
}

static void move_row(FILE *out, int move, const char *name, const irb140_account_stats *s)
{
    fprintf(out, "%-4d %-22s %10.3f %10.3f %10.4f  %7.2f %7.2f %7.2f %7.3f %7.3f %7.3f %9.3f\n", move + 1, name,
            s->pos_max * 1e6, s->pos_rms * 1e6, s->ori_max * 1e3, s->tau_peak[0], s->tau_peak[1], s->tau_peak[2],
            s->tau_peak[3], s->tau_peak[4], s->tau_peak[5], s->energy);
}

/* The moves that stalls held up: their errors are the machine's. */
static void stalled_moves(FILE *out, const rt_executive *ex)
{
    const irb140_trajectory *tr = ex->traj;
    for (int k = 0, shown = -1; k < tr->count; ++k) {
        const int mv = tr->seg[k].move;
        if (mv == shown || mv < 0 || mv >= RT_EXEC_MAX_MOVES || !ex->move_stalls[mv].count) continue;
        shown = mv;
        fprintf(out, "STALL in move %d \"%s\": the loop was held up to %.1f ms (%d stalls): its errors are the "
                     "machine's, not the controller's\n",
                mv + 1, tr->seg[k].name, ex->move_stalls[mv].longest * 1e3, ex->move_stalls[mv].count);
    }
}

void rt_summary_print_moves(FILE *out, const rt_executive *ex)
{
    const irb140_trajectory *tr = ex->traj;
    const int n = ex->model->dof;
    fprintf(out, "\nPer move (%s):\n", ex->moves_done ? "program completed" : "program NOT completed");
    fprintf(out, "%-4s %-22s %10s %10s %10s  %-47s %9s\n", "move", "name", "max [um]", "rms [um]", "ori [mrad]",
           "peak |tau| j1..j6 [N*m]", "energy [J]");
    int last_move = -1;
    for (int k = 0; k < tr->count; ++k) {
        const int mv = tr->seg[k].move;
        if (mv == last_move || mv < 0 || mv >= ex->account.rows) continue;
        last_move = mv;
        irb140_account_stats s = ex->move_stats[mv];
        if (s.samples == 0) continue;
        irb140_account_stats_finish(&s, n);
        move_row(out, mv, tr->seg[k].name, &s);
    }
    irb140_account_stats all = ex->run_stats;
    irb140_account_stats_finish(&all, n);
    if (all.samples)
        fprintf(out, "%-4s %-22s %10.3f %10.3f %10s  %-47s %9.3f\n", "all", "", all.pos_max * 1e6,
                all.pos_rms * 1e6, "", "", all.energy);
    fprintf(out, "max TCP position error over the program: %.3f um\n", all.pos_max * 1e6);
    if (ex->moves_to_start)
        fprintf(out, "moves to the start: %d (the last %.3f s, an online time-optimal jerk-limited move)\n",
                ex->moves_to_start, ex->mts_duration);
    stalled_moves(out, ex);
}

static void row(FILE *out, const char *name, const rt_timing_stats *s)
{
    fprintf(out, "%-26s %9lld %9.1f %9.1f %9.1f %9.1f %9.1f\n", name, (long long)s->count, s->count ? s->min : 0.0,
            rt_timing_stats_mean(s), rt_timing_stats_percentile(s, 0.99), rt_timing_stats_percentile(s, 0.999),
            s->count ? s->max : 0.0);
}

void rt_summary_print_loop(FILE *out, const rt_executive *ex, const rt_loop_window *t)
{
    fprintf(out, "\nLoop statistics over %.3f s (%lld cycles at %g Hz%s):\n", t->seconds, (long long)t->cycles,
            ex->p.rate_hz, ex->p.lockstep ? ", lockstep" : "");
    fprintf(out, "%-26s %9s %9s %9s %9s %9s %9s\n", "[us]", "count", "min", "mean", "p99", "p99.9", "max");
    row(out, "wake-up latency", &t->wakeup);
    row(out, "period jitter", &t->period_jitter);
    row(out, "I/O (SYNC -> 6 feedback)", &t->io_wait);
    row(out, "compute (update)", &t->compute);
    fprintf(out, "overruns %lld (cycles skipped %lld), feedback frames lost %llu, late %llu, bad %llu, "
                 "unknown id %llu, error frames %llu, send errors %llu, commands accepted %lld rejected %lld\n",
            (long long)t->overruns, (long long)t->skipped, (unsigned long long)ex->bus->count.frames_lost,
            (unsigned long long)ex->bus->count.frames_late, (unsigned long long)ex->bus->count.frames_bad,
            (unsigned long long)ex->bus->count.frames_unknown, (unsigned long long)ex->bus->count.error_frames,
            (unsigned long long)ex->bus->count.send_errors, (long long)ex->commands_accepted,
            (long long)ex->commands_rejected);
    fprintf(out, "feedback duplicates %llu, lockstep timeouts %llu\n",
            (unsigned long long)ex->bus->count.frames_duplicate, (unsigned long long)ex->bus->count.lockstep_timeouts);
    irb140_can_stats cs;
    memset(&cs, 0, sizeof cs);
    if (ex->bus->canopen)
        rt_co_bus_stats(ex->bus, &cs);
    else
        irb140_can_get_stats(ex->bus->bus, &cs);
    if (cs.inject_dropped || cs.inject_delayed || cs.inject_duplicated)
        fprintf(out, "bus fault injection: dropped %llu, delayed %llu, duplicated %llu, held at the end %llu\n",
                (unsigned long long)cs.inject_dropped, (unsigned long long)cs.inject_delayed,
                (unsigned long long)cs.inject_duplicated, (unsigned long long)cs.inject_held);
    const rt_exec_stalls *st = &ex->stalls;
    if (st->count)
        fprintf(out, "loop stalls %ld (3/4 of a period or more past a deadline), longest %.1f ms at t = %.3f s "
                     "(move %d), total %.1f ms\n",
                st->count, st->longest * 1e3, st->longest_at, st->longest_move + 1, st->total * 1e3);
    else
        fprintf(out, "loop stalls 0\n");
    fprintf(out, "final state %s%s%s\n", rt_lifecycle_state_name(ex->lc.state), ex->lc.reason[0] ? ": " : "",
            ex->lc.reason);
}
