/*
 * The library against Pinocchio on the same robot, in one process.
 *
 * Pinocchio's algorithms are compiled header-only in this translation unit (the headers of
 * the PyPI package `pin`, see CMakeLists.txt), with the same optimisation flags as the
 * library. The IRB 140 is built from the project's model file: joint i of Pinocchio is a
 * revolute-z joint placed at Tz(d_{i-1})·Tx(a_{i-1})·Rx(α_{i-1})·Rz(θ_offset_i) in joint
 * i−1, so its frame is the library's joint frame B_i (model.h); link i's inertia, given in
 * {S_i} = B_i·Tz(d_i)·Tx(a_i)·Rx(α_i), is transformed into B_i; the payload is merged into
 * link n; the TCP is a frame on joint n at Tz(d_n)·Tx(a_n)·Rx(α_n)·Tz(tool_length).
 *
 * Usage: bench-pinocchio [--check] [-m MODEL.yaml] [--states N] [--rounds R] [--calls C]
 *   --check: only the agreement check (the ctest test), exit 1 on any disagreement.
 *
 * Timing: for R rounds, each function is timed over C calls of the library, then C calls of
 * Pinocchio, on the same states (interleaved); the table gives the median, min and max of the
 * per-round ns per call and the median (min, max) of the per-round ratios library/Pinocchio.
 */
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pinocchio/multibody.hpp"
#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/frames.hpp"
#include "pinocchio/algorithm/jacobian.hpp"
#include "pinocchio/algorithm/kinematics.hpp"
#include "pinocchio/algorithm/rnea.hpp"

#include <time.h>
#include <unistd.h>

extern "C" {
#include "irb140/irb140.h"
}

namespace pin = pinocchio;

#ifndef IRB140_PIN_MODEL
#define IRB140_PIN_MODEL "models/irb140.yaml"
#endif

namespace {

double now_ns()
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

volatile double g_sink;

double uniform(unsigned long long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

pin::SE3 dh_link(double d, double a, double alpha)
{
    /* Tz(d)·Tx(a)·Rx(α) */
    Eigen::Matrix3d R = Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
    return pin::SE3(R, Eigen::Vector3d(a, 0.0, d));
}

pin::Inertia inertia_of(const irb140_inertial &b)
{
    double I[9];
    irb140_inertia_to_matrix(b.inertia, I);
    Eigen::Matrix3d Ic;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Ic(r, c) = I[3 * r + c];
    return pin::Inertia(b.mass, Eigen::Vector3d(b.com[0], b.com[1], b.com[2]), Ic);
}

struct Robot {
    pin::Model model;
    pin::FrameIndex tool = 0;
};

Robot build_pinocchio(const irb140_model &m)
{
    Robot rb;
    pin::Model &pm = rb.model;
    pm.gravity = pin::Motion(Eigen::Vector3d(m.gravity[0], m.gravity[1], m.gravity[2]),
                             Eigen::Vector3d::Zero());
    pin::JointIndex parent = 0;
    for (int i = 0; i < m.dof; ++i) {
        const irb140_link &l = m.link[i];
        pin::SE3 place = pin::SE3::Identity();
        if (i > 0) {
            const irb140_link &p = m.link[i - 1];
            place = dh_link(p.d, p.a, p.alpha);
        }
        place = place * pin::SE3(Eigen::AngleAxisd(l.theta_offset, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                 Eigen::Vector3d::Zero());
        const pin::JointIndex j =
            pm.addJoint(parent, pin::JointModelRZ(), place, "joint" + std::to_string(i + 1));
        /* {S_i} in B_i */
        const pin::SE3 S = dh_link(l.d, l.a, l.alpha);
        pin::Inertia I = S.act(inertia_of(l.body));
        if (i == m.dof - 1 && m.payload.mass > 0.0) I += S.act(inertia_of(m.payload));
        pm.appendBodyToJoint(j, I, pin::SE3::Identity());
        pm.armature[i] = l.armature;
        parent = j;
    }
    const irb140_link &last = m.link[m.dof - 1];
    const pin::SE3 tcp = dh_link(last.d, last.a, last.alpha) *
                         pin::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, m.tool_length));
    rb.tool = pm.addFrame(pin::Frame("tcp", parent, tcp, pin::OP_FRAME));
    return rb;
}

const int MAXS = 4096;

struct Ctx {
    irb140_model m;
    irb140_data d;
    Robot rb;
    pin::Data *pd = nullptr;
    int states = 1024;
    int mask = 1023;
    std::vector<Eigen::VectorXd> q, qd, qdd, tau;
    std::vector<std::array<double, 6>> cq, cqd, cqdd, ctau;
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
};

double friction(const irb140_link &l, double v)
{
    return l.viscous * v + l.coulomb * ((v > 0.0) - (v < 0.0));
}

/* ---- the agreement check ---- */
struct Err {
    const char *name;
    double max_abs = 0.0;
    double max_rel = 0.0;
    int bad = 0;
};

void compare(Err &e, const double *ours, const double *theirs, int n, double tol)
{
    for (int k = 0; k < n; ++k) {
        const double diff = std::fabs(ours[k] - theirs[k]);
        const double scale = std::max(1.0, std::fabs(theirs[k]));
        e.max_abs = std::max(e.max_abs, diff);
        e.max_rel = std::max(e.max_rel, diff / scale);
        if (!(diff <= tol * scale)) ++e.bad;
    }
}

int check(Ctx &c, double tol)
{
    const int n = c.m.dof;
    pin::Data &pd = *c.pd;
    Err ef{"fk tcp (R, p)"}, ej{"jacobian 6xn"}, er{"rnea"}, em{"crba M"}, ea{"aba"}, eg{"gravity"};
    for (int s = 0; s < c.states; ++s) {
        const double *q = c.cq[s].data(), *qd = c.cqd[s].data(), *qdd = c.cqdd[s].data(),
                     *tau = c.ctau[s].data();
        /* FK of the TCP */
        irb140_transform T;
        irb140_fk(&c.m, &c.d, q, &T);
        pin::forwardKinematics(c.rb.model, pd, c.q[s]);
        pin::updateFramePlacement(c.rb.model, pd, c.rb.tool);
        const pin::SE3 &P = pd.oMf[c.rb.tool];
        double ours[12], theirs[12];
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k) {
                ours[3 * r + k] = T.R[3 * r + k];
                theirs[3 * r + k] = P.rotation()(r, k);
            }
            ours[9 + r] = T.p[r];
            theirs[9 + r] = P.translation()(r);
        }
        compare(ef, ours, theirs, 12, tol);
        /* Jacobian at the TCP, [v; w] in the base frame */
        double J[6 * IRB140_MAX_DOF], Jp[6 * IRB140_MAX_DOF];
        irb140_jacobian(&c.m, &c.d, q, J);
        c.J.setZero();
        pin::computeFrameJacobian(c.rb.model, pd, c.q[s], c.rb.tool, pin::LOCAL_WORLD_ALIGNED, c.J);
        for (int r = 0; r < 6; ++r)
            for (int k = 0; k < n; ++k) Jp[r * n + k] = c.J(r, k);
        compare(ej, J, Jp, 6 * n, tol);
        /* RNEA (Pinocchio has no joint friction: add the model's F(q̇)) */
        double t[IRB140_MAX_DOF], tp[IRB140_MAX_DOF];
        irb140_rnea(&c.m, &c.d, q, qd, qdd, t);
        pin::rnea(c.rb.model, pd, c.q[s], c.qd[s], c.qdd[s]);
        for (int k = 0; k < n; ++k)
            tp[k] = pd.tau(k) + c.rb.model.armature[k] * qdd[k] + friction(c.m.link[k], qd[k]);
        compare(er, t, tp, n, tol);
        /* gravity */
        irb140_gravity(&c.m, &c.d, q, t);
        pin::computeGeneralizedGravity(c.rb.model, pd, c.q[s]);
        for (int k = 0; k < n; ++k) tp[k] = pd.g(k);
        compare(eg, t, tp, n, tol);
        /* CRBA: Pinocchio fills the upper triangle */
        double M[IRB140_MAX_DOF * IRB140_MAX_DOF], Mp[IRB140_MAX_DOF * IRB140_MAX_DOF];
        irb140_crba(&c.m, &c.d, q, M);
        pin::crba(c.rb.model, pd, c.q[s]);
        for (int r = 0; r < n; ++r)
            for (int k = 0; k < n; ++k) Mp[r * n + k] = r <= k ? pd.M(r, k) : pd.M(k, r);
        compare(em, M, Mp, n * n, tol);
        /* ABA: friction moved to the input as the library does */
        double a[IRB140_MAX_DOF], ap[IRB140_MAX_DOF];
        irb140_aba(&c.m, &c.d, q, qd, tau, a);
        Eigen::VectorXd tf = c.tau[s];
        for (int k = 0; k < n; ++k) tf(k) -= friction(c.m.link[k], qd[k]);
        pin::aba(c.rb.model, pd, c.q[s], c.qd[s], tf);
        for (int k = 0; k < n; ++k) ap[k] = pd.ddq(k);
        compare(ea, a, ap, n, tol);
    }
    printf("agreement library vs Pinocchio on %d random states (tolerance %.0e, relative to max(1, |value|))\n",
           c.states, tol);
    printf("%-18s %14s %14s  %s\n", "quantity", "max |diff|", "max rel", "");
    int bad = 0;
    for (const Err *e : {&ef, &ej, &er, &eg, &em, &ea}) {
        printf("%-18s %14.3e %14.3e  %s\n", e->name, e->max_abs, e->max_rel, e->bad ? "DISAGREE" : "ok");
        bad += e->bad;
    }
    return bad;
}

/* ---- timing ---- */
typedef void (*fn_t)(Ctx &, int);

#define MASK(c, k) ((k) & (c).mask) /* states is a power of two: no division in the timed loop */

void l_fk(Ctx &c, int k) { irb140_fk(&c.m, &c.d, c.cq[MASK(c, k)].data(), nullptr); g_sink = g_sink + c.d.tool.p[0]; }
void p_fk(Ctx &c, int k)
{
    pin::forwardKinematics(c.rb.model, *c.pd, c.q[MASK(c, k)]);
    pin::updateFramePlacement(c.rb.model, *c.pd, c.rb.tool);
    g_sink = g_sink + c.pd->oMf[c.rb.tool].translation()(0);
}
void l_jac(Ctx &c, int k)
{
    double J[36];
    irb140_jacobian(&c.m, &c.d, c.cq[MASK(c, k)].data(), J);
    g_sink = g_sink + J[7];
}
void p_jac(Ctx &c, int k)
{
    pin::computeFrameJacobian(c.rb.model, *c.pd, c.q[MASK(c, k)], c.rb.tool, pin::LOCAL_WORLD_ALIGNED, c.J);
    g_sink = g_sink + c.J(1, 1);
}
void l_rnea(Ctx &c, int k)
{
    double t[6];
    const int s = MASK(c, k);
    irb140_rnea(&c.m, &c.d, c.cq[s].data(), c.cqd[s].data(), c.cqdd[s].data(), t);
    g_sink = g_sink + t[1];
}
void p_rnea(Ctx &c, int k)
{
    const int s = MASK(c, k);
    pin::rnea(c.rb.model, *c.pd, c.q[s], c.qd[s], c.qdd[s]);
    g_sink = g_sink + c.pd->tau(1);
}
void l_crba(Ctx &c, int k)
{
    double M[36];
    irb140_crba(&c.m, &c.d, c.cq[MASK(c, k)].data(), M);
    g_sink = g_sink + M[7];
}
void p_crba(Ctx &c, int k)
{
    pin::crba(c.rb.model, *c.pd, c.q[MASK(c, k)]);
    g_sink = g_sink + c.pd->M(1, 1);
}
void l_aba(Ctx &c, int k)
{
    double a[6];
    const int s = MASK(c, k);
    irb140_aba(&c.m, &c.d, c.cq[s].data(), c.cqd[s].data(), c.ctau[s].data(), a);
    g_sink = g_sink + a[1];
}
void p_aba(Ctx &c, int k)
{
    const int s = MASK(c, k);
    pin::aba(c.rb.model, *c.pd, c.q[s], c.qd[s], c.tau[s]);
    g_sink = g_sink + c.pd->ddq(1);
}
void l_grav(Ctx &c, int k)
{
    double g[6];
    irb140_gravity(&c.m, &c.d, c.cq[MASK(c, k)].data(), g);
    g_sink = g_sink + g[1];
}
void p_grav(Ctx &c, int k)
{
    pin::computeGeneralizedGravity(c.rb.model, *c.pd, c.q[MASK(c, k)]);
    g_sink = g_sink + c.pd->g(1);
}

double batch(fn_t f, Ctx &c, int calls)
{
    const double t0 = now_ns();
    for (int k = 0; k < calls; ++k) f(c, k);
    return (now_ns() - t0) / calls;
}

struct Stat {
    double med, min, max;
};

Stat stats(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {med, v.front(), v.back()};
}

void print_machine()
{
    char cpu[256] = "unknown CPU";
    if (FILE *f = fopen("/proc/cpuinfo", "r")) {
        char line[512];
        while (fgets(line, sizeof line, f))
            if (!strncmp(line, "model name", 10)) {
                const char *p = strchr(line, ':');
                if (p) snprintf(cpu, sizeof cpu, "%s", p + 2);
                cpu[strcspn(cpu, "\n")] = 0;
                break;
            }
        fclose(f);
    }
    time_t t = time(nullptr);
    char date[32];
    strftime(date, sizeof date, "%Y-%m-%d", localtime(&t));
    printf("machine: %s, %ld cores online, %s; compiler %s; Pinocchio %s, Eigen %d.%d.%d, Boost %d.%d\n",
           cpu, sysconf(_SC_NPROCESSORS_ONLN), date, __VERSION__, PINOCCHIO_VERSION, EIGEN_WORLD_VERSION,
           EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000);
}

} // namespace

int main(int argc, char **argv)
{
    const char *path = IRB140_PIN_MODEL;
    int check_only = 0, rounds = 31, calls = 10000, states = 1024;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--check")) check_only = 1;
        else if (!strcmp(argv[i], "-m") && i + 1 < argc) path = argv[++i];
        else if (!strcmp(argv[i], "--states") && i + 1 < argc) states = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--rounds") && i + 1 < argc) rounds = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--calls") && i + 1 < argc) calls = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: %s [--check] [-m MODEL.yaml] [--states N] [--rounds R] [--calls C]\n", argv[0]);
            return 2;
        }
    }
    if (states < 1 || states > MAXS || (states & (states - 1)) || rounds < 1 || calls < 1) {
        fprintf(stderr, "bench-pinocchio: --states must be a power of two <= %d; --rounds, --calls >= 1\n", MAXS);
        return 2;
    }
    Ctx *cp = new Ctx;
    Ctx &c = *cp;
    irb140_error err;
    if (irb140_model_load(path, &c.m, &err)) {
        char msg[1024];
        irb140_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "bench-pinocchio: %s\n", msg);
        return 1;
    }
    const int n = c.m.dof;
    c.rb = build_pinocchio(c.m);
    c.pd = new pin::Data(c.rb.model);
    c.J.setZero(6, n);
    c.states = states;
    c.mask = states - 1;
    /* The random states of bench-core: q uniform in the limits, |q̇| < 2, |q̈| < 5, τ = RNEA. */
    unsigned long long s = 42;
    for (int i = 0; i < states; ++i) {
        std::array<double, 6> q{}, qd{}, qdd{}, tau{};
        for (int j = 0; j < n; ++j) {
            q[j] = uniform(&s, c.m.link[j].q_min, c.m.link[j].q_max);
            qd[j] = uniform(&s, -2, 2);
            qdd[j] = uniform(&s, -5, 5);
        }
        irb140_rnea(&c.m, &c.d, q.data(), qd.data(), qdd.data(), tau.data());
        c.cq.push_back(q);
        c.cqd.push_back(qd);
        c.cqdd.push_back(qdd);
        c.ctau.push_back(tau);
        c.q.push_back(Eigen::Map<Eigen::VectorXd>(q.data(), n));
        c.qd.push_back(Eigen::Map<Eigen::VectorXd>(qd.data(), n));
        c.qdd.push_back(Eigen::Map<Eigen::VectorXd>(qdd.data(), n));
        c.tau.push_back(Eigen::Map<Eigen::VectorXd>(tau.data(), n));
    }

    print_machine();
    printf("model: %s (%s), %d joints\n\n", c.m.name, path, n);
    const int bad = check(c, 1e-10);
    if (check_only || bad) {
        if (bad) printf("FAILED: %d values disagree beyond 1e-10\n", bad);
        return bad ? 1 : 0;
    }

    struct Row {
        const char *name;
        fn_t lib, pin;
        double anchor_ns;
    } rows[] = {
        {"FK (all frames + TCP)", l_fk, p_fk, 190},
        {"Jacobian 6x6 at the TCP", l_jac, p_jac, 0},
        {"RNEA", l_rnea, p_rnea, 700},
        {"CRBA M(q)", l_crba, p_crba, 310},
        {"ABA", l_aba, p_aba, 1400},
        {"gravity G(q)", l_grav, p_grav, 0},
    };
    const int R = (int)(sizeof rows / sizeof rows[0]);
    std::vector<std::vector<double>> tl(R), tp(R), ratio(R);
    for (int r = 0; r < R; ++r) { /* warm-up */
        batch(rows[r].lib, c, calls);
        batch(rows[r].pin, c, calls);
    }
    for (int round = 0; round < rounds; ++round)
        for (int r = 0; r < R; ++r) {
            const double a = batch(rows[r].lib, c, calls);
            const double b = batch(rows[r].pin, c, calls);
            tl[r].push_back(a);
            tp[r].push_back(b);
            ratio[r].push_back(a / b);
        }
    printf("\nns per call, %d interleaved rounds of %d calls each (library then Pinocchio), %d states\n",
           rounds, calls, states);
    printf("%-24s %9s %9s %9s | %9s %9s %9s | %7s %7s %7s | %8s  %s\n", "function", "lib med", "min", "max",
           "pin med", "min", "max", "ratio", "min", "max", "pin ref", "goal <= 0.5");
    int missed = 0;
    for (int r = 0; r < R; ++r) {
        const Stat a = stats(tl[r]), b = stats(tp[r]), q = stats(ratio[r]);
        char ref[16] = "-";
        if (rows[r].anchor_ns > 0) snprintf(ref, sizeof ref, "%.0f", rows[r].anchor_ns);
        printf("%-24s %9.1f %9.1f %9.1f | %9.1f %9.1f %9.1f | %7.3f %7.3f %7.3f | %8s  %s\n", rows[r].name, a.med,
               a.min, a.max, b.med, b.min, b.max, q.med, q.min, q.max, ref, q.med <= 0.5 ? "met" : "MISSED");
        missed += q.med > 0.5;
    }
    printf("(pin ref: Pinocchio's figure measured earlier on this machine, ns)\n");
    delete c.pd;
    delete cp;
    return 0;
}
