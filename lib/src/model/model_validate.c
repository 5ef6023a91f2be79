/*
 * Validation of a robot description. Keys are the model file's paths (docs/model-file.md),
 * zero-based, e.g. links[2].limits.q_min, so that the loader can point at the line.
 */
#include <stdio.h>
#include <string.h>
#include "model/model_internal.h"

/* Eigenvalues of a symmetric 3x3 {xx,yy,zz,yz,xz,xy}, ascending (closed form). */
static void sym3_eigenvalues(const double I[6], double ev[3])
{
    const double a = I[0], b = I[1], c = I[2], yz = I[3], xz = I[4], xy = I[5];
    const double p1 = xy * xy + xz * xz + yz * yz;
    const double q = (a + b + c) / 3.0;
    if (p1 <= 1e-300 * (a * a + b * b + c * c + 1e-300)) {
        ev[0] = a; ev[1] = b; ev[2] = c;
    } else {
        const double p2 = (a - q) * (a - q) + (b - q) * (b - q) + (c - q) * (c - q) + 2.0 * p1;
        const double p = sqrt(p2 / 6.0);
        /* B = (A − qI)/p, r = det(B)/2 */
        const double B0 = (a - q) / p, B1 = (b - q) / p, B2 = (c - q) / p;
        const double Bxy = xy / p, Bxz = xz / p, Byz = yz / p;
        double r = (B0 * (B1 * B2 - Byz * Byz) - Bxy * (Bxy * B2 - Byz * Bxz) +
                    Bxz * (Bxy * Byz - B1 * Bxz)) / 2.0;
        if (r < -1.0) r = -1.0;
        if (r > 1.0) r = 1.0;
        const double phi = acos(r) / 3.0;
        ev[2] = q + 2.0 * p * cos(phi);
        ev[0] = q + 2.0 * p * cos(phi + 2.0 * IRB140_PI / 3.0);
        ev[1] = 3.0 * q - ev[0] - ev[2];
    }
    /* sort ascending */
    for (int i = 0; i < 2; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (ev[j] < ev[i]) { double t = ev[i]; ev[i] = ev[j]; ev[j] = t; }
}

static int check_finite(const double *x, int n, irb140_error *err, const char *key)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(x[i])) {
            irb140_internal_set_error(err, IRB140_E_MODEL, key, "value %s is not a finite number",
                                      isnan(x[i]) ? "NaN" : "Inf");
            return IRB140_E_MODEL;
        }
    return IRB140_OK;
}

/* Key of a body's field: "prefix.field", or "field" alone for an empty prefix (a payload file). */
static void body_key(char *key, size_t size, const char *prefix, const char *field)
{
    snprintf(key, size, "%s%s%s", prefix, prefix[0] ? "." : "", field);
}

static int check_body(const irb140_inertial *b, irb140_error *err, const char *prefix)
{
    char key[128];
    body_key(key, sizeof key, prefix, "mass");
    if (check_finite(&b->mass, 1, err, key)) return IRB140_E_MODEL;
    if (b->mass < 0.0) {
        irb140_internal_set_error(err, IRB140_E_MODEL, key, "mass %g kg is negative", b->mass);
        return IRB140_E_MODEL;
    }
    body_key(key, sizeof key, prefix, "com");
    if (check_finite(b->com, 3, err, key)) return IRB140_E_MODEL;
    body_key(key, sizeof key, prefix, "inertia");
    if (check_finite(b->inertia, 6, err, key)) return IRB140_E_MODEL;

    double ev[3];
    sym3_eigenvalues(b->inertia, ev);
    const double scale = fabs(ev[2]) + 1e-300;
    const double tol = 1e-12 * scale;
    if (b->mass > 0.0 ? ev[0] <= tol : ev[0] < -tol) {
        irb140_internal_set_error(err, IRB140_E_MODEL, key,
                                  "inertia tensor is not positive definite (principal moments "
                                  "%.6g, %.6g, %.6g kg*m^2)", ev[0], ev[1], ev[2]);
        return IRB140_E_MODEL;
    }
    if (b->mass == 0.0 && ev[2] > 0.0) {
        irb140_internal_set_error(err, IRB140_E_MODEL, key,
                                  "a body of zero mass must have zero inertia");
        return IRB140_E_MODEL;
    }
    /* Triangle inequality of the principal moments: the largest is at most the sum of the others. */
    if (ev[0] + ev[1] < ev[2] - 1e-9 * scale) {
        irb140_internal_set_error(err, IRB140_E_MODEL, key,
                                  "principal moments %.6g, %.6g, %.6g break the triangle "
                                  "inequality (%.6g + %.6g < %.6g)",
                                  ev[0], ev[1], ev[2], ev[0], ev[1], ev[2]);
        return IRB140_E_MODEL;
    }
    return IRB140_OK;
}

static int positive(double v, irb140_error *err, const char *key, const char *what)
{
    if (check_finite(&v, 1, err, key)) return IRB140_E_MODEL;
    if (!(v > 0.0)) {
        irb140_internal_set_error(err, IRB140_E_MODEL, key, "%s %g must be positive", what, v);
        return IRB140_E_MODEL;
    }
    return IRB140_OK;
}

static int non_negative(double v, irb140_error *err, const char *key, const char *what)
{
    if (check_finite(&v, 1, err, key)) return IRB140_E_MODEL;
    if (v < 0.0) {
        irb140_internal_set_error(err, IRB140_E_MODEL, key, "%s %g must not be negative", what, v);
        return IRB140_E_MODEL;
    }
    return IRB140_OK;
}

int irb140_payload_validate(const irb140_inertial *payload, irb140_error *err)
{
    if (!payload) return IRB140_E_INVAL;
    return check_body(payload, err, "");
}

int irb140_model_validate(const irb140_model *m, irb140_error *err)
{
    if (!m) return IRB140_E_INVAL;
    if (m->dof < 1 || m->dof > IRB140_MAX_DOF) {
        irb140_internal_set_error(err, IRB140_E_MODEL, "links",
                                  "%d links given, a model has 1 to %d", m->dof, IRB140_MAX_DOF);
        return IRB140_E_MODEL;
    }
    if (check_finite(m->gravity, 3, err, "gravity")) return IRB140_E_MODEL;
    if (non_negative(m->tool_length, err, "tool_length", "tool length")) return IRB140_E_MODEL;
    if (check_body(&m->payload, err, "payload")) return IRB140_E_MODEL;

    char key[128];
    for (int i = 0; i < m->dof; ++i) {
        const irb140_link *l = &m->link[i];
        const double dh[4] = {l->theta_offset, l->d, l->a, l->alpha};
        static const char *const dh_names[4] = {"theta_offset", "d", "a", "alpha"};
        for (int k = 0; k < 4; ++k) {
            snprintf(key, sizeof key, "links[%d].dh.%s", i, dh_names[k]);
            if (check_finite(&dh[k], 1, err, key)) return IRB140_E_MODEL;
        }
        snprintf(key, sizeof key, "links[%d]", i);
        if (check_body(&l->body, err, key)) return IRB140_E_MODEL;

        snprintf(key, sizeof key, "links[%d].limits.q_min", i);
        if (check_finite(&l->q_min, 1, err, key)) return IRB140_E_MODEL;
        snprintf(key, sizeof key, "links[%d].limits.q_max", i);
        if (check_finite(&l->q_max, 1, err, key)) return IRB140_E_MODEL;
        if (!(l->q_min < l->q_max)) {
            irb140_internal_set_error(err, IRB140_E_MODEL, key,
                                      "joint %d range is inverted or empty: q_min %g >= q_max %g rad",
                                      i + 1, l->q_min, l->q_max);
            return IRB140_E_MODEL;
        }
        snprintf(key, sizeof key, "links[%d].limits.qd_max", i);
        if (positive(l->qd_max, err, key, "velocity limit")) return IRB140_E_MODEL;
        snprintf(key, sizeof key, "links[%d].limits.qdd_max", i);
        if (positive(l->qdd_max, err, key, "acceleration limit")) return IRB140_E_MODEL;
        snprintf(key, sizeof key, "links[%d].limits.tau_max", i);
        if (positive(l->tau_max, err, key, "torque limit")) return IRB140_E_MODEL;
        snprintf(key, sizeof key, "links[%d].limits.slew_max", i);
        if (positive(l->slew_max, err, key, "slew-rate limit")) return IRB140_E_MODEL;
        snprintf(key, sizeof key, "links[%d].drive.armature", i);
        if (non_negative(l->armature, err, key, "armature")) return IRB140_E_MODEL;
        snprintf(key, sizeof key, "links[%d].drive.viscous", i);
        if (non_negative(l->viscous, err, key, "viscous friction")) return IRB140_E_MODEL;
        snprintf(key, sizeof key, "links[%d].drive.coulomb", i);
        if (non_negative(l->coulomb, err, key, "Coulomb friction")) return IRB140_E_MODEL;
    }
    return IRB140_OK;
}
