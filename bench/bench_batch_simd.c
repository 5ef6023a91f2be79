/*
 * Batched forms against the single forms: ns per state of FK, RNEA, CRBA and ABA over N = 1024
 * random states (joint ranges, |q̇| < 2 rad/s, |q̈| < 5 rad/s²), as a loop of N single calls,
 * as one irb140_*_batch call on the generic kernel and on the AVX2 kernel (when the CPU has
 * it). The three run in interleaved rounds (single, generic, AVX2, single, ...) so that a
 * shared machine's load falls on all of them alike; medians and minima over the rounds (the
 * ratio of the minima is the quieter figure on a loaded machine).
 * Run pinned: taskset -c 1 build/bench/bench-batch-simd [rounds]
 */
#include <stdio.h>
#include <stdlib.h>
#include "benchutil.h"
#include "irb140/irb140.h"

#define N 1024
#define MAX_ROUNDS 1001

static double q[N * 6], qd[N * 6], qdd[N * 6], tau[N * 6], out[N * 36];
static irb140_transform tool[N];
static int status[N];

static double uniform(unsigned long long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One pass over the N states of function fn: way 0 single calls, else batched on `w`. */
static double pass_ns(int fn, int way, const irb140_model *m, irb140_data *d, irb140_batch_data *w)
{
    const double t0 = bench_now_ns();
    if (way == 0) {
        for (int k = 0; k < N; ++k) {
            const int o = 6 * k;
            if (fn == 0) irb140_fk(m, d, q + o, &tool[k]);
            else if (fn == 1) irb140_rnea(m, d, q + o, qd + o, qdd + o, out + o);
            else if (fn == 2) irb140_crba(m, d, q + o, out + 36 * k);
            else irb140_aba(m, d, q + o, qd + o, tau + o, out + o);
        }
    } else {
        if (fn == 0) irb140_fk_batch(m, w, N, q, tool, status);
        else if (fn == 1) irb140_rnea_batch(m, w, N, q, qd, qdd, out, status);
        else if (fn == 2) irb140_crba_batch(m, w, N, q, out, status);
        else irb140_aba_batch(m, w, N, q, qd, tau, out, status);
    }
    const double t = (bench_now_ns() - t0) / N;
    bench_sink(out[N / 2] + tool[N / 3].p[0]);
    return t;
}

int main(int argc, char **argv)
{
    int rounds = argc > 1 ? atoi(argv[1]) : 201;
    if (rounds < 1 || rounds > MAX_ROUNDS) rounds = 201;
    static irb140_model m;
    static irb140_data d;
    static irb140_batch_data w[3]; /* [1] generic, [2] AVX2 */
    irb140_model_reference(&m);
    irb140_data_init(&d);
    irb140_batch_data_init(&w[1]);
    irb140_batch_data_init(&w[2]);
    w[1].path = IRB140_BATCH_GENERIC;
    w[2].path = IRB140_BATCH_AVX2;
    const int ways = irb140_batch_path_used(&w[2]) == IRB140_BATCH_AVX2 ? 3 : 2;
    unsigned long long s = 42;
    for (int k = 0; k < N; ++k)
        for (int j = 0; j < 6; ++j) {
            q[6 * k + j] = uniform(&s, m.link[j].q_min, m.link[j].q_max);
            qd[6 * k + j] = uniform(&s, -2, 2);
            qdd[6 * k + j] = uniform(&s, -5, 5);
        }
    irb140_rnea_batch(&m, &w[1], N, q, qd, qdd, tau, NULL);

    static double t[4][3][MAX_ROUNDS];
    for (int r = 0; r < rounds; ++r)
        for (int fn = 0; fn < 4; ++fn)
            for (int way = 0; way < ways; ++way) t[fn][way][r] = pass_ns(fn, way, &m, &d, &w[way]);

    bench_print_machine();
    printf("N = %d states per call, ns per state: median (min) of %d interleaved rounds\n", N, rounds);
    printf("%-6s %16s %16s %16s %9s %9s %9s\n", "", "single", "generic", "avx2", "x generic", "x avx2",
           "min/min");
    const char *names[4] = {"fk", "rnea", "crba", "aba"};
    for (int fn = 0; fn < 4; ++fn) {
        double med[3] = {0, 0, 0}, lo[3] = {0, 0, 0};
        for (int way = 0; way < ways; ++way) {
            qsort(t[fn][way], (size_t)rounds, sizeof(double), cmp);
            med[way] = t[fn][way][rounds / 2];
            lo[way] = t[fn][way][0];
        }
        printf("%-6s %8.1f (%5.1f) %8.1f (%5.1f) ", names[fn], med[0], lo[0], med[1], lo[1]);
        if (ways == 3)
            printf("%8.1f (%5.1f) %8.2fx %8.2fx %8.2fx\n", med[2], lo[2], med[0] / med[1], med[0] / med[2],
                   lo[0] / lo[2]);
        else printf("%16s %8.2fx %9s %9s\n", "-", med[0] / med[1], "-", "-");
    }
    return 0;
}
