/*
 * irb140-drive-gains: the drives' loop gains from a model (the identified one) by loop
 * shaping, with their margins and step responses over the workspace (loop_design.h;
 * docs/controllers.md, "Drive loops").
 *
 *   irb140-drive-gains [--model FILE] [--drives FILE] [--profile NAME] [--grid N] [--pm DEG]
 *                      [--ratio R] [--csv FILE]
 *
 * Prints per joint the inertia range, the gains (as drive-file keys), the velocity and
 * position loops' gain and phase margins at J_min and J_max, and the small-signal step's
 * overshoot and settling time; --csv writes the step responses (one column per joint and
 * inertia, q/step against t).
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "cli.h"
#include "loop_design.h"

typedef struct options {
    const char *model, *drives, *profile, *csv;
    int grid;
    loop_spec spec;
} options;

static int parse(int argc, char **argv, options *o)
{
    static const struct option longs[] = {{"model", required_argument, 0, 'm'}, {"drives", required_argument, 0, 'd'},
                                          {"profile", required_argument, 0, 'p'}, {"grid", required_argument, 0, 'g'},
                                          {"pm", required_argument, 0, 'P'},      {"ratio", required_argument, 0, 'r'},
                                          {"csv", required_argument, 0, 'c'},     {"help", no_argument, 0, 'h'},
                                          {0, 0, 0, 0}};
    *o = (options){"models/irb140.yaml", "models/irb140-drives.yaml", "realistic", NULL, 9, {55.0, 4.0}};
    int c;
    while ((c = getopt_long(argc, argv, "m:d:p:g:P:r:c:h", longs, NULL)) != -1) {
        switch (c) {
        case 'm': o->model = optarg; break;
        case 'd': o->drives = optarg; break;
        case 'p': o->profile = optarg; break;
        case 'g': o->grid = atoi(optarg); break;
        case 'P': o->spec.pm_deg = atof(optarg); break;
        case 'r': o->spec.position_ratio = atof(optarg); break;
        case 'c': o->csv = optarg; break;
        default:
            fprintf(c == 'h' ? stdout : stderr, "usage: irb140-drive-gains [--model FILE] [--drives FILE] "
                                                "[--profile NAME] [--grid N] [--pm DEG] [--ratio R] [--csv FILE]\n");
            exit(c == 'h' ? 0 : 2);
        }
    }
    if (o->grid < 2 || o->grid > 15 || !(o->spec.pm_deg > 0 && o->spec.pm_deg < 90) || !(o->spec.position_ratio >= 1)) {
        fprintf(stderr, "irb140-drive-gains: --grid must be 2..15, --pm in (0, 90) degrees, --ratio >= 1\n");
        return 2;
    }
    return 0;
}

/* The joint as its drive sees it: inertia J (see main), the model's viscous friction when it
   has one (an identified model), else the drive file's. */
static loop_plant plant_of(const irb140_model *m, const irb140_drive_profile *p, int i, double J)
{
    const irb140_drive_params *d = &p->joint[i];
    const double rate = d->loop_rate > 0 ? d->loop_rate : IRB140_DRIVE_DEFAULT_LOOP_RATE;
    return (loop_plant){J, m->link[i].viscous > 0 ? m->link[i].viscous : d->viscous, d->current_time_constant, 1.0 / rate};
}

static void print_joint(int i, const loop_plant *lo, const loop_plant *hi, const irb140_drive_loop_gains *g,
                        double *trace_lo, double *trace_hi, double duration)
{
    const loop_plant *pl[2] = {lo, hi};
    double *tr[2] = {trace_lo, trace_hi};
    for (int k = 0; k < 2; ++k) {
        loop_margins v, p;
        loop_step s;
        loop_margins_of(pl[k], g, 0, &v);
        loop_margins_of(pl[k], g, 1, &p);
        loop_step_response(pl[k], g, duration, tr[k], &s);
        printf("| %d | %s %.4g | %.1f Hz | %.2f (%.1f dB) | %.1f° | %.1f Hz | %.2f (%.1f dB) | %.1f° | %.1f %% | %.1f ms "
               "| %.1f ms |\n",
               i + 1, k ? "max" : "min", pl[k]->J, v.wc / (2 * 3.14159265358979323846), v.gm, 20 * log10(v.gm), v.pm_deg, p.wc / (2 * M_PI),
               p.gm, 20 * log10(p.gm), p.pm_deg, 100 * s.overshoot, 1e3 * s.settle, 1e3 * loop_settle_bound(g));
    }
}

int main(int argc, char **argv)
{
    options o;
    if (parse(argc, argv, &o)) return 2;
    irb140_model m;
    irb140_drive_profile p;
    if (cli_load_model("irb140-drive-gains", o.model, &m) || cli_load_drive_profile("irb140-drive-gains", o.drives, o.profile, &p))
        return 1;
    /* a model with drive terms (identified, or irb140-ident prior) has the armature in M already,
       where identification may have lumped it into a link's inertia (joint 1: Izz_1 + A_1);
       the nominal model has none: the drive file's N²·J_r is added */
    irb140_drive_profile inertia = p;
    int has_drive_terms = 0;
    for (int i = 0; i < m.dof; ++i) has_drive_terms |= m.link[i].armature > 0;
    for (int i = 0; has_drive_terms && i < m.dof; ++i) inertia.joint[i].rotor_inertia = 0;
    double jmin[IRB140_MAX_DOF], jmax[IRB140_MAX_DOF];
    if (loop_inertia_range(&m, &inertia, o.grid, jmin, jmax)) { fprintf(stderr, "irb140-drive-gains: CRBA failed\n"); return 1; }
    printf("# irb140-drive-gains --model %s --drives %s --profile %s --grid %d --pm %g --ratio %g\n", o.model, o.drives,
           o.profile, o.grid, o.spec.pm_deg, o.spec.position_ratio);
    irb140_drive_loop_gains g[IRB140_MAX_DOF];
    double duration = 0;
    for (int i = 0; i < m.dof; ++i) {
        const loop_plant lo = plant_of(&m, &p, i, jmin[i]), hi = plant_of(&m, &p, i, jmax[i]);
        loop_design(&lo, &hi, &o.spec, m.link[i].tau_max, &g[i]);
        duration = fmax(duration, 3.0 * loop_settle_bound(&g[i]));
        printf("# joint %d: J %.5g..%.5g kg·m², T_c %.3g ms, T_d %.3g ms -> position_gain: %.4g, velocity_gain: %.4g, "
               "velocity_integral_time: %.4g\n", i + 1, jmin[i], jmax[i], lo.tc * 1e3, lo.td * 1e3, g[i].kp, g[i].kv, g[i].ti);
    }
    printf("| joint | J [kg·m²] | velocity loop crossover | GM | PM | position loop crossover | GM | PM | step overshoot "
           "| settling (2 %%) | bound 2·ln50/K_p |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    const int ticks = (int)lround(duration / plant_of(&m, &p, 0, 1).td);
    double *trace = calloc((size_t)ticks * 2 * (size_t)m.dof, sizeof *trace);
    if (!trace) return 1;
    for (int i = 0; i < m.dof; ++i) {
        const loop_plant lo = plant_of(&m, &p, i, jmin[i]), hi = plant_of(&m, &p, i, jmax[i]);
        print_joint(i, &lo, &hi, &g[i], trace + (size_t)ticks * (2 * i), trace + (size_t)ticks * (2 * i + 1), duration);
    }
    if (o.csv) {
        FILE *f = fopen(o.csv, "w");
        if (!f) { perror(o.csv); return 1; }
        fprintf(f, "t");
        for (int i = 0; i < m.dof; ++i) fprintf(f, ",j%d_min,j%d_max", i + 1, i + 1);
        fprintf(f, "\n");
        for (int k = 0; k < ticks; ++k) {
            fprintf(f, "%.6g", (k + 1) * plant_of(&m, &p, 0, 1).td);
            for (int c = 0; c < 2 * m.dof; ++c) fprintf(f, ",%.6g", trace[(size_t)ticks * c + k]);
            fprintf(f, "\n");
        }
        fclose(f);
    }
    free(trace);
    return 0;
}
