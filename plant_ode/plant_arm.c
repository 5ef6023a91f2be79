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
    const irb140_model *model;  /* for plant_arm_set_state(); outlives the arm */
    double com[IRB140_MAX_DOF][3]; /* body i's COM in {S_i} (payload merged) */
    dWorldID world;
    dBodyID body[IRB140_MAX_DOF];
    dJointID hinge[IRB140_MAX_DOF];
    double q0[IRB140_MAX_DOF];
    double prev_angle[IRB140_MAX_DOF];
    double unwrapped[IRB140_MAX_DOF];
    int has_stop[IRB140_MAX_DOF];
    double stop_lo[IRB140_MAX_DOF], stop_hi[IRB140_MAX_DOF]; /* relative to q0 */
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
        dJointSetHingeParam(j, dParamStopERP, 0.2); /* independent of the world's ERP */
        arm->has_stop[i] = 1;
        arm->stop_lo[i] = lo;
        arm->stop_hi[i] = hi;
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
    arm->model = m;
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
        memcpy(arm->com[i], in.com, sizeof in.com);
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
}

void plant_arm_velocities(const plant_arm *arm, double *qd)
{
    for (int i = 0; i < arm->dof; ++i) qd[i] = dJointGetHingeAngleRate(arm->hinge[i]);
}

void plant_arm_state(plant_arm *arm, double *q, double *qd)
{
    for (int i = 0; i < arm->dof; ++i) {
        const double a = dJointGetHingeAngle(arm->hinge[i]);
        double da = a - arm->prev_angle[i];
        if (da > PI) da -= 2 * PI;
        if (da < -PI) da += 2 * PI;
        arm->unwrapped[i] += da;
        arm->prev_angle[i] = a;
        if (q) q[i] = arm->q0[i] + arm->unwrapped[i];
        if (qd) qd[i] = dJointGetHingeAngleRate(arm->hinge[i]);
    }
}

/* Bodies at configuration q (the library's FK); velocities untouched. */
static void set_pose(plant_arm *arm, const double *q, irb140_data *d)
{
    irb140_fk(arm->model, d, q, NULL);
    for (int i = 0; i < arm->dof; ++i) {
        const irb140_transform *T = &d->frame[i + 1];
        const double *c = arm->com[i];
        double p[3];
        for (int r = 0; r < 3; ++r)
            p[r] = T->p[r] + T->R[3 * r] * c[0] + T->R[3 * r + 1] * c[1] + T->R[3 * r + 2] * c[2];
        dBodySetPosition(arm->body[i], p[0], p[1], p[2]);
        dMatrix3 R;
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k) R[4 * r + k] = T->R[3 * r + k];
            R[4 * r + 3] = 0;
        }
        dBodySetRotation(arm->body[i], R);
    }
    for (int i = 0; i < arm->dof; ++i) {
        arm->unwrapped[i] = q[i] - arm->q0[i];
        arm->prev_angle[i] = dJointGetHingeAngle(arm->hinge[i]);
    }
}

void plant_arm_set_state(plant_arm *arm, const double *q, const double *qd)
{
    irb140_data d;
    set_pose(arm, q, &d);
    set_velocities(arm, &d, qd);
}

void plant_arm_project(plant_arm *arm, double *q)
{
    irb140_data d;
    plant_arm_state(arm, q, NULL);
    set_pose(arm, q, &d);
}

void plant_arm_set_erp(plant_arm *arm, double erp) { dWorldSetERP(arm->world, erp); }

void plant_arm_save(const plant_arm *arm, plant_arm_snapshot *snap)
{
    for (int i = 0; i < arm->dof; ++i) {
        const dBodyID b = arm->body[i];
        memcpy(snap->pos[i], dBodyGetPosition(b), sizeof snap->pos[i]);
        memcpy(snap->quat[i], dBodyGetQuaternion(b), sizeof snap->quat[i]);
        memcpy(snap->vel[i], dBodyGetLinearVel(b), sizeof snap->vel[i]);
        memcpy(snap->avel[i], dBodyGetAngularVel(b), sizeof snap->avel[i]);
        snap->prev_angle[i] = arm->prev_angle[i];
        snap->unwrapped[i] = arm->unwrapped[i];
    }
}

void plant_arm_restore(plant_arm *arm, const plant_arm_snapshot *snap)
{
    for (int i = 0; i < arm->dof; ++i) {
        const dBodyID b = arm->body[i];
        dBodySetPosition(b, snap->pos[i][0], snap->pos[i][1], snap->pos[i][2]);
        dBodySetQuaternion(b, snap->quat[i]);
        dBodySetLinearVel(b, snap->vel[i][0], snap->vel[i][1], snap->vel[i][2]);
        dBodySetAngularVel(b, snap->avel[i][0], snap->avel[i][1], snap->avel[i][2]);
        arm->prev_angle[i] = snap->prev_angle[i];
        arm->unwrapped[i] = snap->unwrapped[i];
    }
}

void plant_arm_extrapolate(plant_arm *arm, const plant_arm_snapshot *fine, const plant_arm_snapshot *coarse)
{
    plant_arm_snapshot x = *fine;
    for (int i = 0; i < arm->dof; ++i) {
        for (int k = 0; k < 3; ++k) {
            x.pos[i][k] = 2.0 * fine->pos[i][k] - coarse->pos[i][k];
            x.vel[i][k] = 2.0 * fine->vel[i][k] - coarse->vel[i][k];
            x.avel[i][k] = 2.0 * fine->avel[i][k] - coarse->avel[i][k];
        }
        /* q and −q are the same rotation: combine in the fine one's hemisphere */
        double dot = 0, n = 0;
        for (int k = 0; k < 4; ++k) dot += fine->quat[i][k] * coarse->quat[i][k];
        const double sgn = dot < 0 ? -1.0 : 1.0;
        for (int k = 0; k < 4; ++k) {
            x.quat[i][k] = 2.0 * fine->quat[i][k] - sgn * coarse->quat[i][k];
            n += x.quat[i][k] * x.quat[i][k];
        }
        n = 1.0 / sqrt(n);
        for (int k = 0; k < 4; ++k) x.quat[i][k] *= n;
    }
    plant_arm_restore(arm, &x);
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
    /* At a stop ODE folds a powered motor into the limit row by adding ±FMax as a torque
       (an infinite one here: NaN bodies). The stop holds the joint there; no armature row. */
    if (arm->has_stop[joint]) {
        const double a = dJointGetHingeAngle(j);
        if (a <= arm->stop_lo[joint] || a >= arm->stop_hi[joint]) {
            dJointSetHingeParam(j, dParamFMax, 0.0);
            return;
        }
    }
    dJointSetHingeParam(j, dParamVel, dJointGetHingeAngleRate(j));
    dJointSetHingeParam(j, dParamFMax, dInfinity);
    dJointSetHingeParam(j, dParamCFM, dt / armature);
}

int plant_arm_near_stop(const plant_arm *arm, const double *q, double margin)
{
    for (int i = 0; i < arm->dof; ++i) {
        if (!arm->has_stop[i]) continue;
        const double a = q[i] - arm->q0[i];
        if (a < arm->stop_lo[i] + margin || a > arm->stop_hi[i] - margin) return 1;
    }
    return 0;
}

int plant_arm_has_stop(const plant_arm *arm, int joint) { return arm->has_stop[joint]; }
