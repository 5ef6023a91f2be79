/* Benchmark helpers: monotonic clock, medians over repeated batches, a printed table. */
#ifndef IRB140_BENCHUTIL_H
#define IRB140_BENCHUTIL_H

#include <stdint.h>

double bench_now_ns(void);

typedef struct bench_stats {
    double median_ns;
    double min_ns;
    double max_ns;
} bench_stats;

/*
 * Call fn(ctx, k) for k = 0..calls-1 in `batches` timed batches; per-call time of each batch,
 * then median/min/max over batches. fn should use a result (bench_sink) so nothing is optimised away.
 */
bench_stats bench_run(void (*fn)(void *ctx, int k), void *ctx, int calls, int batches);

/* Accumulate into a global the compiler cannot drop. */
void bench_sink(double x);

/* Header and rows: "name  median  min  max  target  verdict". target <= 0: no target. */
void bench_print_header(const char *title);
void bench_print_row(const char *name, bench_stats s, double target_ns);

/* Machine line: CPU model, cores, kernel, date. */
void bench_print_machine(void);

#endif
