/*
 * Whole trajectories (timing.h): the workspace's layout, then for every pending segment the
 * path's rows, TOPP-RA, the speed fraction and the table installed; then the final check of
 * every limit. A refusal names the segment, the instant, the joint and the limit.
 */
#include <stdio.h>
#include <string.h>
#include "timing/timing_internal.h"

#define DEFAULT_MARGIN 0.01
#define ROW_DOUBLES (sizeof(irb140_topp_row) / sizeof(double))

/* Scratch of one segment: rows, x_max, k_lo, k_hi, x, u. */
static size_t scratch_doubles(int n)
{
    return (size_t)(n + 1) * (IRB140_TIMING_ROWS * ROW_DOUBLES + 5);
}

/* Each table: ṡ, t and the limit curve, n + 1 values each. */
static size_t table_doubles(int n) { return 3 * (size_t)(n + 1); }

size_t irb140_timing_workspace_doubles(int grid, int segments)
{
    if (grid < 1 || segments < 0) return 0;
    return scratch_doubles(grid) + (size_t)segments * table_doubles(grid);
}

int irb140_timing_workspace_init(irb140_timing_workspace *ws, double *mem, size_t len, int grid,
                                 int segments)
{
    if (!ws || !mem || grid < 1 || segments < 0 || segments > IRB140_TRAJECTORY_MAX_SEGMENTS ||
        len < irb140_timing_workspace_doubles(grid, segments))
        return IRB140_E_INVAL;
    memset(ws, 0, sizeof *ws);
    ws->mem = mem;
    ws->len = len;
    ws->grid = grid;
    ws->segments = segments;
    return IRB140_OK;
}

static double *table_of(const irb140_timing_workspace *ws, int j)
{
    return ws->mem + scratch_doubles(ws->grid) + (size_t)j * table_doubles(ws->grid);
}

int irb140_timing_profile(const irb140_timing_workspace *ws, int j, const double **sd,
                          const double **sd_limit)
{
    if (!ws || j < 0 || j >= ws->used) return IRB140_E_INVAL;
    double *tb = table_of(ws, j);
    if (sd) *sd = tb;
    if (sd_limit) *sd_limit = tb + 2 * (ws->grid + 1);
    return ws->seg_of[j];
}

/* A violation of segment k at time t (and the error from it). */
static int refuse(const irb140_trajectory *tr, int k, int code, double s, int joint, const char *limit,
                  double value, double bound, irb140_trajectory_violation *v, irb140_error *err)
{
    const irb140_segment *seg = &tr->seg[k];
    memset(v, 0, sizeof *v);
    v->code = code;
    v->segment = k;
    v->move = seg->move;
    v->line = seg->line;
    snprintf(v->name, sizeof v->name, "%s", seg->name);
    v->t = seg->t0; /* the move's start: it has no timing yet; s says where on its path */
    v->joint = joint;
    v->limit = limit;
    v->value = value;
    v->bound = bound;
    if (err) {
        char key[32];
        snprintf(key, sizeof key, "moves[%d]", seg->move);
        irb140_internal_set_error(err, code, key,
                                  "'%s' (segment %d, starting at t = %.4f s) at path parameter s = %.4f: "
                                  "joint %d: no time-optimal profile within %s: %.6g, limit %.6g",
                                  seg->name, k, seg->t0, s, joint, limit, value, bound);
        err->line = seg->line;
    }
    return code;
}

/* Why grid point i of segment k has no feasible profile: the joint whose static torque
 * (x = 0, u = 0: gravity) breaks its limit, else the first joint whose rows conflict. */
static int no_profile(const irb140_model *m, const irb140_trajectory *tr, int k, int n, int i,
                      const irb140_topp_row *row, irb140_trajectory_violation *v, irb140_error *err)
{
    const double s = (double)i / n;
    for (int j = 0; j < m->dof; ++j) {
        const irb140_topp_row *w = &row[IRB140_MAX_DOF + j];
        if (w->lo > 0.0 || w->hi < 0.0)
            /* c_j = −(lo + hi)/2 broke the solver's (1 − margin)·tau_max: name the model's limit */
            return refuse(tr, k, IRB140_E_JOINT_LIMIT, s, j + 1, "tau_max", -(w->lo + w->hi) / 2.0,
                          m->link[j].tau_max, v, err);
    }
    return refuse(tr, k, IRB140_E_JOINT_LIMIT, s, 0, "qdd_max/tau_max", 0.0, 0.0, v, err);
}

/* TOPP of pending segment k into table j: rows, solve, fraction, times, table. */
static int time_segment(const irb140_model *m, irb140_data *d, irb140_trajectory *tr, int k,
                        double scale, int interp, irb140_timing_workspace *ws, int j,
                        irb140_trajectory_violation *v, irb140_error *err)
{
    const int n = ws->grid;
    irb140_topp_row *row = (irb140_topp_row *)ws->mem;
    double *xmax = ws->mem + (size_t)(n + 1) * IRB140_TIMING_ROWS * ROW_DOUBLES;
    double *klo = xmax + (n + 1), *khi = klo + (n + 1), *x = khi + (n + 1), *u = x + (n + 1);
    double *sd = table_of(ws, j), *t = sd + (n + 1), *lim = t + (n + 1);
    int rc = irb140_timing_path_rows(m, d, tr, k, n, scale, row, xmax, 0);
    if (rc) return refuse(tr, k, rc, 0.0, 0, "reach", 0.0, 0.0, v, err);
    int where = 0;
    rc = irb140_topp_solve(n, 1.0 / n, IRB140_TIMING_ROWS, row, interp, xmax, 0, klo, khi, x, u, &where);
    if (rc == IRB140_E_UNREACHABLE)
        return no_profile(m, tr, k, n, where, row + (size_t)where * IRB140_TIMING_ROWS, v, err);
    if (rc) return rc;
    const double f = tr->seg[k].max_speed;
    for (int i = 0; i <= n; ++i) {
        x[i] *= f * f;
        lim[i] = sqrt(fmax(0.0, irb140_topp_mvc(IRB140_TIMING_ROWS, row + (size_t)i * IRB140_TIMING_ROWS,
                                                xmax[i])));
    }
    rc = irb140_topp_times(n, 1.0 / n, x, sd, t);
    if (!rc) rc = irb140_trajectory_set_table(tr, k, n, sd, t);
    if (rc) return refuse(tr, k, rc, 0.0, 0, "profile", 0.0, 0.0, v, err);
    ws->seg_of[j] = k;
    return IRB140_OK;
}

int irb140_timing_apply(const irb140_model *m, irb140_data *d, irb140_trajectory *tr,
                        const irb140_timing_options *opt, irb140_timing_workspace *ws,
                        irb140_trajectory_violation *viol, irb140_error *err)
{
    irb140_trajectory_violation vlocal;
    irb140_trajectory_violation *v = viol ? viol : &vlocal;
    memset(v, 0, sizeof *v);
    if (!m || !d || !tr || !ws || !m->finalized || tr->dof != m->dof) return IRB140_E_INVAL;
    const int grid = opt && opt->grid > 0 ? opt->grid : ws->grid;
    const double margin = opt && opt->margin != 0.0 ? fmax(0.0, opt->margin) : DEFAULT_MARGIN;
    const double dt = opt && opt->check_dt > 0.0 ? opt->check_dt : 1e-3;
    if (grid != ws->grid || tr->pending > ws->segments) {
        irb140_internal_set_error(err, IRB140_E_RANGE, "timing",
                                  "workspace for %d segments at grid %d; the trajectory has %d at grid %d",
                                  ws->segments, ws->grid, tr->pending, grid);
        return IRB140_E_RANGE;
    }
    ws->used = 0;
    for (int k = 0; k < tr->count; ++k) {
        if (!tr->seg[k].pending) continue;
        int rc = time_segment(m, d, tr, k, 1.0 - margin, !(opt && opt->collocation), ws, ws->used, v, err);
        if (rc) return rc;
        ws->used++;
    }
    int rc = irb140_trajectory_check(m, d, tr, dt, 1.0, v, err);
    if (!rc) rc = irb140_timing_check_torque(m, d, tr, dt, 1.0, 0, v, err);
    if (rc) tr->checked = 0;
    return rc;
}
