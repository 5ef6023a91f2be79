/*
 * The model's torque feed-forward for drives with their own loops (feedforward.h): one RNEA
 * pass on the reference, then the lead that undoes the current loop's first-order lag.
 */
#include <math.h>
#include <string.h>
#include "irb140/control/feedforward.h"
#include "irb140/dynamics/dynamics.h"

void irb140_feedforward_config_default(irb140_feedforward_config *cfg, const irb140_model *model)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->dof = model ? model->dof : 0;
    cfg->terms = IRB140_FF_ALL;
}

void irb140_feedforward_reset(irb140_feedforward_state *st) { memset(st, 0, sizeof *st); }

static int check(const irb140_feedforward_config *cfg, const irb140_model *m, const irb140_reference *ref, double dt)
{
    if (cfg->dof != m->dof || !(dt > 0.0) || !isfinite(dt)) return IRB140_E_INVAL;
    for (int i = 0; i < m->dof; ++i) {
        if (!(cfg->lag[i] >= 0.0) || !isfinite(cfg->lag[i])) return IRB140_E_INVAL;
        if (!isfinite(ref->q[i]) || !isfinite(ref->qd[i]) || !isfinite(ref->qdd[i])) return IRB140_E_NONFINITE;
    }
    return 0;
}

/* τ_id: the rigid-body and friction terms chosen, in one pass (a term left out is zeroed). */
static int inverse_dynamics(const irb140_feedforward_config *cfg, const irb140_model *m, irb140_data *d,
                            const irb140_reference *ref, double *tau)
{
    const int n = m->dof;
    if (!(cfg->terms & (IRB140_FF_RIGID_BODY | IRB140_FF_FRICTION))) {
        memset(tau, 0, (size_t)n * sizeof tau[0]);
        return 0;
    }
    irb140_rnea_options opt;
    memset(&opt, 0, sizeof opt);
    opt.no_friction = !(cfg->terms & IRB140_FF_FRICTION);
    int rc = irb140_rnea_ext(m, d, ref->q, ref->qd, ref->qdd, &opt, tau);
    if (rc || (cfg->terms & IRB140_FF_RIGID_BODY)) return rc;
    /* friction alone: F(q̇*) */
    return irb140_friction_sign(m, ref->qd, tau);
}

int irb140_feedforward_step(const irb140_feedforward_config *cfg, irb140_feedforward_state *st,
                            const irb140_model *model, irb140_data *data,
                            const irb140_reference *ref, double dt, double *tau)
{
    if (!cfg || !st || !model || !data || !ref || !tau || !model->finalized) return IRB140_E_INVAL;
    int rc = check(cfg, model, ref, dt);
    if (rc) return rc;
    double id[IRB140_MAX_DOF];
    rc = inverse_dynamics(cfg, model, data, ref, id);
    if (rc) return rc;
    const int lead = (cfg->terms & IRB140_FF_LAG) && st->primed;
    for (int i = 0; i < model->dof; ++i) {
        tau[i] = id[i] + (lead ? cfg->lag[i] * (id[i] - st->tau_prev[i]) / dt : 0.0);
        st->tau_prev[i] = id[i];
    }
    st->primed = 1;
    return 0;
}

int irb140_feedforward_terms_parse(const char *text, unsigned *terms)
{
    static const struct { const char *name; unsigned bits; } names[] = {
        {"all", IRB140_FF_ALL}, {"none", 0}, {"rigid", IRB140_FF_RIGID_BODY},
        {"friction", IRB140_FF_FRICTION}, {"lag", IRB140_FF_LAG}};
    if (!text || !terms) return -1;
    unsigned out = 0;
    const char *p = text;
    for (;;) {
        const size_t len = strcspn(p, ",");
        size_t k = 0;
        while (k < sizeof names / sizeof names[0] && (strlen(names[k].name) != len || strncmp(p, names[k].name, len)))
            ++k;
        if (k == sizeof names / sizeof names[0]) return -1;
        out |= names[k].bits;
        if (!p[len]) break;
        p += len + 1;
    }
    *terms = out;
    return 0;
}
