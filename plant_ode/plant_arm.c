/*
 * The arm as ODE bodies. Integrator: dWorldStep (ODE's direct "big matrix" LCP solver: exact
 * constraint solution each step, then semi-implicit Euler: velocities from forces, positions
 * from the new velocities; first order in the step). dWorldQuickStep (iterative SOR) is not
 * used: for six bodies the direct solver is cheap and its constraints do not drift.
 * ERP 0.2 corrects numerical joint drift; CFM 1e-10 keeps the joints practically rigid.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <ode/ode.h>
#include "plant_arm.h"

#define PI 3.14159265358979323846

struct plant_arm {
    int dof;
    dWorldID world;
    dBodyID body[IRB140_MAX_DOF];
    dJointID hinge[IRB140_MAX_DOF];
    double q0[IRB140_MAX_DOF];
    double prev_angle[IRB140_MAX_DOF];
    double unwrapped[IRB140_MAX_DOF];
    int has_stop[IRB140_MAX_DOF];
};

void plant_ode_init(void) { dInitODE2(0); }
void plant_ode_close(void) { dCloseODE(); }

/* Inertial data of link i in {S_i}, the payload merged into the last link (parallel axes). */
static void link_inertial(const irb140_model *m, int i, irb140_inertial *out)
{
    *out = m->link[i].body;
    if (i != m->dof - 1 || m->payload.mass <= 0.0) return;
    const irb140_inertial *a = &m->link[i].body, *b = &m->payload;
    const double M = a->mass + b->mass;
    double c[3];
    for (int k = 0; k < 3; ++k) c[k] = (a->mass * a->com[k] + b->mass * b->com[k]) / M;
    double I[6] = {0};
    const irb140_inertial *parts[2] = {a, b};
    for (int p = 0; p < 2; ++p) {
        const double d[3] = {parts[p]->com[0] - c[0], parts[p]->com[1] - c[1], parts[p]->com[2] - c[2]};
        const double mm = parts[p]->mass;
        /* matrix elements: xx, yy, zz, yz, xz, xy; I_c + m(|d|²1 − d dᵀ) */
        const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        I[0] += parts[p]->inertia[0] + mm * (dd - d[0] * d[0]);
        I[1] += parts[p]->inertia[1] + mm * (dd - d[1] * d[1]);
        I[2] += parts[p]->inertia[2] + mm * (dd - d[2] * d[2]);
        I[3] += parts[p]->inertia[3] - mm * d[1] * d[2];
        I[4] += parts[p]->inertia[4] - mm * d[0] * d[2];
        I[5] += parts[p]->inertia[5] - mm * d[0] * d[1];
    }
    out->mass = M;
    memcpy(out->com, c, sizeof c);
    memcpy(out->inertia, I, sizeof I);
}

static void make_body(plant_arm *arm, int i, const irb140_inertial *in, const irb140_transform *T)
{
    dBodyID b = dBodyCreate(arm->world);
    dMass mass;
    double mval = in->mass > 0 ? in->mass : 1e-6;
    const double *I = in->inertia;
    /* About the COM, axes of {S_i}: ODE's I11..I33 are the tensor's matrix elements. */
    if (in->mass > 0)
        dMassSetParameters(&mass, mval, 0, 0, 0, I[0], I[1], I[2], I[5], I[4], I[3]);
    else
        dMassSetParameters(&mass, mval, 0, 0, 0, 1e-9, 1e-9, 1e-9, 0, 0, 0);
    dBodySetMass(b, &mass);
    double p[3];
    for (int r = 0; r < 3; ++r)
        p[r] = T->p[r] + T->R[3 * r] * in->com[0] + T->R[3 * r + 1] * in->com[1] + T->R[3 * r + 2] * in->com[2];
    dBodySetPosition(b, p[0], p[1], p[2]);
    dMatrix3 R;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) R[4 * r + c] = T->R[3 * r + c];
        R[4 * r + 3] = 0;
    }
    dBodySetRotation(b, R);
    arm->body[i] = b;
}

static void make_hinge(plant_arm *arm, const irb140_model *m, int i, const irb140_transform *parent)
{
    dJointID j = dJointCreateHinge(arm->world, 0);
    dJointAttach(j, arm->body[i], i > 0 ? arm->body[i - 1] : 0);
    dJointSetHingeAnchor(j, parent->p[0], parent->p[1], parent->p[2]);
    dJointSetHingeAxis(j, parent->R[2], parent->R[5], parent->R[8]);
    const double lo = m->link[i].q_min - arm->q0[i], hi = m->link[i].q_max - arm->q0[i];
    if (lo > -PI + 1e-3 && hi < PI - 1e-3) {
        dJointSetHingeParam(j, dParamLoStop, lo);
        dJointSetHingeParam(j, dParamHiStop, hi);
        dJointSetHingeParam(j, dParamBounce, 0.0);
        arm->has_stop[i] = 1;
    }
    arm->hinge[i] = j;
}

/* Initial body velocities from joint velocities: ω_i = Σ_{j<=i} z_{j-1} q̇_j, v = Σ z × (p − o) q̇_j. */
static void set_velocities(plant_arm *arm, const irb140_data *d, const double *qd)
{
    for (int i = 0; i < arm->dof; ++i) {
        const dReal *p = dBodyGetPosition(arm->body[i]);
        double w[3] = {0, 0, 0}, v[3] = {0, 0, 0};
        for (int j = 0; j <= i; ++j) {
            const irb140_transform *F = &d->frame[j];
            const double z[3] = {F->R[2], F->R[5], F->R[8]};
            const double r[3] = {p[0] - F->p[0], p[1] - F->p[1], p[2] - F->p[2]};
            w[0] += z[0] * qd[j]; w[1] += z[1] * qd[j]; w[2] += z[2] * qd[j];
            v[0] += (z[1] * r[2] - z[2] * r[1]) * qd[j];
            v[1] += (z[2] * r[0] - z[0] * r[2]) * qd[j];
            v[2] += (z[0] * r[1] - z[1] * r[0]) * qd[j];
        }
        dBodySetAngularVel(arm->body[i], w[0], w[1], w[2]);
        dBodySetLinearVel(arm->body[i], v[0], v[1], v[2]);
    }
}

plant_arm *plant_arm_create(const irb140_model *m, const double *q0, const double *qd0)
{
    plant_arm *arm = calloc(1, sizeof *arm);
    if (!arm) return NULL;
    arm->dof = m->dof;
    memcpy(arm->q0, q0, sizeof(double) * (size_t)m->dof);
    arm->world = dWorldCreate();
    dWorldSetGravity(arm->world, m->gravity[0], m->gravity[1], m->gravity[2]);
    dWorldSetERP(arm->world, 0.2);
    dWorldSetCFM(arm->world, 1e-10);
    dWorldSetAutoDisableFlag(arm->world, 0);
    /* Keep ODE's per-step working memory between steps (no reallocation per step). */
    {
        dWorldStepReserveInfo r = {sizeof r, 1.2f, 65536};
        dWorldSetStepMemoryReservationPolicy(arm->world, &r);
    }
    irb140_data d;
    irb140_fk(m, &d, q0, NULL);
    for (int i = 0; i < m->dof; ++i) {
        irb140_inertial in;
        link_inertial(m, i, &in);
        make_body(arm, i, &in, &d.frame[i + 1]);
    }
    for (int i = 0; i < m->dof; ++i) make_hinge(arm, m, i, &d.frame[i]);
    if (qd0) set_velocities(arm, &d, qd0);
    return arm;
}

void plant_arm_destroy(plant_arm *arm)
{
    if (!arm) return;
    dWorldDestroy(arm->world);
    free(arm);
}

void plant_arm_step(plant_arm *arm, const double *tau, double dt)
{
    for (int i = 0; i < arm->dof; ++i) dJointAddHingeTorque(arm->hinge[i], tau[i]);
    dWorldStep(arm->world, dt);
    for (int i = 0; i < arm->dof; ++i) {
        const double a = dJointGetHingeAngle(arm->hinge[i]);
        double da = a - arm->prev_angle[i];
        if (da > PI) da -= 2 * PI;
        if (da < -PI) da += 2 * PI;
        arm->unwrapped[i] += da;
        arm->prev_angle[i] = a;
    }
}

void plant_arm_state(const plant_arm *arm, double *q, double *qd)
{
    for (int i = 0; i < arm->dof; ++i) {
        if (q) q[i] = arm->q0[i] + arm->unwrapped[i];
        if (qd) qd[i] = dJointGetHingeAngleRate(arm->hinge[i]);
    }
}

void plant_arm_brake(plant_arm *arm, int joint, double torque)
{
    dJointSetHingeParam(arm->hinge[joint], dParamCFM, dWorldGetCFM(arm->world));
    dJointSetHingeParam(arm->hinge[joint], dParamVel, 0.0);
    dJointSetHingeParam(arm->hinge[joint], dParamFMax, torque);
}

void plant_arm_armature(plant_arm *arm, int joint, double armature, double dt)
{
    dJointID j = arm->hinge[joint];
    dJointSetHingeParam(j, dParamVel, dJointGetHingeAngleRate(j));
    dJointSetHingeParam(j, dParamFMax, dInfinity);
    dJointSetHingeParam(j, dParamCFM, dt / armature);
}

int plant_arm_has_stop(const plant_arm *arm, int joint) { return arm->has_stop[joint]; }
