#include "excite.hpp"
#include <cmath>
#include <cstdio>
#include <random>
#include "ceres.hpp"

namespace ident {

// free variables per joint: a_2..a_H, b_2..b_H; a_1 = −Σ a_k, b_1 = −Σ_{k≥2} k·b_k (rest at 0 and T)
static void to_fourier(const ExciteOptions &o, const double *x, irb140_fourier &f)
{
    std::memset(&f, 0, sizeof f);
    f.frequency = o.frequency;
    f.periods = o.periods;
    f.harmonics = o.harmonics;
    const int H = o.harmonics, nv = 2 * (H - 1);
    for (int i = 0; i < 6; ++i) {
        const double *xi = x + nv * i;
        double sa = 0.0, sb = 0.0;
        for (int k = 1; k < H; ++k) {
            f.a[i][k] = xi[k - 1];
            f.b[i][k] = xi[H - 1 + k - 1];
            sa += f.a[i][k];
            sb += (k + 1) * f.b[i][k];
        }
        f.a[i][0] = -sa;
        f.b[i][0] = -sb;
    }
}

struct Eval {
    double logcond;
    std::vector<double> viol; // constraint ratios − 1 where > 0
    double cond, cond_scaled, worst;
    std::string worst_what;
};

static void evaluate(const irb140_model &m, const irb140_model &plant, const BaseParams &bp, const ExciteOptions &o,
                     const irb140_fourier &f, Eval &e)
{
    const int S = o.samples, r = bp.rank;
    const double T = 1.0 / o.frequency, dt = T / S;
    Eigen::MatrixXd A(6 * S, r);
    std::vector<double> Y(6 * NP);
    irb140_data data;
    e.viol.assign((size_t)(S * 25), 0.0);
    e.worst = 0.0;
    e.worst_what.clear();
    double tau_prev[6] = {0};
    const auto note = [&](int idx, double ratio, const char *what, int joint, double t) {
        if (ratio > e.worst) {
            e.worst = ratio;
            char buf[96];
            snprintf(buf, sizeof buf, "%s of joint %d at t = %.2f s", what, joint, t);
            e.worst_what = buf;
        }
        e.viol[(size_t)idx] = ratio > 1.0 ? ratio - 1.0 : 0.0;
    };
    for (int s = 0; s <= S; ++s) {
        const double t = s * dt;
        double q[6], qd[6], qdd[6], tau[6], pose[7];
        irb140_fourier_eval(&f, 6, o.q_start, t, q, qd, qdd);
        irb140_rnea(&plant, &data, q, qd, qdd, tau);
        if (s < S) {
            irb140_regressor(&m, &data, q, qd, qdd, Y.data());
            for (int i = 0; i < 6; ++i)
                for (int c = 0; c < r; ++c) A(6 * s + i, c) = Y[(size_t)(i * NP + bp.base[(size_t)c])];
        }
        if (s == S) break;
        for (int i = 0; i < 6; ++i) {
            const irb140_link &l = m.link[i];
            const int b = 25 * s + 4 * i;
            const double mid = 0.5 * (l.q_min + l.q_max), half = 0.5 * (l.q_max - l.q_min) - o.margin;
            note(b, std::fabs(q[i] - mid) / half, "range", i + 1, t);
            note(b + 1, std::fabs(qd[i]) / (o.limit_fraction * l.qd_max), "velocity", i + 1, t);
            note(b + 2, std::fabs(qdd[i]) / (o.limit_fraction * l.qdd_max), "acceleration", i + 1, t);
            note(b + 3, std::fabs(tau[i]) / (o.limit_fraction * l.tau_max), "torque", i + 1, t);
            (void)tau_prev;
        }
        irb140_fk_pose(&m, &data, q, pose);
        note(25 * s + 24, o.z_min > 0.0 ? (o.z_min + 0.5) / (pose[2] + 0.5) : 0.0, "TCP height", 6, t);
    }
    Eigen::VectorXd sc(r);
    for (int c = 0; c < r; ++c) sc(c) = 1.0 / std::max(1e-300, A.col(c).norm());
    const Eigen::MatrixXd As = A * sc.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(As.transpose() * As, Eigen::EigenvaluesOnly);
    const double lmin = std::max(es.eigenvalues()(0), 1e-300), lmax = es.eigenvalues()(r - 1);
    e.cond_scaled = std::sqrt(lmax / lmin);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> er(A.transpose() * A, Eigen::EigenvaluesOnly);
    e.cond = std::sqrt(er.eigenvalues()(r - 1) / std::max(er.eigenvalues()(0), 1e-300));
    e.logcond = std::log(e.cond_scaled);
}

struct ExciteCost {
    const irb140_model *m, *plant;
    const BaseParams *bp;
    const ExciteOptions *o;
    bool operator()(double const *const *x, double *res) const
    {
        irb140_fourier f;
        to_fourier(*o, x[0], f);
        Eval e;
        evaluate(*m, *plant, *bp, *o, f, e);
        res[0] = e.logcond;
        for (size_t k = 0; k < e.viol.size(); ++k) res[1 + k] = 30.0 * e.viol[k];
        return true;
    }
};

void excite_evaluate(const irb140_model &m, const irb140_model &plant, const BaseParams &bp, const ExciteOptions &o,
                     const irb140_fourier &f, ExciteResult &r)
{
    Eval e;
    evaluate(m, plant, bp, o, f, e);
    r.fourier = f;
    r.cond = e.cond;
    r.cond_scaled = e.cond_scaled;
    r.worst = e.worst;
    r.worst_what = e.worst_what;
}

bool excite(const irb140_model &m, const irb140_model &plant, const BaseParams &bp, const ExciteOptions &o,
            ExciteResult &best, std::string &err)
{
    if (o.harmonics < 2 || o.harmonics > IRB140_FOURIER_MAX_HARMONICS) {
        err = "harmonics must be in 2..6";
        return false;
    }
    const int nv = 6 * 2 * (o.harmonics - 1);
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> nd(0.0, 1.0);
    bool found = false;
    best.cond_scaled = INFINITY;
    for (int s = 0; s < o.starts; ++s) {
        std::vector<double> x((size_t)nv);
        // random start, scaled so that the velocity bound Σ|a|+|b| is ~30 % of qd_max
        const int per = 2 * (o.harmonics - 1);
        for (int i = 0; i < 6; ++i)
            for (int k = 0; k < per; ++k) x[(size_t)(per * i + k)] = nd(rng);
        for (int it = 0; it < 60; ++it) {
            irb140_fourier f;
            to_fourier(o, x.data(), f);
            ExciteResult r;
            excite_evaluate(m, plant, bp, o, f, r);
            if (r.worst <= 0.5) break;
            for (double &v : x) v *= 0.8;
        }
        auto *cost = new ceres::DynamicNumericDiffCostFunction<ExciteCost, ceres::CENTRAL>(
            new ExciteCost{&m, &plant, &bp, &o});
        cost->AddParameterBlock(nv);
        cost->SetNumResiduals(1 + 25 * o.samples);
        ceres::Problem problem;
        problem.AddResidualBlock(cost, nullptr, x.data());
        ceres::Solver::Options so;
        so.linear_solver_type = ceres::DENSE_QR;
        so.max_num_iterations = o.iterations;
        so.logging_type = ceres::SILENT;
        so.num_threads = 2;
        ceres::Solver::Summary sum;
        ceres::Solve(so, &problem, &sum);
        irb140_fourier f;
        to_fourier(o, x.data(), f);
        ExciteResult r;
        excite_evaluate(m, plant, bp, o, f, r);
        if (r.worst <= 1.0 && r.cond_scaled < best.cond_scaled) {
            best = r;
            found = true;
        }
    }
    if (!found) {
        err = "no start led to a series inside the limits";
        return false;
    }
    return true;
}

bool write_program(const std::string &path, const std::string &name, const std::string &comment,
                   const ExciteOptions &o, const irb140_fourier &f, std::string &err)
{
    FILE *fp = fopen(path.c_str(), "w");
    if (!fp) {
        err = "cannot write '" + path + "': " + std::strerror(errno);
        return false;
    }
    fprintf(fp, "%s", comment.c_str());
    fprintf(fp, "format: irb140-program/1\nname: %s\nangle_unit: rad\n", name.c_str());
    fprintf(fp, "start: {joints: [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g]}\n", o.q_start[0], o.q_start[1],
            o.q_start[2], o.q_start[3], o.q_start[4], o.q_start[5]);
    fprintf(fp, "moves:\n  - type: Fourier\n    name: excitation\n    frequency: %.17g\n    periods: %d\n",
            f.frequency, f.periods);
    for (int ab = 0; ab < 2; ++ab) {
        fprintf(fp, "    %s:\n", ab ? "b" : "a");
        for (int i = 0; i < 6; ++i) {
            fprintf(fp, "      - [");
            for (int k = 0; k < f.harmonics; ++k)
                fprintf(fp, "%s%.17g", k ? ", " : "", ab ? f.b[i][k] : f.a[i][k]);
            fprintf(fp, "]\n");
        }
    }
    if (fclose(fp)) {
        err = "cannot write '" + path + "': " + std::strerror(errno);
        return false;
    }
    return true;
}

} // namespace ident
