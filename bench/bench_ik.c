/*
 * Closed-form inverse kinematics, ns per call on the reference IRB 140, against the published
 * anchors for closed-form solvers of this robot class (6R, spherical wrist):
 *   OPW (Brandstötter et al. 2014) ≈ 1 µs for all 8 solutions,
 *   IK-Geo (Elias & Wen 2024) 2–4 µs for a spherical-wrist arm,
 *   IKFast (Diankov 2010) ≈ 6 µs.
 * 1024 targets from FK of random joint vectors inside the limits (the states of bench-core);
 * the nearest-to-seed rows use the generating joint vector as the seed (the easy case) and a
 * random seed inside the limits (the general case). Median/min/max of 51 batches of 10000 calls.
 */
#include <stdio.h>
#include <stdlib.h>
#include "benchutil.h"
#include "irb140/irb140.h"

#define STATES 1024
#define MASK (STATES - 1)

typedef struct ctx {
    irb140_model m;
    double q[STATES][6], seed[STATES][6];
    irb140_transform pose[STATES];
    double pvec[STATES][7];
} ctx;

static double uniform(unsigned long long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static void b_all(void *p, int k)
{
    ctx *c = p;
    irb140_ik_result r;
    irb140_ik(&c->m, &c->pose[k & MASK], NULL, &r);
    bench_sink(r.count);
}
static void b_all_unfiltered(void *p, int k)
{
    ctx *c = p;
    irb140_ik_result r;
    const irb140_ik_options o = {NULL, 1, 0, 0.0};
    irb140_ik(&c->m, &c->pose[k & MASK], &o, &r);
    bench_sink(r.count);
}
static void b_all_polish(void *p, int k)
{
    ctx *c = p;
    irb140_ik_result r;
    const irb140_ik_options o = {NULL, 0, 1, 0.0};
    irb140_ik(&c->m, &c->pose[k & MASK], &o, &r);
    bench_sink(r.count);
}
static void b_pose(void *p, int k)
{
    ctx *c = p;
    irb140_ik_result r;
    irb140_ik_pose(&c->m, c->pvec[k & MASK], NULL, &r);
    bench_sink(r.count);
}
static void b_nearest_own(void *p, int k)
{
    ctx *c = p;
    double q[6];
    irb140_ik_nearest(&c->m, &c->pose[k & MASK], c->q[k & MASK], q, NULL);
    bench_sink(q[0]);
}
static void b_nearest_rand(void *p, int k)
{
    ctx *c = p;
    double q[6];
    irb140_ik_nearest(&c->m, &c->pose[k & MASK], c->seed[k & MASK], q, NULL);
    bench_sink(q[0]);
}

int main(void)
{
    ctx *c = calloc(1, sizeof *c);
    if (!c) {
        perror("calloc");
        return 1;
    }
    irb140_model_reference(&c->m);
    irb140_data d;
    unsigned long long s = 42;
    int solutions = 0;
    for (int i = 0; i < STATES; ++i) {
        for (int j = 0; j < 6; ++j) {
            c->q[i][j] = uniform(&s, c->m.link[j].q_min, c->m.link[j].q_max);
            (void)uniform(&s, -2, 2); /* same stream as bench-core */
            (void)uniform(&s, -5, 5);
        }
        irb140_fk(&c->m, &d, c->q[i], &c->pose[i]);
        irb140_pose_from_transform(&c->pose[i], c->pvec[i]);
    }
    for (int i = 0; i < STATES; ++i)
        for (int j = 0; j < 6; ++j) c->seed[i][j] = uniform(&s, c->m.link[j].q_min, c->m.link[j].q_max);
    for (int i = 0; i < STATES; ++i) {
        irb140_ik_result r;
        if (irb140_ik(&c->m, &c->pose[i], NULL, &r) == 0) solutions += r.count;
    }
    bench_print_machine();
    printf("targets: %d poses, %.2f solutions within limits on average\n", STATES, (double)solutions / STATES);
    const struct {
        const char *name;
        void (*fn)(void *, int);
        double anchor;
    } rows[] = {
        {"all solutions (limits filtered)", b_all, 1000},
        {"all solutions (unfiltered, 8)", b_all_unfiltered, 1000},
        {"all solutions, Newton-polished", b_all_polish, 0},
        {"all solutions from pose vector", b_pose, 0},
        {"nearest to seed = own q", b_nearest_own, 0},
        {"nearest to a random seed", b_nearest_rand, 0},
    };
    bench_print_header("Closed-form IK, reference IRB 140, ns per call (median of 51 batches of 10000 calls)");
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; ++r)
        bench_print_row(rows[r].name, bench_run(rows[r].fn, c, 10000, 51), rows[r].anchor);
    printf("anchors (published, all solutions): OPW ~1000 ns, IK-Geo 2000-4000 ns, IKFast ~6000 ns\n");
    printf("(target column = the OPW anchor; IK-Geo and IKFast are slower)\n");
    free(c);
    return 0;
}
