/*
 * The drives' loops (lib drive_loop.c) with the gains committed in models/irb140-drives.yaml
 * (realistic profile), in virtual time on one joint at a time: the joint a rigid inertia at
 * the smallest and the largest M_ii + N²·J_r of the workspace (CRBA on a grid of poses), the
 * current loop's lag, the drive's period. Asserts:
 *  - a small position step settles to 2 % within 2·ln(50)/K_p (twice a first-order loop at
 *    the designed position bandwidth K_p) with no sustained oscillation (the last quarter
 *    of a run three bounds long stays within 2 %), at both inertias;
 *  - the frequency-domain margins (loop_design.c, the exact discretised loop) are what the
 *    design asks: velocity loop PM >= 45°, GM >= 2;
 *  - those margins are right, checked by the time-domain run (a second computation): with
 *    the velocity gain times 1.15·GM the same settling check fails (an oscillation at the
 *    phase crossover, growing until the torque limit holds it as a limit cycle), with
 *    0.85·GM it passes.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <cmocka.h>
#include <stdio.h>
#include "loop_design.h"

static irb140_model g_model;
static irb140_drive_profile g_real;
static double g_jmin[IRB140_MAX_DOF], g_jmax[IRB140_MAX_DOF];

static int setup(void **s)
{
    (void)s;
    irb140_error err;
    if (irb140_model_load(IRB140_MODELS_DIR "/irb140.yaml", &g_model, &err)) return -1;
    if (irb140_drive_profile_load(IRB140_MODELS_DIR "/irb140-drives.yaml", "realistic", &g_real, &err)) return -1;
    return loop_inertia_range(&g_model, &g_real, 7, g_jmin, g_jmax);
}

static loop_plant plant(int i, double J)
{
    const irb140_drive_params *d = &g_real.joint[i];
    return (loop_plant){J, d->viscous, d->current_time_constant, 1.0 / (d->loop_rate > 0 ? d->loop_rate : 8000.0)};
}

static irb140_drive_loop_gains gains(int i)
{
    const irb140_drive_params *d = &g_real.joint[i];
    return (irb140_drive_loop_gains){d->position_gain, d->velocity_gain, d->velocity_integral_time, g_model.link[i].tau_max};
}

/* Settled within the bound, and no sustained oscillation. */
static int settles(const loop_plant *pl, const irb140_drive_loop_gains *g)
{
    loop_step s;
    const double bound = loop_settle_bound(g);
    loop_step_response(pl, g, 3.0 * bound, NULL, &s);
    return s.settle <= bound && s.tail <= 0.02;
}

static void test_steps_settle(void **st)
{
    (void)st;
    for (int i = 0; i < g_model.dof; ++i) {
        const irb140_drive_loop_gains g = gains(i);
        const double J[2] = {g_jmin[i], g_jmax[i]};
        for (int k = 0; k < 2; ++k) {
            const loop_plant pl = plant(i, J[k]);
            loop_step s;
            loop_step_response(&pl, &g, 3.0 * loop_settle_bound(&g), NULL, &s);
            if (!settles(&pl, &g))
                fail_msg("joint %d, J %.4g: settles in %.1f ms (bound %.1f ms), tail %.3g", i + 1, J[k], s.settle * 1e3,
                         loop_settle_bound(&g) * 1e3, s.tail);
        }
    }
}

static void test_margins(void **st)
{
    (void)st;
    for (int i = 0; i < g_model.dof; ++i) {
        const irb140_drive_loop_gains g = gains(i);
        const double J[2] = {g_jmin[i], g_jmax[i]};
        for (int k = 0; k < 2; ++k) {
            const loop_plant pl = plant(i, J[k]);
            loop_margins v;
            loop_margins_of(&pl, &g, 0, &v);
            if (!(v.pm_deg >= 45.0 && v.gm >= 2.0))
                fail_msg("joint %d, J %.4g: velocity loop PM %.1f°, GM %.2f", i + 1, J[k], v.pm_deg, v.gm);
        }
    }
}

static void test_beyond_margin_fails(void **st)
{
    (void)st;
    for (int i = 0; i < g_model.dof; ++i) {
        const loop_plant pl = plant(i, g_jmin[i]); /* the least margin */
        const irb140_drive_loop_gains g = gains(i);
        loop_margins v;
        loop_margins_of(&pl, &g, 0, &v);
        irb140_drive_loop_gains hi = g, lo = g;
        hi.kv *= 1.15 * v.gm;
        lo.kv *= 0.85 * v.gm;
        if (settles(&pl, &hi)) fail_msg("joint %d: K_v x 1.15 GM (%.2f) settles: the margin is wrong", i + 1, v.gm);
        if (!settles(&pl, &lo)) fail_msg("joint %d: K_v x 0.85 GM (%.2f) does not settle: the margin is wrong", i + 1, v.gm);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_steps_settle),
        cmocka_unit_test(test_margins),
        cmocka_unit_test(test_beyond_margin_fails),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
