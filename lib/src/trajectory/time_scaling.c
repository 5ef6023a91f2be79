/*
 * Time scaling s(τ) of a segment: constant-jerk pieces, symmetric about T/2 (trajectory.h).
 *
 * First half, τ ∈ [0, T/2] (u = ta − τ in the last ramp, J = a/tj):
 *   [0, tj)         s̈ = Jτ,  ṡ = Jτ²/2,              s = Jτ³/6
 *   [tj, ta − tj)   s̈ = a,   ṡ = a·tj/2 + a(τ − tj),  s = a·tj²/6 + a·tj/2·(τ − tj) + a(τ − tj)²/2
 *   [ta − tj, ta)   s̈ = Ju,  ṡ = v − Ju²/2,           s = v·ta/2 − v·u + Ju³/6
 *   [ta, T/2]       s̈ = 0,   ṡ = v,                   s = v·ta/2 + v(τ − ta)
 * with v = a(ta − tj) and v(T − ta) = 1. Second half by symmetry: s(τ) = 1 − s(T − τ),
 * ṡ(τ) = ṡ(T − τ), s̈(τ) = −s̈(T − τ), evaluated left-continuously so that the whole
 * profile is right-continuous (the pulse's switch at T/2 returns −a).
 *
 * A tabulated profile (trajectory.h, IRB140_PROFILE_TABLE) is evaluated on the interval
 * [t_i, t_{i+1}) found by bisection: constant s̈ = u_i, so ṡ² is linear in s on it.
 */
#include "kinematics/kinematics_internal.h"
#include "irb140/trajectory/trajectory.h"

static double default_accel(int profile)
{
    switch (profile) {
    case IRB140_PROFILE_PULSE: return 0.5;
    case IRB140_PROFILE_TRAPEZOID: return 1.0 / 3.0;
    default: return 0.5;
    }
}

static int fractions(int profile, double af, double jf, double *f, double *g)
{
    if (!isfinite(af) || !isfinite(jf) || af < 0.0 || jf < 0.0) return IRB140_E_INVAL;
    switch (profile) {
    case IRB140_PROFILE_PULSE:
        *f = 0.5;
        *g = 0.0;
        return IRB140_OK;
    case IRB140_PROFILE_TRAPEZOID:
        *f = af > 0.0 ? af : default_accel(profile);
        *g = 0.0;
        break;
    case IRB140_PROFILE_JERK:
        *f = af > 0.0 ? af : default_accel(profile);
        *g = jf > 0.0 ? jf : 0.5;
        break;
    default: return IRB140_E_INVAL;
    }
    if (*f > 0.5 || *g > 0.5) return IRB140_E_INVAL;
    return IRB140_OK;
}

int irb140_time_scaling_init(irb140_time_scaling *ts, int profile, double T, double af, double jf)
{
    double f, g;
    if (!ts || !isfinite(T) || !(T > 0.0)) return IRB140_E_INVAL;
    int rc = fractions(profile, af, jf, &f, &g);
    if (rc) return rc;
    ts->T = T;
    ts->ta = f * T;
    ts->tj = g * ts->ta;
    ts->v = 1.0 / (T - ts->ta);
    ts->a = ts->v / (ts->ta - ts->tj);
    ts->j = ts->tj > 0.0 ? ts->a / ts->tj : 0.0;
    ts->table_n = 0; /* not a table (a caller's struct may hold anything) */
    ts->table_sd = ts->table_t = 0;
    return IRB140_OK;
}

double irb140_time_scaling_peak_factor(int profile, double af, double jf)
{
    double f, g;
    if (fractions(profile, af, jf, &f, &g)) return 0.0;
    return 1.0 / (1.0 - f);
}

/* First-half evaluation; `left` selects left-continuous piece boundaries. */
static void half(const irb140_time_scaling *ts, double tau, int left, double s[3])
{
    const double a = ts->a, v = ts->v, ta = ts->ta, tj = ts->tj, J = ts->j;
    const int in1 = left ? tau <= tj : tau < tj;
    const int in2 = left ? tau <= ta - tj : tau < ta - tj;
    const int in3 = left ? tau <= ta : tau < ta;
    if (tj > 0.0 && in1) {
        s[2] = J * tau;
        s[1] = 0.5 * J * tau * tau;
        s[0] = J * tau * tau * tau / 6.0;
    } else if (in2) {
        const double x = tau - tj;
        s[2] = a;
        s[1] = 0.5 * a * tj + a * x;
        s[0] = a * tj * tj / 6.0 + 0.5 * a * tj * x + 0.5 * a * x * x;
    } else if (tj > 0.0 && in3) {
        const double u = ta - tau;
        s[2] = J * u;
        s[1] = v - 0.5 * J * u * u;
        s[0] = 0.5 * v * ta - v * u + J * u * u * u / 6.0;
    } else {
        s[2] = 0.0;
        s[1] = v;
        s[0] = 0.5 * v * ta + v * (tau - ta);
    }
}

int irb140_time_scaling_table(irb140_time_scaling *ts, int n, const double *sd, const double *t)
{
    if (!ts || n < 1 || !sd || !t || t[0] != 0.0) return IRB140_E_INVAL;
    for (int i = 0; i <= n; ++i) {
        if (!isfinite(sd[i]) || sd[i] < 0.0 || !isfinite(t[i])) return IRB140_E_INVAL;
        if (i > 0 && !(t[i] > t[i - 1])) return IRB140_E_INVAL;
    }
    ts->T = t[n];
    ts->ta = ts->tj = ts->v = ts->a = ts->j = 0.0;
    ts->table_n = n;
    ts->table_sd = sd;
    ts->table_t = t;
    return IRB140_OK;
}

/* Tabulated profile at 0 <= tau < T: the last i with t_i <= tau, then the constant-s̈ piece. */
static void table_eval(const irb140_time_scaling *ts, double tau, double s[3])
{
    const int n = ts->table_n;
    const double *t = ts->table_t, *sd = ts->table_sd, ds = 1.0 / n;
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (t[mid] <= tau) lo = mid;
        else hi = mid - 1;
    }
    const double u = (sd[lo + 1] * sd[lo + 1] - sd[lo] * sd[lo]) / (2.0 * ds);
    const double x = tau - t[lo];
    s[2] = u;
    s[1] = fmax(0.0, sd[lo] + u * x);
    s[0] = fmin(1.0, lo * ds + sd[lo] * x + 0.5 * u * x * x);
}

void irb140_time_scaling_eval(const irb140_time_scaling *ts, double tau, double s[3])
{
    if (ts->table_n > 0 && tau >= 0.0 && tau < ts->T) {
        table_eval(ts, tau, s);
        return;
    }
    if (!(tau > 0.0)) {
        if (tau == 0.0) {
            half(ts, 0.0, 0, s);
            s[0] = 0.0;
            s[1] = 0.0;
        } else {
            s[0] = s[1] = s[2] = 0.0;
        }
        return;
    }
    if (tau >= ts->T) {
        s[0] = 1.0;
        s[1] = s[2] = 0.0;
        return;
    }
    if (tau < 0.5 * ts->T) {
        half(ts, tau, 0, s);
    } else {
        half(ts, ts->T - tau, 1, s);
        s[0] = 1.0 - s[0];
        s[2] = -s[2];
    }
}
