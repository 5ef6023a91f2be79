/* Shared helpers of the CMocka tests: seeded random states and tolerant comparisons. */
#ifndef IRB140_TESTUTIL_H
#define IRB140_TESTUTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <cmocka.h>
#include "irb140/irb140.h"

#define TEST_PI 3.14159265358979323846
#define TEST_DEG (TEST_PI / 180.0)

/* Deterministic generator (splitmix64): every test run sees the same states. */
typedef struct test_rng { uint64_t s; } test_rng;
void test_rng_seed(test_rng *r, uint64_t seed);
double test_rng_uniform(test_rng *r, double lo, double hi);
/* q uniformly inside [q_min + margin, q_max - margin] of each joint, margin in rad. */
void test_random_q(test_rng *r, const irb140_model *m, double margin, double *q);
/* Each component uniform in [-scale, scale]. */
void test_random_vec(test_rng *r, int n, double scale, double *x);

/* Fail with a message naming `what` and the index when |a - b| > tol anywhere. */
void test_assert_near_vec(const double *a, const double *b, int n, double tol, const char *what);
#define assert_near(a, b, tol) test_assert_near_vec(&(double){(a)}, &(double){(b)}, 1, (tol), #a)
/* Quaternions equal up to sign. */
void test_assert_quat_near(const double *q1, const double *q2, double tol, const char *what);

/* Write `text` to a file in the working directory; returns the path (static buffer). */
const char *test_write_file(const char *name, const char *text);

#endif
