/*
 * The drive model of drive.h: friction, current loop with limit, encoder and current-sense
 * quantisation, seeded noise (splitmix64 + Box-Muller, no libc state).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "drive/drive_internal.h"
#include "irb140/drive/drive.h"
#include "irb140/drive/drive_protocol.h"

#define TWO_PI (2.0 * IRB140_PI)

void irb140_drive_profile_ideal(int dof, irb140_drive_profile *p)
{
    memset(p, 0, sizeof *p);
    snprintf(p->name, sizeof p->name, "ideal");
    p->dof = dof < 0 ? 0 : dof > IRB140_MAX_DOF ? IRB140_MAX_DOF : dof;
    for (int i = 0; i < IRB140_MAX_DOF; ++i) {
        irb140_drive_params *j = &p->joint[i];
        j->gear_ratio = 1.0;
        /* wrist: 1 A = 0.01 N·m, so that the protocol's 0.1 mA step is 1 µN·m — the wrist's
           inertias (down to 1e-5 kg·m²) need torques that fine to track to the µrad */
        j->torque_constant = i < 3 ? 1.0 : 0.01;
        j->coulomb_velocity = 0.005;
        j->encoder_counts = 16777216.0; /* 2^24: 0.37 µrad, far below the thesis model's errors */
        /* the CiA 402 drive's (models/irb140-drives.yaml says why these values) */
        static const double rated[6] = {10, 10, 10, 0.3, 0.3, 0.15}, kv[6] = {300, 400, 100, 3, 0.5, 0.002};
        j->rated_torque = rated[i];
        j->position_gain = 50;
        j->velocity_gain = kv[i];
        j->velocity_integral_time = 0.02;
    }
}

static int bad(irb140_error *err, int joint, const char *key, const char *why, double v)
{
    char k[64];
    snprintf(k, sizeof k, "joints[%d].%s", joint, key);
    irb140_internal_set_error(err, IRB140_E_MODEL, k, "%s (got %g)", why, v);
    return IRB140_E_MODEL;
}

int irb140_drive_profile_validate(const irb140_drive_profile *p, irb140_error *err)
{
    if (!p || p->dof < 1 || p->dof > IRB140_MAX_DOF) {
        irb140_internal_set_error(err, IRB140_E_MODEL, "joints", "need 1..6 joints");
        return IRB140_E_MODEL;
    }
    for (int i = 0; i < p->dof; ++i) {
        const irb140_drive_params *j = &p->joint[i];
        const double v[] = {j->gear_ratio, j->torque_constant, j->rotor_inertia, j->viscous,
                            j->coulomb, j->coulomb_velocity, j->current_limit,
                            j->current_time_constant, j->encoder_counts, j->current_lsb,
                            j->current_noise, j->rated_torque, j->position_gain, j->velocity_gain,
                            j->velocity_integral_time, j->loop_rate};
        static const char *const names[] = {"gear_ratio", "torque_constant", "rotor_inertia",
                                            "viscous", "coulomb", "coulomb_velocity",
                                            "current_limit", "current_time_constant",
                                            "encoder_counts", "current_lsb", "current_noise",
                                            "rated_torque", "position_gain", "velocity_gain",
                                            "velocity_integral_time", "loop_rate"};
        for (int k = 0; k < 16; ++k) {
            if (!isfinite(v[k])) return bad(err, i, names[k], "not a finite number", v[k]);
            if (v[k] < 0) return bad(err, i, names[k], "must not be negative", v[k]);
        }
        if (!(j->gear_ratio > 0)) return bad(err, i, "gear_ratio", "must be > 0", j->gear_ratio);
        if (!(j->torque_constant > 0))
            return bad(err, i, "torque_constant", "must be > 0", j->torque_constant);
        if (!(j->coulomb_velocity > 0))
            return bad(err, i, "coulomb_velocity", "must be > 0", j->coulomb_velocity);
        if (j->encoder_counts < 1 || j->encoder_counts != floor(j->encoder_counts) ||
            j->encoder_counts > 1 << 30)
            return bad(err, i, "encoder_counts", "must be an integer in 1..2^30", j->encoder_counts);
        if (j->current_limit > IRB140_CURRENT_MAX)
            return bad(err, i, "current_limit", "exceeds the protocol's 1000 A", j->current_limit);
    }
    return IRB140_OK;
}

void irb140_drive_apply_to_model(const irb140_drive_profile *p, irb140_model *m)
{
    for (int i = 0; i < m->dof && i < p->dof; ++i) {
        m->link[i].armature = irb140_drive_armature(&p->joint[i]);
        m->link[i].viscous = p->joint[i].viscous;
        m->link[i].coulomb = p->joint[i].coulomb;
    }
}

double irb140_drive_armature(const irb140_drive_params *p)
{
    return p->gear_ratio * p->gear_ratio * p->rotor_inertia;
}

double irb140_drive_friction_tanh(const irb140_drive_params *p, double qd)
{
    return p->viscous * qd + p->coulomb * tanh(qd / p->coulomb_velocity);
}

double irb140_drive_torque_of_current(const irb140_drive_params *p, double i)
{
    return p->gear_ratio * p->torque_constant * i;
}

double irb140_drive_current_of_torque(const irb140_drive_params *p, double tau)
{
    return tau / (p->gear_ratio * p->torque_constant);
}

/* splitmix64 */
static uint64_t next_u64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double uniform01(uint64_t *s) { return ((next_u64(s) >> 11) + 0.5) * (1.0 / 9007199254740992.0); }

static double gaussian(uint64_t *s)
{
    const double u = uniform01(s), v = uniform01(s);
    return sqrt(-2.0 * log(u)) * cos(TWO_PI * v);
}

void irb140_drive_model_state_init(irb140_drive_model_state *s, uint64_t seed)
{
    s->current = 0.0;
    s->limited = 0;
    s->rng = seed;
}

void irb140_drive_current_step(const irb140_drive_params *p, irb140_drive_model_state *s,
                               double i_cmd, double dt)
{
    double ref = i_cmd;
    s->limited = 0;
    if (p->current_limit > 0 && fabs(ref) > p->current_limit) {
        ref = copysign(p->current_limit, ref);
        s->limited = 1;
    }
    if (p->current_time_constant <= 0) {
        s->current = ref;
    } else {
        s->current += (ref - s->current) * -expm1(-dt / p->current_time_constant);
    }
}

double irb140_drive_current_measured(const irb140_drive_params *p, irb140_drive_model_state *s)
{
    double i = s->current;
    if (p->current_noise > 0) i += p->current_noise * gaussian(&s->rng);
    if (p->current_lsb > 0) i = p->current_lsb * nearbyint(i / p->current_lsb);
    return i;
}

int irb140_drive_encoder_of_position(const irb140_drive_params *p, double q, int32_t *counts)
{
    const double c = floor(q * p->gear_ratio * p->encoder_counts / TWO_PI);
    if (!(c > (double)INT32_MIN && c <= (double)INT32_MAX)) return IRB140_E_RANGE;
    *counts = (int32_t)c;
    return IRB140_OK;
}

int irb140_drive_encoder_of_velocity(const irb140_drive_params *p, double qd, int32_t *cps)
{
    const double c = nearbyint(qd * p->gear_ratio * p->encoder_counts / TWO_PI);
    if (!(fabs(c) <= IRB140_VELOCITY_RAW_MAX)) return IRB140_E_RANGE;
    *cps = (int32_t)c;
    return IRB140_OK;
}

double irb140_drive_position_of_encoder(const irb140_drive_params *p, int32_t counts)
{
    return ((double)counts + 0.5) * TWO_PI / (p->gear_ratio * p->encoder_counts);
}

double irb140_drive_velocity_of_encoder(const irb140_drive_params *p, int32_t cps)
{
    return (double)cps * TWO_PI / (p->gear_ratio * p->encoder_counts);
}
