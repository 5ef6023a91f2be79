/*
 * Everything a control loop calls is allocation-free: malloc and friends are interposed by
 * this program and counted while the library's real-time functions run on many states.
 * (Skipped under AddressSanitizer, which owns malloc.) That the library never prints is
 * checked on its symbols by the lib_never_prints test (lib/CMakeLists.txt).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"

#if defined(__SANITIZE_ADDRESS__)
#define ALLOC_INTERPOSED 0
#else
#define ALLOC_INTERPOSED 1
#endif

static volatile int counting;
static volatile int forbidden_calls;

#if ALLOC_INTERPOSED
extern void *__libc_malloc(size_t size);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t size);
extern void *__libc_memalign(size_t alignment, size_t size);
extern void __libc_free(void *p);

void *malloc(size_t size)
{
    if (counting) ++forbidden_calls;
    return __libc_malloc(size);
}
void *calloc(size_t n, size_t size)
{
    if (counting) ++forbidden_calls;
    return __libc_calloc(n, size);
}
void *realloc(void *p, size_t size)
{
    if (counting) ++forbidden_calls;
    return __libc_realloc(p, size);
}
void *aligned_alloc(size_t alignment, size_t size)
{
    if (counting) ++forbidden_calls;
    return __libc_memalign(alignment, size);
}
int posix_memalign(void **out, size_t alignment, size_t size)
{
    if (counting) ++forbidden_calls;
    *out = __libc_memalign(alignment, size);
    return *out ? 0 : 12;
}
void free(void *p)
{
    if (counting && p) ++forbidden_calls;
    __libc_free(p);
}
#endif

typedef void (*rt_call)(const irb140_model *m, irb140_data *d, const double *q, const double *qd,
                        const double *qdd);

static void call_kinematics(const irb140_model *m, irb140_data *d, const double *q, const double *qd,
                            const double *qdd)
{
    double pose[7], J[36], Jp[42], a[6], pd[7], pdd[7];
    irb140_transform T;
    assert_int_equal(irb140_fk(m, d, q, &T), 0);
    assert_int_equal(irb140_fk_pose(m, d, q, pose), 0);
    assert_int_equal(irb140_jacobian(m, d, q, J), 0);
    assert_int_equal(irb140_pose_jacobian(m, d, q, pose + 3, Jp, pose), 0);
    assert_int_equal(irb140_jacobian_dot_qd(m, d, q, qd, a), 0);
    assert_int_equal(irb140_pose_derivatives(m, d, q, qd, qdd, NULL, pose, pd, pdd), 0);
}

static void call_ik(const irb140_model *m, irb140_data *d, const double *q, const double *qd,
                    const double *qdd)
{
    irb140_transform T;
    irb140_fk(m, d, q, &T);
    irb140_ik_result res;
    irb140_ik_options o;
    memset(&o, 0, sizeof o);
    o.seed = q;
    o.polish = 1;
    irb140_ik(m, &T, &o, &res);
    double out[6], twist[6] = {0.1, -0.1, 0.05, 0.2, 0.1, -0.3}, qv[6], qa[6];
    irb140_ik_nearest(m, &T, q, out, NULL);
    irb140_diffik_velocity(m, d, q, twist, NULL, qv, NULL);
    irb140_diffik_acceleration(m, d, q, qd, twist, NULL, qa);
    (void)qdd;
}

static void call_dynamics(const irb140_model *m, irb140_data *d, const double *q, const double *qd,
                          const double *qdd)
{
    double tau[6], M[36], c[6], g[6], f[6], a[6], T, V, Y[6 * IRB140_REGRESSOR_MAX_COLS];
    const double w[6] = {1, 2, 3, 0.1, 0.2, 0.3};
    const irb140_rnea_options opt = {.wrench = w};
    assert_int_equal(irb140_rnea(m, d, q, qd, qdd, tau), 0);
    assert_int_equal(irb140_rnea_ext(m, d, q, qd, qdd, &opt, tau), 0);
    assert_int_equal(irb140_crba(m, d, q, M), 0);
    assert_int_equal(irb140_coriolis(m, d, q, qd, c), 0);
    assert_int_equal(irb140_gravity(m, d, q, g), 0);
    assert_int_equal(irb140_friction_sign(m, qd, f), 0);
    assert_int_equal(irb140_forward_dynamics(m, d, q, qd, tau, a), 0);
    assert_int_equal(irb140_aba(m, d, q, qd, tau, a), 0);
    assert_int_equal(irb140_energy(m, d, q, qd, &T, &V), 0);
    assert_int_equal(irb140_regressor(m, d, q, qd, qdd, Y), 0);
}

static void run_counted(rt_call fn, const char *what)
{
    if (!ALLOC_INTERPOSED) skip();
    irb140_model m;
    irb140_data d;
    irb140_model_reference(&m);
    test_rng r;
    test_rng_seed(&r, 99);
    for (int s = 0; s < 500; ++s) {
        double q[6], qd[6], qdd[6];
        test_random_q(&r, &m, 0.0, q);
        test_random_vec(&r, 6, 2.0, qd);
        test_random_vec(&r, 6, 5.0, qdd);
        forbidden_calls = 0;
        counting = 1;
        fn(&m, &d, q, qd, qdd);
        counting = 0;
        if (forbidden_calls) {
            print_error("%s: %d allocator calls at state %d\n", what, forbidden_calls, s);
            fail();
        }
    }
}

static int online_planned;

/* Online jerk-limited moves: plan (from the random state, to the home pose), stop, sample. */
static void call_online(const irb140_model *m, irb140_data *d, const double *q, const double *qd,
                        const double *qdd)
{
    (void)d;
    irb140_online_limits lim[6];
    const double home[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < 6; ++i) lim[i] = (irb140_online_limits){3.0, 10.0, 100.0};
    double v0[6], a0[6], p[6], v[6], a[6];
    for (int i = 0; i < 6; ++i) {
        a0[i] = qdd[i] * 2.0 > 10.0 ? 10.0 : qdd[i] * 2.0 < -10.0 ? -10.0 : qdd[i] * 2.0;
        v0[i] = qd[i] * 0.5; /* |v0| <= 1, |a0|²/(2j) <= 0.5: within the limits */
    }
    irb140_online_move mv;
    irb140_error err;
    if (irb140_online_move_plan(&mv, 6, q, v0, a0, home, lim, &err) == 0) {
        online_planned++;
        for (double t = 0; t < mv.T + 0.1; t += 0.05) irb140_online_move_eval(&mv, t, p, v, a);
    }
    if (irb140_online_move_stop(&mv, 6, q, v0, a0, lim, &err) == 0) irb140_online_move_eval(&mv, 0.01, p, v, a);
}

static void test_online_allocation_free(void **state)
{
    (void)state;
    run_counted(call_online, "online move");
    assert_int_equal(online_planned, 500); /* every state was planned, not refused */
}
static void test_kinematics_allocation_free(void **state) { (void)state; run_counted(call_kinematics, "kinematics"); }
static void test_ik_allocation_free(void **state) { (void)state; run_counted(call_ik, "ik"); }
static void test_dynamics_allocation_free(void **state) { (void)state; run_counted(call_dynamics, "dynamics"); }

/* The counter itself works: a malloc inside the window is seen. */
static void test_interposer_sees_malloc(void **state)
{
    (void)state;
    if (!ALLOC_INTERPOSED) skip();
    forbidden_calls = 0;
    counting = 1;
    void *volatile p = malloc(32);
    free(p);
    counting = 0;
    assert_int_equal(forbidden_calls, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_interposer_sees_malloc),
        cmocka_unit_test(test_kinematics_allocation_free),
        cmocka_unit_test(test_ik_allocation_free),
        cmocka_unit_test(test_dynamics_allocation_free),
        cmocka_unit_test(test_online_allocation_free),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
