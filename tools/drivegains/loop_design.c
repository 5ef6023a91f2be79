/* Drive-loop design and analysis (loop_design.h). */
#include <math.h>
#include <string.h>
#include "loop_design.h"
#include <complex.h> /* after the library's headers, which use I as a name */
#undef I

#define PI 3.14159265358979323846
#define NS 3 /* plant states q, q̇, τ */

int loop_inertia_range(const irb140_model *m, const irb140_drive_profile *p, int points, double *jmin, double *jmax)
{
    irb140_data d;
    irb140_data_init(&d);
    const int n = m->dof;
    for (int i = 0; i < n; ++i) jmin[i] = INFINITY, jmax[i] = 0;
    long total = 1;
    for (int j = 1; j < n; ++j) total *= points;
    for (long k = 0; k < total; ++k) {
        double q[IRB140_MAX_DOF] = {0}, M[IRB140_MAX_DOF * IRB140_MAX_DOF];
        long r = k;
        for (int j = 1; j < n; ++j, r /= points) {
            const double lo = m->link[j].q_min, hi = m->link[j].q_max;
            q[j] = points > 1 ? lo + (hi - lo) * (double)(r % points) / (points - 1) : 0.5 * (lo + hi);
        }
        const int rc = irb140_crba(m, &d, q, M);
        if (rc) return rc;
        for (int i = 0; i < n; ++i) {
            const double J = M[i * n + i] + irb140_drive_armature(&p->joint[i]);
            jmin[i] = fmin(jmin[i], J), jmax[i] = fmax(jmax[i], J);
        }
    }
    return 0;
}

/* Phase margin of the continuous approximation at crossover w (see the header). */
static double pm_approx(double w, double ti, const loop_plant *pl)
{
    return atan(w * ti) - atan(w * pl->tc) - w * pl->td / 2;
}

void loop_design(const loop_plant *lo, const loop_plant *hi, const loop_spec *spec, double tau_max,
                 irb140_drive_loop_gains *g)
{
    const double r = hi->J / lo->J, want = spec->pm_deg * PI / 180;
    double a = 1.0, b = PI / lo->td; /* PM falls with w: bisection for PM(w) = want */
    for (int k = 0; k < 200; ++k) {
        const double w = sqrt(a * b), ti = 4.0 * r / w;
        if (pm_approx(w, ti, lo) > want) a = w; else b = w;
    }
    const double wv = sqrt(a * b);
    g->kv = lo->J * wv;
    g->ti = 4.0 * hi->J / g->kv;
    g->kp = wv / r / spec->position_ratio;
    g->tau_max = tau_max;
}

/* Exact step-invariant discretisation: exp of [[A, B], [0, 0]]·T (scaling and squaring). */
static void discretise(const loop_plant *pl, double Phi[NS][NS], double Gam[NS])
{
    double X[NS + 1][NS + 1] = {{0}};
    const double T = pl->td;
    X[0][1] = T;
    X[1][1] = -pl->b / pl->J * T;
    if (pl->tc > 0) X[1][2] = T / pl->J, X[2][2] = -T / pl->tc, X[2][3] = T / pl->tc;
    else X[1][3] = T / pl->J; /* τ = u: the third state unused */
    int s = 0;
    double norm = 0;
    for (int i = 0; i <= NS; ++i) for (int j = 0; j <= NS; ++j) norm = fmax(norm, fabs(X[i][j]));
    while (norm > 0.1) norm /= 2, ++s;
    for (int i = 0; i <= NS; ++i) for (int j = 0; j <= NS; ++j) X[i][j] = ldexp(X[i][j], -s);
    double E[NS + 1][NS + 1] = {{0}}, P[NS + 1][NS + 1] = {{0}}, Q[NS + 1][NS + 1];
    for (int i = 0; i <= NS; ++i) E[i][i] = P[i][i] = 1;
    for (int k = 1; k <= 18; ++k) { /* Taylor: P = X^k/k! */
        memset(Q, 0, sizeof Q);
        for (int i = 0; i <= NS; ++i) for (int j = 0; j <= NS; ++j) for (int l = 0; l <= NS; ++l) Q[i][j] += P[i][l] * X[l][j] / k;
        memcpy(P, Q, sizeof P);
        for (int i = 0; i <= NS; ++i) for (int j = 0; j <= NS; ++j) E[i][j] += P[i][j];
    }
    for (; s > 0; --s) {
        memset(Q, 0, sizeof Q);
        for (int i = 0; i <= NS; ++i) for (int j = 0; j <= NS; ++j) for (int l = 0; l <= NS; ++l) Q[i][j] += E[i][l] * E[l][j];
        memcpy(E, Q, sizeof E);
    }
    for (int i = 0; i < NS; ++i) { for (int j = 0; j < NS; ++j) Phi[i][j] = E[i][j]; Gam[i] = E[i][NS]; }
}

/* h = (zI − Φ)⁻¹Γ by Gaussian elimination (3×3, complex). */
static void response(const double Phi[NS][NS], const double Gam[NS], double complex z, double complex h[NS])
{
    double complex A[NS][NS + 1];
    for (int i = 0; i < NS; ++i) {
        for (int j = 0; j < NS; ++j) A[i][j] = (i == j ? z : 0) - Phi[i][j];
        A[i][NS] = Gam[i];
    }
    for (int c = 0; c < NS; ++c) {
        int piv = c;
        for (int r = c + 1; r < NS; ++r) if (cabs(A[r][c]) > cabs(A[piv][c])) piv = r;
        for (int j = 0; j <= NS; ++j) { const double complex t = A[c][j]; A[c][j] = A[piv][j]; A[piv][j] = t; }
        for (int r = 0; r < NS; ++r) {
            if (r == c) continue;
            const double complex f = A[r][c] / A[c][c];
            for (int j = c; j <= NS; ++j) A[r][j] -= f * A[c][j];
        }
    }
    for (int i = 0; i < NS; ++i) h[i] = A[i][NS] / A[i][i];
}

static double complex open_loop(const double Phi[NS][NS], const double Gam[NS], const loop_plant *pl,
                                const irb140_drive_loop_gains *g, int position, double w)
{
    const double complex z = cexp(_Complex_I * w * pl->td);
    double complex h[NS];
    response(Phi, Gam, z, h);
    const double complex C = g->kv * (1.0 + (g->ti > 0 ? pl->td / g->ti : 0.0) / (z - 1.0));
    if (!position) return C * h[1];
    return g->kp * C * h[0] / (1.0 + C * h[1]);
}

void loop_margins_of(const loop_plant *pl, const irb140_drive_loop_gains *g, int position, loop_margins *out)
{
    double Phi[NS][NS], Gam[NS];
    discretise(pl, Phi, Gam);
    const int n = 20000;
    const double w0 = 1e-2, w1 = PI / pl->td * 0.9999;
    double prev_ph = 0, prev_mag = 0, prev_w = 0;
    out->gm = INFINITY, out->w180 = 0, out->pm_deg = NAN, out->wc = 0;
    for (int k = 0; k <= n; ++k) {
        const double w = w0 * pow(w1 / w0, (double)k / n);
        const double complex L = open_loop(Phi, Gam, pl, g, position, w);
        double ph = carg(L), mag = cabs(L);
        if (k == 0) { if (ph > 0) ph -= 2 * PI; }
        else { while (ph - prev_ph > PI) ph -= 2 * PI; while (ph - prev_ph < -PI) ph += 2 * PI; }
        if (k > 0 && prev_mag >= 1.0 && mag < 1.0 && out->wc == 0) {
            const double f = (0 - log(prev_mag)) / (log(mag) - log(prev_mag));
            out->wc = prev_w + f * (w - prev_w);
            out->pm_deg = 180.0 + (prev_ph + f * (ph - prev_ph)) * 180 / PI;
        }
        if (k > 0 && prev_ph >= -PI && ph < -PI && isinf(out->gm)) { /* the first descent through −180° */
            const double f = (-PI - prev_ph) / (ph - prev_ph);
            out->w180 = prev_w + f * (w - prev_w);
            out->gm = 1.0 / exp(log(prev_mag) + f * (log(mag) - log(prev_mag)));
        }
        prev_ph = ph, prev_mag = mag, prev_w = w;
    }
}

void loop_step_response(const loop_plant *pl, const irb140_drive_loop_gains *g, double duration, double *trace,
                        loop_step *out)
{
    const double step = 0.2 * g->tau_max / (g->kv * g->kp); /* initial torque 20 % of the limit */
    const irb140_drive_setpoint sp = {.mode = IRB140_LOOP_POSITION, .q0 = step, .q1 = step, .period = 1e-3};
    irb140_drive_params p = {.gear_ratio = 1, .torque_constant = 1, .current_time_constant = pl->tc};
    irb140_drive_model_state cur;
    irb140_drive_model_state_init(&cur, 1);
    irb140_drive_loop l;
    irb140_drive_loop_reset(&l);
    const int ticks = (int)lround(duration / pl->td), sub = 16;
    const double h = pl->td / sub;
    double q = 0, v = 0, peak = 0;
    out->settle = 0, out->tail = 0;
    for (int k = 0; k < ticks; ++k) {
        const double u = irb140_drive_loop_step(g, &sp, &l, q, v, pl->td);
        for (int j = 0; j < sub; ++j) {
            irb140_drive_current_step(&p, &cur, u, h); /* exact lag over h */
            v += (cur.current - pl->b * v) / pl->J * h;
            q += v * h;
        }
        const double e = fabs(q - step) / step;
        if (!isfinite(e) || e > 1e6) { out->settle = INFINITY, out->tail = INFINITY, peak = INFINITY; break; }
        peak = fmax(peak, q / step);
        if (e > 0.02) out->settle = (k + 1) * pl->td;
        if (k >= 3 * ticks / 4) out->tail = fmax(out->tail, e);
        if (trace) trace[k] = q / step;
    }
    out->overshoot = fmax(0.0, peak - 1.0);
}

double loop_settle_bound(const irb140_drive_loop_gains *g) { return 2.0 * log(50.0) / g->kp; }
