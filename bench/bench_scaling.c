/*
 * Batch cost of identification-style passes as the number of samples grows: RNEA, CRBA and
 * the regressor over N samples (N = 1 000 ... 120 000; 60 000 = 60 s of 1 kHz data), the
 * regressor written into one stacked 6N × 78 matrix (the memory a batch least-squares needs),
 * and the regressor with streaming normal equations YᵀY, Yᵀτ (upper triangle, 78 × 78), the
 * allocation-free way. Samples are random states (bench-core's distribution), allocated once.
 * Each pass is repeated 5 times: median, min and max of the whole pass, and ns per sample.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "benchutil.h"
#include "irb140/irb140.h"

#define NC IRB140_REGRESSOR_COLS(6)
#define REPEATS 5

static irb140_model model;
static irb140_data data;
static double *Q, *QD, *QDD, *TAU, *YS;
static double YtY[NC * NC], Ytt[NC];
static int nsamples;

static double uniform(unsigned long long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static void pass_rnea(void *ctx, int k)
{
    (void)ctx; (void)k;
    double t[6], acc = 0.0;
    for (int i = 0; i < nsamples; ++i) {
        irb140_rnea(&model, &data, Q + 6 * i, QD + 6 * i, QDD + 6 * i, t);
        acc += t[1];
    }
    bench_sink(acc);
}
static void pass_crba(void *ctx, int k)
{
    (void)ctx; (void)k;
    double M[36], acc = 0.0;
    for (int i = 0; i < nsamples; ++i) {
        irb140_crba(&model, &data, Q + 6 * i, M);
        acc += M[7];
    }
    bench_sink(acc);
}
static void pass_regressor(void *ctx, int k)
{
    (void)ctx; (void)k;
    double Y[6 * NC], acc = 0.0;
    for (int i = 0; i < nsamples; ++i) {
        irb140_regressor(&model, &data, Q + 6 * i, QD + 6 * i, QDD + 6 * i, Y);
        acc += Y[100];
    }
    bench_sink(acc);
}
static void pass_stacked(void *ctx, int k)
{
    (void)ctx; (void)k;
    for (int i = 0; i < nsamples; ++i)
        irb140_regressor(&model, &data, Q + 6 * i, QD + 6 * i, QDD + 6 * i, YS + (size_t)i * 6 * NC);
    bench_sink(YS[(size_t)(nsamples - 1) * 6 * NC + 100]);
}
static void pass_normal(void *ctx, int k)
{
    (void)ctx; (void)k;
    double Y[6 * NC];
    memset(YtY, 0, sizeof YtY);
    memset(Ytt, 0, sizeof Ytt);
    for (int i = 0; i < nsamples; ++i) {
        irb140_regressor(&model, &data, Q + 6 * i, QD + 6 * i, QDD + 6 * i, Y);
        const double *t = TAU + 6 * i;
        for (int r = 0; r < 6; ++r) {
            const double *y = Y + r * NC;
            for (int a = 0; a < NC; ++a) {
                const double ya = y[a];
                if (ya == 0.0) continue; /* the regressor is sparse (upper block triangular) */
                Ytt[a] += ya * t[r];
                double *row = YtY + a * NC;
                for (int b = a; b < NC; ++b) row[b] += ya * y[b];
            }
        }
    }
    bench_sink(YtY[NC + 1] + Ytt[3]);
}

int main(void)
{
    static const int sizes[] = {1000, 10000, 60000, 120000};
    const int nmax = 120000, nstack = 60000;
    irb140_model_reference(&model);
    Q = malloc(sizeof(double) * 6 * nmax);
    QD = malloc(sizeof(double) * 6 * nmax);
    QDD = malloc(sizeof(double) * 6 * nmax);
    TAU = malloc(sizeof(double) * 6 * nmax);
    YS = malloc(sizeof(double) * 6 * NC * (size_t)nstack);
    if (!Q || !QD || !QDD || !TAU || !YS) {
        perror("malloc");
        return 1;
    }
    unsigned long long s = 42;
    for (int i = 0; i < nmax; ++i) {
        for (int j = 0; j < 6; ++j) {
            Q[6 * i + j] = uniform(&s, model.link[j].q_min, model.link[j].q_max);
            QD[6 * i + j] = uniform(&s, -2, 2);
            QDD[6 * i + j] = uniform(&s, -5, 5);
        }
        irb140_rnea(&model, &data, Q + 6 * i, QD + 6 * i, QDD + 6 * i, TAU + 6 * i);
    }
    memset(YS, 0, sizeof(double) * 6 * NC * (size_t)nstack); /* touch the pages once */
    bench_print_machine();
    printf("\nBatch cost vs number of samples (whole pass, %d repeats; per sample in brackets)\n", REPEATS);
    printf("%-34s %9s %12s %12s %12s %12s\n", "pass", "samples", "median [ms]", "min [ms]", "max [ms]",
           "[ns/sample]");
    const struct {
        const char *name;
        void (*fn)(void *, int);
        int max_n;
    } rows[] = {
        {"RNEA", pass_rnea, nmax},
        {"CRBA M(q)", pass_crba, nmax},
        {"regressor 6x78", pass_regressor, nmax},
        {"regressor stacked 6N x 78", pass_stacked, nstack},
        {"regressor + normal equations", pass_normal, nmax},
    };
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; ++r) {
        for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; ++z) {
            if (sizes[z] > rows[r].max_n) continue;
            nsamples = sizes[z];
            bench_stats st = bench_run(rows[r].fn, NULL, 1, REPEATS);
            printf("%-34s %9d %12.3f %12.3f %12.3f %12.1f\n", rows[r].name, nsamples, st.median_ns * 1e-6,
                   st.min_ns * 1e-6, st.max_ns * 1e-6, st.median_ns / nsamples);
        }
    }
    printf("(stacked regressor of %d samples: %.0f MiB)\n", nstack, 6.0 * NC * nstack * 8 / 1048576.0);
    free(Q); free(QD); free(QDD); free(TAU); free(YS);
    return 0;
}
