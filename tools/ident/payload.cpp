// Payload identification (payload.hpp has the equations).
#include <cmath>
#include <cstring>
#include "payload.hpp"
#include "ceres.hpp"
#include "pseudo_inertia.hpp"

namespace ident {

using Vec10 = Eigen::Matrix<double, 10, 1>;
using Mat10 = Eigen::Matrix<double, 10, 10>;

static const char *const phi_names[10] = {"m", "m*cx", "m*cy", "m*cz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};

// Rows A (n × 10, the last link's regressor columns) and b = τ − Y π_arm of the kept equations.
static void payload_rows(const irb140_model &arm0, const Data &d, Eigen::MatrixXd &A, Eigen::VectorXd &b,
                         std::vector<int> &joint)
{
    const int n = arm0.dof, cols = IRB140_REGRESSOR_COLS(n), first = IRB140_LINK_PARAMS * (n - 1);
    Eigen::VectorXd pi(cols);
    irb140_model_parameters(&arm0, pi.data());
    int rows = 0;
    for (unsigned k : d.keep) rows += __builtin_popcount(k);
    A.resize(rows, 10);
    b.resize(rows);
    joint.assign((size_t)rows, 0);
    static irb140_data data;
    Eigen::Matrix<double, 6, IRB140_REGRESSOR_MAX_COLS, Eigen::RowMajor> Y;
    int r = 0;
    for (size_t j = 0; j < d.q.size(); ++j) {
        if (!d.keep[j]) continue;
        irb140_regressor(&arm0, &data, d.q[j].data(), d.qd[j].data(), d.qdd[j].data(), Y.data());
        for (int i = 0; i < n; ++i) {
            if (!(d.keep[j] >> i & 1u)) continue;
            A.row(r) = Y.block(i, first, 1, 10);
            b(r) = d.tau[j][i] - Y.row(i).head(cols).dot(pi);
            joint[(size_t)r++] = i;
        }
    }
}

// Covariance of the WLS estimate when each joint's residuals are correlated in time (the data
// are low-pass filtered, so neighbouring samples share their noise): Newey-West,
//   cov = N⁻¹ S N⁻¹,  S = Σ_i Σ_|l|<=L (1 − |l|/(L+1)) Σ_t g_t g_{t−l}ᵀ,  g_t = a_t e_t,
// over each joint's rows in time order (the joints' current noises are independent). With
// white residuals S = N σ² and this is the textbook σ² N⁻¹.
static Mat10 hac_covariance(const Mat10 &N, const Eigen::MatrixXd &Aw, const Eigen::VectorXd &ew,
                            const std::vector<int> &joint, int L)
{
    Mat10 S = Mat10::Zero();
    for (int i = 0; i < 6; ++i) {
        std::vector<Vec10> g;
        for (Eigen::Index r = 0; r < Aw.rows(); ++r)
            if (joint[(size_t)r] == i) g.push_back(Aw.row(r).transpose() * ew(r));
        for (int l = 0; l <= L; ++l) {
            const double wl = l == 0 ? 1.0 : 2.0 * (1.0 - l / (L + 1.0)); // ±l together
            Mat10 G = Mat10::Zero();
            for (size_t t = (size_t)l; t < g.size(); ++t) G += g[t] * g[t - (size_t)l].transpose();
            S += wl * 0.5 * (G + G.transpose());
        }
    }
    const Mat10 Ni = N.inverse();
    return Ni * S * Ni;
}

// WLS: OLS, per-joint σ_i, rows weighted by 1/σ_i; φ̂, its covariance and the conditioning.
static bool payload_wls(const Eigen::MatrixXd &A, const Eigen::VectorXd &b, const std::vector<int> &joint,
                        const Options &o, int lags, PayloadFit &f, std::string &err)
{
    if (A.rows() < 30) {
        err = "only " + std::to_string(A.rows()) + " equations kept (at least 30 needed): the log is too short or the "
              "joints barely move";
        return false;
    }
    const Eigen::VectorXd scale = A.colwise().norm().transpose().cwiseMax(1e-300);
    const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(As, Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    f.cond_scaled = sv(0) / std::max(sv(9), 1e-300);
    if (!(f.cond_scaled <= o.max_cond)) {
        const Eigen::VectorXd v = svd.matrixV().col(9);
        std::string weak;
        for (int k = 0; k < 10; ++k)
            if (std::fabs(v(k)) > 0.3) weak += std::string(weak.empty() ? "" : ", ") + phi_names[k];
        char buf[200];
        snprintf(buf, sizeof buf, "condition number %.4g (columns scaled, limit %.4g)", f.cond_scaled, o.max_cond);
        err = std::string("the excitation does not determine the payload: ") + buf + "; weakest direction: " + weak;
        return false;
    }
    const Eigen::VectorXd x0 = A.colPivHouseholderQr().solve(b);
    const Eigen::VectorXd res = b - A * x0;
    double ss[6] = {0};
    for (int i = 0; i < 6; ++i) f.rows[i] = 0;
    for (Eigen::Index r = 0; r < A.rows(); ++r) {
        ss[joint[(size_t)r]] += res(r) * res(r);
        ++f.rows[joint[(size_t)r]];
    }
    Eigen::VectorXd w(A.rows());
    for (int i = 0; i < 6; ++i) f.sigma[i] = f.rows[i] > 0 ? std::sqrt(ss[i] / f.rows[i]) : 0;
    for (Eigen::Index r = 0; r < A.rows(); ++r) w(r) = 1.0 / std::max(f.sigma[joint[(size_t)r]], 1e-12);
    const Eigen::MatrixXd Aw = w.asDiagonal() * A;
    const Eigen::VectorXd bw = w.asDiagonal() * b;
    const Mat10 N = Aw.transpose() * Aw;
    f.phi_wls = N.ldlt().solve(Aw.transpose() * bw);
    f.cov = hac_covariance(N, Aw, bw - Aw * f.phi_wls, joint, lags);
    f.phi_std = f.cov.diagonal().cwiseSqrt();
    return true;
}

// ||Lᵀ(φ(θ) − φ̂)||² with N = L Lᵀ: the WLS cost of φ(θ) up to a constant.
struct PayloadCost {
    Mat10 Lt;
    Vec10 phi_hat;
    template <typename T> bool operator()(const T *th, T *r) const
    {
        T p[10];
        theta_to_pi(th, p);
        for (int i = 0; i < 10; ++i) {
            r[i] = T(0.0);
            for (int k = 0; k < 10; ++k) r[i] += Lt(i, k) * (p[k] - phi_hat(k));
        }
        return true;
    }
};

static bool consistent(const Vec10 &phi)
{
    const irb140_inertial p = body_of_params(phi.data());
    return p.mass > 0 && irb140_payload_validate(&p, nullptr) == IRB140_OK;
}

// The consistent φ nearest to φ̂ in the metric of the information matrix (Ceres on θ).
static void payload_consistent(PayloadFit &f)
{
    f.wls_consistent = consistent(f.phi_wls);
    PayloadCost *c = new PayloadCost;
    const Mat10 N = f.cov.inverse();
    c->Lt = N.llt().matrixL().transpose();
    c->phi_hat = f.phi_wls;
    double th[10];
    pi_to_theta(f.phi_wls.data(), th);
    ceres::Problem prob;
    prob.AddResidualBlock(new ceres::AutoDiffCostFunction<PayloadCost, 10, 10>(c), nullptr, th);
    // a body of this arm's payload size: 1 g to 1 t; mass-distribution extents 0.1 mm to 1 m
    prob.SetParameterLowerBound(th, 0, 0.5 * std::log(1e-3));
    prob.SetParameterUpperBound(th, 0, 0.5 * std::log(1e3));
    for (int k = 1; k <= 3; ++k) {
        th[k] = std::min(std::max(th[k], std::log(1e-4)), 0.0);
        prob.SetParameterLowerBound(th, k, std::log(1e-4));
        prob.SetParameterUpperBound(th, k, 0.0);
    }
    th[0] = std::min(std::max(th[0], 0.5 * std::log(1e-3)), 0.5 * std::log(1e3));
    ceres::Solver::Options so;
    so.max_num_iterations = 200;
    so.function_tolerance = 1e-14;
    so.parameter_tolerance = 1e-14;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &prob, &sum);
    theta_to_pi(th, f.phi.data());
    char buf[200];
    snprintf(buf, sizeof buf, "%s, %d iterations, cost %.4g -> %.4g", sum.termination_type == ceres::CONVERGENCE ? "converged" : "stopped",
             (int)sum.iterations.size(), sum.initial_cost, sum.final_cost);
    f.ceres_summary = buf;
}

// Mass and COM of φ with their std (first order: c = h/m, ∂c/∂m = −h/m², ∂c/∂h = 1/m).
static void payload_uncertainty(PayloadFit &f)
{
    f.payload = body_of_params(f.phi.data());
    f.mass_std = f.phi_std(0);
    const double m = f.phi(0);
    Eigen::Matrix<double, 3, 4> J = Eigen::Matrix<double, 3, 4>::Zero();
    for (int k = 0; k < 3; ++k) {
        J(k, 0) = -f.phi(1 + k) / (m * m);
        J(k, 1 + k) = 1.0 / m;
    }
    const Eigen::Matrix3d C = J * f.cov.topLeftCorner<4, 4>() * J.transpose();
    for (int k = 0; k < 3; ++k) f.com_std[k] = std::sqrt(C(k, k));
}

bool identify_payload(const irb140_model &arm, const Data &d, const Options &o, PayloadFit &f, std::string &err)
{
    irb140_model arm0 = arm;
    std::memset(&arm0.payload, 0, sizeof arm0.payload);
    if (irb140_model_finalize(&arm0, nullptr)) {
        err = "the arm model without its payload is not valid";
        return false;
    }
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    std::vector<int> joint;
    payload_rows(arm0, d, A, b, joint);
    // the residual correlation spans about the filter's impulse response: 2 samples per 1/fc
    const int lags = std::max(1, (int)std::lround(2.0 * d.rate / o.fc));
    if (!payload_wls(A, b, joint, o, lags, f, err)) return false;
    payload_consistent(f);
    payload_uncertainty(f);
    if (irb140_payload_validate(&f.payload, nullptr)) {
        err = "the consistent estimate is not a valid body (mass " + std::to_string(f.payload.mass) + " kg)";
        return false;
    }
    return true;
}

} // namespace ident
