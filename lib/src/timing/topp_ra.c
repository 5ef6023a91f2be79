/*
 * TOPP-RA on a uniform grid (timing.h): the backward pass of controllable sets, each the
 * projection onto x of a polygon in (u, x), then the greedy forward pass. The projection: for
 * each x the feasible u lie between L(x), the greatest lower bound, and U(x), the least upper
 * one; g = U − L is concave and piecewise linear, and [lo, hi] = {x : g(x) >= 0} is found by
 * Newton's method from each end (a few O(m) steps), with Fourier–Motzkin elimination of u
 * (every pair of bounds, O(m²)) as the fallback should it not converge. Every row lo <= a·u + b·x <= hi is two half-planes α·u + β·x <= h.
 * Interpolation (toppra's default discretisation): step i also imposes the rows of s_{i+1}
 * on its end state, a·u + b·(x + 2·ds·u) = (a + 2·ds·b)·u + b·x, so that a constraint holds at
 * both ends of every interval, not only at the grid points (collocation).
 */
#include <string.h>
#include "timing/timing_internal.h"

#define MAX_ROWS 32                  /* rows per grid point the solver takes          */
#define MAX_STEP (2 * MAX_ROWS)      /* rows of a step: its point's and the next one's */
#define MAX_HALF (2 * MAX_STEP + 4)  /* their half-planes and the next set's two rows  */
#define SET_EPS 1e-10                /* relative slack of a set's bounds (rounding)  */
#define X_START 1e12                 /* 1/s², the search's top where nothing bounds x */

typedef struct half { double al, be, h; } half;

/* The half-planes of the rows and the extra rows (a finite side each). */
static int half_planes(int rows, const irb140_topp_row *row, const irb140_topp_row *extra,
                       int nextra, half *hp)
{
    int m = 0;
    for (int r = 0; r < rows + nextra; ++r) {
        const irb140_topp_row *w = r < rows ? &row[r] : &extra[r - rows];
        if (w->hi < INFINITY) hp[m++] = (half){w->a, w->b, w->hi};
        if (w->lo > -INFINITY) hp[m++] = (half){-w->a, -w->b, -w->lo};
    }
    return m;
}

/* Tighten [lo, hi] by c·x <= d; 0 when c = 0 and d < 0 (no x at all). */
static int bound_x(double c, double d, double *lo, double *hi)
{
    if (c > 0.0) *hi = fmin(*hi, d / c);
    else if (c < 0.0) *lo = fmax(*lo, d / c);
    else if (d < -1e-12) return 0;
    return 1;
}

/* Fourier–Motzkin: every pair of a lower bound on u (α_k < 0) and an upper one (α_l > 0)
 * is compatible iff (β_k x − h_k)/A_k <= (h_l − β_l x)/α_l, A_k = −α_k, i.e.
 * x(α_l β_k + A_k β_l) <= A_k h_l + α_l h_k. O(m²): the fallback of the envelope search. */
static int pairs(const half *hp, int m, double *l, double *h)
{
    for (int k = 0; k < m; ++k) {
        if (!(hp[k].al < 0.0)) continue;
        const double A = -hp[k].al;
        for (int l2 = 0; l2 < m; ++l2) {
            if (!(hp[l2].al > 0.0)) continue;
            const double c = hp[l2].al * hp[k].be + A * hp[l2].be;
            const double d = A * hp[l2].h + hp[l2].al * hp[k].h;
            if (!bound_x(c, d, l, h)) return 0;
        }
    }
    return 1;
}

/* g(x) = U(x) − L(x), U the least upper bound on u at x, L the greatest lower one, and the
 * slope of the two active lines' difference (g is concave and piecewise linear). */
static double gap(const half *hp, int m, double x, double *slope, double *scale)
{
    double U = INFINITY, L = -INFINITY, su = 0.0, sl = 0.0;
    for (int k = 0; k < m; ++k) {
        if (hp[k].al == 0.0) continue;
        const double v = (hp[k].h - hp[k].be * x) / hp[k].al;
        if (hp[k].al > 0.0 && v < U) { U = v; su = -hp[k].be / hp[k].al; }
        if (hp[k].al < 0.0 && v > L) { L = v; sl = -hp[k].be / hp[k].al; }
    }
    *slope = su - sl;
    *scale = 1.0 + fabs(U) + fabs(L);
    return U - L;
}

/* Newton's method on the concave g from x towards dir (−1: down from the top, +1: up from the
 * bottom): g <= its active line everywhere, so the line's root bounds the feasible x; on a
 * piecewise-linear g it ends on the right piece in a few steps. 1 found, 0 empty, −1 no
 * convergence (the caller falls back to the pairs). */
static int newton(const half *hp, int m, double dir, double stop, double *x)
{
    for (int it = 0; it < 32; ++it) {
        double s, sc;
        const double g = gap(hp, m, *x, &s, &sc);
        if (g >= -SET_EPS * sc) return 1;
        if (!(dir * s > 0.0)) return 0; /* the line moves away: nothing on this side */
        *x -= g / s;
        if (dir * (*x - stop) > SET_EPS * (1.0 + fabs(stop))) return 0;
    }
    return -1;
}

int irb140_internal_topp_project(int rows, const irb140_topp_row *row, const irb140_topp_row *extra,
                                 int nextra, double *lo, double *hi)
{
    half hp[MAX_HALF];
    const int m = half_planes(rows, row, extra, nextra, hp);
    double l = 0.0, h = X_START;
    int up = 0, down = 0;
    for (int k = 0; k < m; ++k) {
        up |= hp[k].al > 0.0;
        down |= hp[k].al < 0.0;
        if (hp[k].al != 0.0) continue; /* no u: a bound on x itself */
        if (!bound_x(hp[k].be, hp[k].h, &l, &h)) return 0;
    }
    if (l > h + SET_EPS * (1.0 + fabs(h))) return 0;
    if (up && down) {
        double xh = h, xl = l;
        const int a = newton(hp, m, -1.0, l, &xh);
        const int b = a == 1 ? newton(hp, m, 1.0, xh, &xl) : a;
        if (a == 0 || b == 0) return 0;
        if (a < 0 || b < 0) {
            if (!pairs(hp, m, &l, &h)) return 0;
        } else {
            l = fmax(l, xl);
            h = fmin(h, xh);
        }
    }
    if (l > h + SET_EPS * (1.0 + fabs(h))) return 0;
    *lo = l;
    *hi = fmax(l, h);
    return 1;
}

double irb140_topp_mvc(int rows, const irb140_topp_row *row, double x_max)
{
    double lo, hi;
    const irb140_topp_row cap = {0.0, 1.0, -INFINITY, x_max};
    if (!row || rows < 0 || rows > MAX_ROWS || !irb140_internal_topp_project(rows, row, &cap, 1, &lo, &hi))
        return -1.0;
    return hi >= lo ? hi : -1.0;
}

/* The rows of step i (its point's, and with interpolation the next point's on its end). */
static int step_rows(int i, int n, double ds, int rows, const irb140_topp_row *row, int interp,
                     irb140_topp_row *out)
{
    memcpy(out, row + (size_t)i * rows, (size_t)rows * sizeof *out);
    if (!interp || i + 1 > n) return rows;
    const irb140_topp_row *nx = row + (size_t)(i + 1) * rows;
    for (int r = 0; r < rows; ++r)
        out[rows + r] = (irb140_topp_row){nx[r].a + 2.0 * ds * nx[r].b, nx[r].b, nx[r].lo, nx[r].hi};
    return 2 * rows;
}

/* The rows lo_next <= x + 2·ds·u <= hi_next that keep x_{i+1} in the next set, and x <= x_max. */
static void next_set_rows(double ds, double lo, double hi, double x_max, irb140_topp_row extra[2])
{
    extra[0] = (irb140_topp_row){2.0 * ds, 1.0, lo - SET_EPS * (1.0 + lo), hi + SET_EPS * (1.0 + hi)};
    extra[1] = (irb140_topp_row){0.0, 1.0, -INFINITY, x_max};
}

/* Backward pass: K_n = {0} (within x_max), K_i from K_{i+1}; -1 or the first empty set. */
static int backward(int n, double ds, int rows, const irb140_topp_row *row, int interp,
                    const double *x_max, double *klo, double *khi)
{
    klo[n] = khi[n] = 0.0;
    for (int i = n - 1; i >= 0; --i) {
        irb140_topp_row extra[2], st[MAX_STEP];
        next_set_rows(ds, klo[i + 1], khi[i + 1], x_max[i], extra);
        const int m = step_rows(i, n, ds, rows, row, interp, st);
        double lo, hi;
        if (!irb140_internal_topp_project(m, st, extra, 2, &lo, &hi)) return i;
        hi = fmin(hi, x_max[i]);
        if (lo > hi + SET_EPS * (1.0 + hi)) return i;
        klo[i] = lo;
        khi[i] = fmax(lo, hi);
    }
    return klo[0] > SET_EPS ? 0 : -1;
}

/* The largest u at grid point i from x: the rows and the next set's rows, u-bounds only. */
static double greedy_u(int rows, const irb140_topp_row *row, const irb140_topp_row *extra, double x)
{
    half hp[MAX_HALF];
    const int m = half_planes(rows, row, extra, 2, hp);
    double umin = -INFINITY, umax = INFINITY;
    for (int k = 0; k < m; ++k) {
        const double r = hp[k].h - hp[k].be * x;
        if (hp[k].al > 0.0) umax = fmin(umax, r / hp[k].al);
        else if (hp[k].al < 0.0) umin = fmax(umin, r / hp[k].al);
    }
    /* rounding can cross the two by a few ulps at a set's edge: take their middle then */
    return umax >= umin ? umax : 0.5 * (umin + umax);
}

int irb140_topp_solve(int n, double ds, int rows, const irb140_topp_row *row, int interp,
                      const double *x_max, double *work, double *k_lo, double *k_hi, double *x,
                      double *u, int *where)
{
    if (n < 1 || !(ds > 0.0) || rows < 0 || rows > MAX_ROWS || !row || !x_max || !x || !u)
        return IRB140_E_INVAL;
    if ((!k_lo || !k_hi) && !work) return IRB140_E_INVAL;
    double *klo = k_lo ? k_lo : work, *khi = k_hi ? k_hi : work + (n + 1);
    const int empty = backward(n, ds, rows, row, interp, x_max, klo, khi);
    if (empty >= 0) {
        if (where) *where = empty;
        return IRB140_E_UNREACHABLE;
    }
    x[0] = 0.0;
    for (int i = 0; i < n; ++i) {
        irb140_topp_row extra[2], st[MAX_STEP];
        next_set_rows(ds, klo[i + 1], khi[i + 1], x_max[i], extra);
        double ui = greedy_u(step_rows(i, n, ds, rows, row, interp, st), st, extra, x[i]);
        double xn = x[i] + 2.0 * ds * ui;
        xn = i + 1 == n ? 0.0 : fmin(fmax(xn, klo[i + 1]), khi[i + 1]);
        x[i + 1] = fmax(0.0, xn);
        u[i] = (x[i + 1] - x[i]) / (2.0 * ds);
    }
    return IRB140_OK;
}

int irb140_topp_times(int n, double ds, const double *x, double *sd, double *t)
{
    if (n < 1 || !(ds > 0.0) || !x || !sd || !t) return IRB140_E_INVAL;
    for (int i = 0; i <= n; ++i) sd[i] = sqrt(fmax(0.0, x[i]));
    t[0] = 0.0;
    for (int i = 0; i < n; ++i) {
        const double v = sd[i] + sd[i + 1];
        if (!(v > 0.0)) return IRB140_E_RANGE; /* two rests in a row: no finite time */
        t[i + 1] = t[i] + 2.0 * ds / v;
    }
    return IRB140_OK;
}
