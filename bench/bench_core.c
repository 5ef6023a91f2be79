/*
 * ns per call of the core algorithms on the reference IRB 140, median over batches of
 * calls on 1024 random states (uniform inside the joint limits, |q̇| < 2 rad/s, |q̈| < 5 rad/s²).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "benchutil.h"
#include "irb140/irb140.h"

#define STATES 1024
#define MASK (STATES - 1)

typedef struct ctx {
    irb140_model m;
    irb140_data d;
    double q[STATES][6], qd[STATES][6], qdd[STATES][6], tau[STATES][6];
    irb140_transform pose[STATES];
} ctx;

static double uniform(unsigned long long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static void b_fk(void *p, int k)
{
    ctx *c = p;
    irb140_fk(&c->m, &c->d, c->q[k & MASK], NULL);
    bench_sink(c->d.tool.p[0]);
}
static void b_fk_pose(void *p, int k)
{
    ctx *c = p;
    double pose[7];
    irb140_fk_pose(&c->m, &c->d, c->q[k & MASK], pose);
    bench_sink(pose[3]);
}
static void b_jac(void *p, int k)
{
    ctx *c = p;
    double J[36];
    irb140_jacobian(&c->m, &c->d, c->q[k & MASK], J);
    bench_sink(J[7]);
}
static void b_pose_jac(void *p, int k)
{
    ctx *c = p;
    double J[42];
    irb140_pose_jacobian(&c->m, &c->d, c->q[k & MASK], NULL, J, NULL);
    bench_sink(J[40]);
}
static void b_jdot(void *p, int k)
{
    ctx *c = p;
    double a[6];
    irb140_jacobian_dot_qd(&c->m, &c->d, c->q[k & MASK], c->qd[k & MASK], a);
    bench_sink(a[0]);
}
static void b_ik(void *p, int k)
{
    ctx *c = p;
    irb140_ik_result r;
    irb140_ik(&c->m, &c->pose[k & MASK], NULL, &r);
    bench_sink(r.count);
}
static void b_ik_nearest(void *p, int k)
{
    ctx *c = p;
    double q[6];
    irb140_ik_nearest(&c->m, &c->pose[k & MASK], c->q[k & MASK], q, NULL);
    bench_sink(q[0]);
}
static void b_rnea(void *p, int k)
{
    ctx *c = p;
    double t[6];
    irb140_rnea(&c->m, &c->d, c->q[k & MASK], c->qd[k & MASK], c->qdd[k & MASK], t);
    bench_sink(t[1]);
}
static void b_crba(void *p, int k)
{
    ctx *c = p;
    double M[36];
    irb140_crba(&c->m, &c->d, c->q[k & MASK], M);
    bench_sink(M[7]);
}
static void b_gravity(void *p, int k)
{
    ctx *c = p;
    double g[6];
    irb140_gravity(&c->m, &c->d, c->q[k & MASK], g);
    bench_sink(g[1]);
}
static void b_coriolis(void *p, int k)
{
    ctx *c = p;
    double v[6];
    irb140_coriolis(&c->m, &c->d, c->q[k & MASK], c->qd[k & MASK], v);
    bench_sink(v[1]);
}
static void b_fd(void *p, int k)
{
    ctx *c = p;
    double a[6];
    irb140_forward_dynamics(&c->m, &c->d, c->q[k & MASK], c->qd[k & MASK], c->tau[k & MASK], a);
    bench_sink(a[1]);
}
static void b_aba(void *p, int k)
{
    ctx *c = p;
    double a[6];
    irb140_aba(&c->m, &c->d, c->q[k & MASK], c->qd[k & MASK], c->tau[k & MASK], a);
    bench_sink(a[1]);
}
static void b_regressor(void *p, int k)
{
    ctx *c = p;
    double Y[6 * IRB140_REGRESSOR_MAX_COLS];
    irb140_regressor(&c->m, &c->d, c->q[k & MASK], c->qd[k & MASK], c->qdd[k & MASK], Y);
    bench_sink(Y[100]);
}
static void b_energy(void *p, int k)
{
    ctx *c = p;
    double T, V;
    irb140_energy(&c->m, &c->d, c->q[k & MASK], c->qd[k & MASK], &T, &V);
    bench_sink(T + V);
}

int main(void)
{
    ctx *c = calloc(1, sizeof *c);
    if (!c) {
        perror("calloc");
        return 1;
    }
    irb140_model_reference(&c->m);
    unsigned long long s = 42;
    for (int i = 0; i < STATES; ++i) {
        for (int j = 0; j < 6; ++j) {
            c->q[i][j] = uniform(&s, c->m.link[j].q_min, c->m.link[j].q_max);
            c->qd[i][j] = uniform(&s, -2, 2);
            c->qdd[i][j] = uniform(&s, -5, 5);
        }
        irb140_rnea(&c->m, &c->d, c->q[i], c->qd[i], c->qdd[i], c->tau[i]);
        irb140_fk(&c->m, &c->d, c->q[i], &c->pose[i]);
    }
    const struct {
        const char *name;
        void (*fn)(void *, int);
        double target;
    } rows[] = {
        {"fk (all frames + TCP)", b_fk, 100},
        {"fk_pose (+ quaternion)", b_fk_pose, 0},
        {"jacobian 6x6", b_jac, 0},
        {"pose_jacobian 7x6", b_pose_jac, 0},
        {"jacobian_dot_qd", b_jdot, 0},
        {"ik all solutions", b_ik, 1000},
        {"ik nearest (polished)", b_ik_nearest, 0},
        {"rnea", b_rnea, 350},
        {"crba M(q)", b_crba, 160},
        {"gravity G(q)", b_gravity, 0},
        {"coriolis C(q,qd)qd", b_coriolis, 0},
        {"forward dynamics (crba+cholesky)", b_fd, 700},
        {"aba", b_aba, 0},
        {"regressor 6x78", b_regressor, 0},
        {"energy", b_energy, 0},
    };
    bench_print_machine();
    bench_print_header("Core library, reference IRB 140, ns per call (median of 51 batches of 10000 calls)");
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; ++r)
        bench_print_row(rows[r].name, bench_run(rows[r].fn, c, 10000, 51), rows[r].target);
    free(c);
    return 0;
}
