/*
 * TOPP-RA on a uniform grid (timing.h): the backward pass of controllable sets, each the
 * projection onto x of a polygon in (u, x) by Fourier–Motzkin elimination of u, then the
 * greedy forward pass. Every row lo <= a·u + b·x <= hi is two half-planes α·u + β·x <= h.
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

int irb140_internal_topp_project(int rows, const irb140_topp_row *row, const irb140_topp_row *extra,
                                 int nextra, double *lo, double *hi)
{
    half hp[MAX_HALF];
    const int m = half_planes(rows, row, extra, nextra, hp);
    double l = 0.0, h = INFINITY;
    for (int k = 0; k < m; ++k) {
        if (hp[k].al != 0.0) continue; /* no u: a bound on x itself */
        if (!bound_x(hp[k].be, hp[k].h, &l, &h)) return 0;
    }
    /* a lower bound on u (α_k < 0) and an upper one (α_l > 0) are compatible iff
       (β_k x − h_k)/A_k <= (h_l − β_l x)/α_l, A_k = −α_k: x(α_l β_k + A_k β_l) <= A_k h_l + α_l h_k */
    for (int k = 0; k < m; ++k) {
        if (!(hp[k].al < 0.0)) continue;
        const double A = -hp[k].al;
        for (int l2 = 0; l2 < m; ++l2) {
            if (!(hp[l2].al > 0.0)) continue;
            const double c = hp[l2].al * hp[k].be + A * hp[l2].be;
            const double d = A * hp[l2].h + hp[l2].al * hp[k].h;
            if (!bound_x(c, d, &l, &h)) return 0;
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
    if (!row || rows < 0 || rows > MAX_ROWS || !irb140_internal_topp_project(rows, row, 0, 0, &lo, &hi))
        return -1.0;
    hi = fmin(hi, x_max);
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

/* The rows lo_next <= x + 2·ds·u <= hi_next that keep x_{i+1} in the next set. */
static void next_set_rows(double ds, double lo, double hi, irb140_topp_row extra[1])
{
    extra[0] = (irb140_topp_row){2.0 * ds, 1.0, lo - SET_EPS * (1.0 + lo), hi + SET_EPS * (1.0 + hi)};
}

/* Backward pass: K_n = {0} (within x_max), K_i from K_{i+1}; -1 or the first empty set. */
static int backward(int n, double ds, int rows, const irb140_topp_row *row, int interp,
                    const double *x_max, double *klo, double *khi)
{
    klo[n] = khi[n] = 0.0;
    for (int i = n - 1; i >= 0; --i) {
        irb140_topp_row extra[1], st[MAX_STEP];
        next_set_rows(ds, klo[i + 1], khi[i + 1], extra);
        const int m = step_rows(i, n, ds, rows, row, interp, st);
        double lo, hi;
        if (!irb140_internal_topp_project(m, st, extra, 1, &lo, &hi)) return i;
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
    const int m = half_planes(rows, row, extra, 1, hp);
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
        irb140_topp_row extra[1], st[MAX_STEP];
        next_set_rows(ds, klo[i + 1], khi[i + 1], extra);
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
