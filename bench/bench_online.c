/*
 * Online jerk-limited joint moves (irb140_online_move, Ruckig class), reference IRB 140:
 *   plan   setup of a synchronised 6-joint move from a random moving state (|v0| < v_max,
 *          |a0| < a_max) to a random target at rest: per-joint optimum + synchronisation;
 *   eval   the per-cycle sample of all 6 joints (p, v, a) at a random instant of the move:
 *          the cost the executive pays every control cycle (goal: <= 1 µs);
 *   the slowest plan of the moves (best of 5 each).
 * Limits as the executive's online moves at full scale: v_max = qd_max, a_max = qdd_max,
 * j_max = 10·a_max. 256 random moves; median/min/max over batches.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "benchutil.h"
#include "irb140/irb140.h"

#define MOVES 256
#define MASK (MOVES - 1)

typedef struct ctx {
    irb140_online_limits lim[6];
    double p0[MOVES][6], v0[MOVES][6], a0[MOVES][6], pf[MOVES][6], t[MOVES];
    irb140_online_move move[MOVES];
} ctx;

static double uniform(unsigned long long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static void b_plan(void *p, int k)
{
    ctx *c = p;
    irb140_online_move m;
    const int i = k & MASK;
    irb140_online_move_plan(&m, 6, c->p0[i], c->v0[i], c->a0[i], c->pf[i], c->lim, NULL);
    bench_sink(m.T);
}

static void b_eval(void *p, int k)
{
    ctx *c = p;
    double q[6], qd[6], qdd[6];
    const int i = k & MASK;
    irb140_online_move_eval(&c->move[i], c->t[i], q, qd, qdd);
    bench_sink(q[0] + qd[5] + qdd[3]);
}

static void random_move(ctx *c, const irb140_model *m, int i, unsigned long long *s)
{
    for (int j = 0; j < 6; ++j) {
        const irb140_online_limits *l = &c->lim[j];
        double v, a;
        do { /* a state the limits admit: the velocity need not pass v_max */
            v = uniform(s, -l->v_max, l->v_max);
            a = uniform(s, -l->a_max, l->a_max);
        } while (fabs(v + a * fabs(a) / (2 * l->j_max)) > l->v_max);
        c->p0[i][j] = uniform(s, m->link[j].q_min, m->link[j].q_max);
        c->pf[i][j] = uniform(s, m->link[j].q_min, m->link[j].q_max);
        c->v0[i][j] = v;
        c->a0[i][j] = a;
    }
}

int main(void)
{
    ctx *c = calloc(1, sizeof *c);
    if (!c) {
        perror("calloc");
        return 1;
    }
    irb140_model m;
    irb140_model_reference(&m);
    for (int j = 0; j < 6; ++j)
        c->lim[j] = (irb140_online_limits){m.link[j].qd_max, m.link[j].qdd_max, 10.0 * m.link[j].qdd_max};
    unsigned long long s = 18;
    double T = 0;
    for (int i = 0; i < MOVES; ++i) {
        random_move(c, &m, i, &s);
        if (irb140_online_move_plan(&c->move[i], 6, c->p0[i], c->v0[i], c->a0[i], c->pf[i], c->lim, NULL) != 0) {
            fprintf(stderr, "bench-online: move %d refused\n", i);
            return 1;
        }
        c->t[i] = uniform(&s, 0, c->move[i].T);
        T += c->move[i].T;
    }
    bench_print_machine();
    printf("moves: %d random 6-joint moves from moving states, mean duration %.3f s\n", MOVES, T / MOVES);
    bench_print_header("Online jerk-limited moves, 6 joints, ns per call");
    bench_print_row("plan (setup, synchronised)", bench_run(b_plan, c, 256, 21), 0);
    bench_print_row("eval (per cycle, p v a)", bench_run(b_eval, c, 10000, 51), 1000);
    /* the slowest plan of the moves: each move's best of 5 (a rare joint needs the two-ramp
       synchronisation, a scan inside a scan) */
    double worst = 0.0;
    int worst_at = 0;
    for (int i = 0; i < MOVES; ++i) {
        double best = 1e30;
        for (int r = 0; r < 5; ++r) {
            const double t0 = bench_now_ns();
            b_plan(c, i);
            best = fmin(best, bench_now_ns() - t0);
        }
        if (best > worst) worst = best, worst_at = i;
    }
    printf("slowest plan of the %d moves: %.0f ns (move %d, best of 5)\n", MOVES, worst, worst_at);
    free(c);
    return 0;
}
