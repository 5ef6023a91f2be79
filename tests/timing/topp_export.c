/*
 * irb140-topp-export: the time-optimal timing of a program's moves as JSON, for the check
 * against toppra (tests/timing/test_toppra.py) and the bench (bench/bench_topp.py).
 *
 *   irb140-topp-export PROGRAM.yaml [--grid N] [--margin M] [--repeat K]
 *
 * For every time-optimal segment: the sampled joint path at the grid s_i = i/N (q, q', q''
 * from irb140_timing_path_rows()), the limits the solver used ((1 − M)·the model's), the
 * solver's ṡ_i and duration at f = 1 (TOPP-RA, interpolation), its limit curves (the maximum
 * velocity curve and the top of the controllable sets, as ṡ), the seconds one
 * parameterisation takes (rows + solve, the fastest of K runs; CLOCK_MONOTONIC) and the
 * seconds of its path sampling alone (IK and rates at the grid points, fastest of K). Then the
 * whole program timed by irb140_timing_apply() and verified (trajectory checker, RNEA torque):
 * "verified", its duration and peak torques. Reference model (the thesis' robot).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "irb140/irb140.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void print_array(const char *key, const double *v, int n, int stride, int off)
{
    printf("\"%s\": [", key);
    for (int i = 0; i < n; ++i) printf("%s%.17g", i ? ", " : "", v[(size_t)i * stride + off]);
    printf("]");
}

/* The path's q, q' or q'' (which = 0, 1, 2) as a list of n + 1 rows of dof values. */
static void print_path(const char *key, const double *path, int n, int dof, int which)
{
    printf("\"%s\": [", key);
    for (int i = 0; i <= n; ++i) {
        printf("%s[", i ? ", " : "");
        for (int j = 0; j < dof; ++j) printf("%s%.17g", j ? ", " : "", path[(size_t)i * 3 * dof + which * dof + j]);
        printf("]");
    }
    printf("]");
}

/* One segment: rows and solve `repeat` times (timed), then its JSON object. */
static int segment(const irb140_model *m, irb140_data *d, const irb140_trajectory *tr, int k, int n,
                   double scale, int repeat, double *mem, int first)
{
    irb140_topp_row *row = (irb140_topp_row *)mem;
    double *xmax = mem + (size_t)(n + 1) * IRB140_TIMING_ROWS * 4, *x = xmax + (n + 1);
    double *u = x + (n + 1), *sd = u + n, *t = sd + (n + 1), *path = t + (n + 1);
    double *klo = path + (size_t)(n + 1) * 3 * m->dof, *khi = klo + (n + 1);
    double best = INFINITY;
    for (int r = 0; r < repeat; ++r) {
        const double t0 = now();
        int rc = irb140_timing_path_rows(m, d, tr, k, n, scale, row, xmax, r == 0 ? path : 0);
        if (!rc) rc = irb140_topp_solve(n, 1.0 / n, IRB140_TIMING_ROWS, row, 1, xmax, 0, klo, khi, x, u, 0);
        if (rc) return rc;
        best = fmin(best, now() - t0);
    }
    /* the path's sampling alone (IK, rates), the part toppra is given ready-made */
    double best_path = INFINITY;
    for (int r = 0; r < repeat; ++r) {
        irb140_trajectory_cursor cur;
        irb140_trajectory_point p;
        irb140_trajectory_cursor_reset(&cur);
        const double t0 = now();
        for (int i = 0; i <= n; ++i)
            if (irb140_trajectory_path_sample(tr, m, d, k, (double)i / n, 1.0, 0.0, &cur, &p)) return -1;
        best_path = fmin(best_path, now() - t0);
    }
    int rc = irb140_topp_times(n, 1.0 / n, x, sd, t);
    if (rc) return rc;
    printf("%s{\"name\": \"%s\", \"type\": %d, \"grid\": %d, \"duration\": %.17g, \"seconds\": %.9g, "
           "\"seconds_path\": %.9g,\n  ", first ? "" : ",\n ", tr->seg[k].name, tr->seg[k].type, n, t[n], best,
           best_path);
    print_array("sd", sd, n + 1, 1, 0);
    printf(",\n  ");
    /* the limit curves: the maximum velocity curve and the controllable sets' top, as ṡ */
    for (int i = 0; i <= n; ++i) {
        klo[i] = sqrt(fmax(0.0, irb140_topp_mvc(IRB140_TIMING_ROWS, row + (size_t)i * IRB140_TIMING_ROWS, xmax[i])));
        khi[i] = sqrt(fmax(0.0, khi[i]));
    }
    print_array("sd_mvc", klo, n + 1, 1, 0);
    printf(",\n  ");
    print_array("sd_controllable", khi, n + 1, 1, 0);
    printf(",\n  ");
    print_path("q", path, n, m->dof, 0);
    printf(",\n  ");
    print_path("dq", path, n, m->dof, 1);
    printf(",\n  ");
    print_path("ddq", path, n, m->dof, 2);
    printf("}");
    return 0;
}

static void limits(const irb140_model *m, double scale)
{
    printf("\"scale\": %.17g,\n", scale);
    const char *names[3] = {"qd_max", "qdd_max", "tau_max"};
    for (int w = 0; w < 3; ++w) {
        printf("\"%s\": [", names[w]);
        for (int j = 0; j < m->dof; ++j) {
            const irb140_link *l = &m->link[j];
            const double v = w == 0 ? l->qd_max : w == 1 ? l->qdd_max : l->tau_max;
            printf("%s%.17g", j ? ", " : "", scale * v);
        }
        printf("],\n");
    }
}

/* The whole program through irb140_timing_apply(): verified or the reason. */
static int whole(const irb140_model *m, irb140_data *d, const irb140_program *p, int n, double margin)
{
    irb140_trajectory tr;
    irb140_error err;
    memset(&err, 0, sizeof err);
    int rc = irb140_trajectory_build(m, p, 0, &tr, 0, &err);
    irb140_timing_workspace ws;
    const size_t len = irb140_timing_workspace_doubles(n, tr.pending);
    double *mem = malloc(len * sizeof *mem);
    if (!rc) rc = irb140_timing_workspace_init(&ws, mem, len, n, tr.pending);
    irb140_timing_options o = {n, 0, margin > 0.0 ? margin : -1.0, 1e-3};
    if (!rc) rc = irb140_timing_apply(m, d, &tr, &o, &ws, 0, &err);
    double peak[IRB140_MAX_DOF] = {0};
    if (!rc) rc = irb140_timing_check_torque(m, d, &tr, 1e-3, 1.0, peak, 0, &err);
    printf("\"verified\": %s, \"reason\": \"%s\", \"total_duration\": %.17g, ", rc ? "false" : "true",
           rc ? err.message : "", rc ? 0.0 : tr.duration);
    print_array("peak_torque", peak, m->dof, 1, 0);
    free(mem);
    return rc;
}

int main(int argc, char **argv)
{
    int n = 400, repeat = 1;
    double margin = 0.01;
    const char *file = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--grid") && i + 1 < argc) n = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--margin") && i + 1 < argc) margin = atof(argv[++i]);
        else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = atoi(argv[++i]);
        else if (argv[i][0] != '-') file = argv[i];
        else { fprintf(stderr, "irb140-topp-export: unknown option %s\n", argv[i]); return 2; }
    }
    if (!file || n < 2 || repeat < 1 || !(margin >= 0.0 && margin < 0.5)) {
        fprintf(stderr, "usage: irb140-topp-export PROGRAM.yaml [--grid N] [--margin M] [--repeat K]\n");
        return 2;
    }
    static irb140_model m;
    static irb140_data d;
    static irb140_program p;
    irb140_error err;
    irb140_model_reference(&m);
    irb140_data_init(&d);
    if (irb140_model_finalize(&m, &err) || irb140_program_load(file, &p, &err)) {
        fprintf(stderr, "irb140-topp-export: %s:%d: %s\n", err.file, err.line, err.message);
        return 1;
    }
    irb140_trajectory tr;
    if (irb140_trajectory_build(&m, &p, 0, &tr, 0, &err)) {
        fprintf(stderr, "irb140-topp-export: %s\n", err.message);
        return 1;
    }
    const double scale = 1.0 - margin;
    double *mem = malloc(((size_t)(n + 1) * (IRB140_TIMING_ROWS * 4 + 7 + 3 * IRB140_MAX_DOF)) * sizeof *mem);
    printf("{\"program\": \"%s\", \"dof\": %d,\n", file, m.dof);
    limits(&m, scale);
    printf("\"segments\": [");
    int first = 1;
    for (int k = 0; k < tr.count; ++k) {
        if (!tr.seg[k].pending) continue;
        if (segment(&m, &d, &tr, k, n, scale, repeat, mem, first)) {
            fprintf(stderr, "irb140-topp-export: segment %d (%s): no profile\n", k, tr.seg[k].name);
            return 1;
        }
        first = 0;
    }
    printf("],\n");
    const int rc = whole(&m, &d, &p, n, margin);
    printf("}\n");
    free(mem);
    return rc ? 1 : 0;
}
