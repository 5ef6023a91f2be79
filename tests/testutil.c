#include <stdio.h>
#include <string.h>
#include "testutil.h"

void test_rng_seed(test_rng *r, uint64_t seed) { r->s = seed; }

static uint64_t next(test_rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double test_rng_uniform(test_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * ((double)(next(r) >> 11) / 9007199254740992.0);
}

void test_random_q(test_rng *r, const irb140_model *m, double margin, double *q)
{
    for (int i = 0; i < m->dof; ++i)
        q[i] = test_rng_uniform(r, m->link[i].q_min + margin, m->link[i].q_max - margin);
}

void test_random_vec(test_rng *r, int n, double scale, double *x)
{
    for (int i = 0; i < n; ++i) x[i] = test_rng_uniform(r, -scale, scale);
}

void test_assert_near_vec(const double *a, const double *b, int n, double tol, const char *what)
{
    for (int i = 0; i < n; ++i) {
        if (!(fabs(a[i] - b[i]) <= tol)) {
            print_error("%s[%d]: %.17g vs %.17g (|diff| %.3g > tol %.3g)\n", what, i, a[i], b[i],
                        fabs(a[i] - b[i]), tol);
            fail();
        }
    }
}

void test_assert_quat_near(const double *q1, const double *q2, double tol, const char *what)
{
    double dot = q1[0] * q2[0] + q1[1] * q2[1] + q1[2] * q2[2] + q1[3] * q2[3];
    double s = dot < 0 ? -1.0 : 1.0;
    double neg[4] = {s * q2[0], s * q2[1], s * q2[2], s * q2[3]};
    test_assert_near_vec(q1, neg, 4, tol, what);
}

const char *test_write_file(const char *name, const char *text)
{
    static char path[512];
    snprintf(path, sizeof path, "%s", name);
    FILE *f = fopen(path, "w");
    if (!f) { print_error("cannot write %s\n", path); fail(); }
    fputs(text, f);
    fclose(f);
    return path;
}
