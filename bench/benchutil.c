#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/utsname.h>
#include <unistd.h>
#include "benchutil.h"

static volatile double sink;

void bench_sink(double x) { sink += x; }

double bench_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

bench_stats bench_run(void (*fn)(void *ctx, int k), void *ctx, int calls, int batches)
{
    double *t = malloc(sizeof(double) * (size_t)batches);
    bench_stats s = {0, 0, 0};
    if (!t) return s;
    for (int k = 0; k < calls; ++k) fn(ctx, k); /* warm-up */
    for (int b = 0; b < batches; ++b) {
        double t0 = bench_now_ns();
        for (int k = 0; k < calls; ++k) fn(ctx, k);
        t[b] = (bench_now_ns() - t0) / calls;
    }
    qsort(t, (size_t)batches, sizeof *t, cmp_double);
    s.median_ns = batches % 2 ? t[batches / 2] : 0.5 * (t[batches / 2 - 1] + t[batches / 2]);
    s.min_ns = t[0];
    s.max_ns = t[batches - 1];
    free(t);
    return s;
}

void bench_print_header(const char *title)
{
    printf("\n%s\n", title);
    printf("%-34s %10s %10s %10s %10s  %s\n", "function", "median", "min", "max", "target", "");
    printf("%-34s %10s %10s %10s %10s\n", "", "[ns]", "[ns]", "[ns]", "[ns]");
}

void bench_print_row(const char *name, bench_stats s, double target_ns)
{
    if (target_ns > 0)
        printf("%-34s %10.1f %10.1f %10.1f %10.0f  %s\n", name, s.median_ns, s.min_ns, s.max_ns,
               target_ns, s.median_ns <= target_ns ? "met" : "MISSED");
    else
        printf("%-34s %10.1f %10.1f %10.1f %10s\n", name, s.median_ns, s.min_ns, s.max_ns, "-");
}

void bench_print_machine(void)
{
    char model[256] = "unknown CPU";
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (f) {
        char line[512];
        while (fgets(line, sizeof line, f)) {
            if (strncmp(line, "model name", 10) == 0) {
                char *c = strchr(line, ':');
                if (c) {
                    snprintf(model, sizeof model, "%s", c + 2);
                    model[strcspn(model, "\n")] = 0;
                }
                break;
            }
        }
        fclose(f);
    }
    struct utsname u;
    uname(&u);
    time_t now = time(NULL);
    char date[64];
    strftime(date, sizeof date, "%Y-%m-%d", gmtime(&now));
    printf("machine: %s, %ld cores, %s %s, %s\n", model, sysconf(_SC_NPROCESSORS_ONLN), u.sysname,
           u.release, date);
}
