// Ceres refinement of the full parameter set with a physically consistent parametrisation:
// per link the log-Cholesky factor of the 4×4 pseudo-inertia (Rucker & Wensing 2022),
//   J = [[Σ, h], [hᵀ, m]] = U Uᵀ,  U = e^α [[e^d1, s12, s13, t1], [0, e^d2, s23, t2],
//                                         [0, 0, e^d3, t3], [0, 0, 0, 1]],
//   Σ = ½ tr(I) 1 − I  (I about the link frame's origin), so J ≻ 0 for every θ ∈ R¹⁰:
//   positive mass, positive-definite inertia and the triangle inequalities hold;
// drive terms (armature, viscous, Coulomb) bounded below by 0.
#include <cmath>
#include <cstring>
#include <memory>
#include "ident.hpp"
#include "ceres.hpp"
#include "pseudo_inertia.hpp"

namespace ident {

// π_j(θ_j) and ∂π_j/∂θ_j for the six links, recomputed only when θ changes.
struct LinkCache {
    double theta[6][10];
    double pi[6][10];
    double jac[6][10][10];
    bool valid[6] = {false, false, false, false, false, false};
    void update(int j, const double *th)
    {
        if (valid[j] && !std::memcmp(th, theta[j], sizeof theta[j])) return;
        using Jet = ceres::Jet<double, 10>;
        Jet t[10], p[10];
        for (int k = 0; k < 10; ++k) t[k] = Jet(th[k], k);
        theta_to_pi(t, p);
        for (int r = 0; r < 10; ++r) {
            pi[j][r] = p[r].a;
            for (int c = 0; c < 10; ++c) jac[j][r][c] = p[r].v[c];
        }
        std::memcpy(theta[j], th, sizeof theta[j]);
        valid[j] = true;
    }
};

// One equation: w·(c·π − b), c = (A_row G) over the 78 full parameters.
class RowCost : public ceres::SizedCostFunction<1, 10, 10, 10, 10, 10, 10, 18> {
public:
    RowCost(const double *c, double b, double w, LinkCache *cache) : c_(c), b_(b), w_(w), cache_(cache) {}
    bool Evaluate(double const *const *x, double *res, double **jac) const override
    {
        double r = -b_;
        for (int j = 0; j < 6; ++j) {
            cache_->update(j, x[j]);
            for (int k = 0; k < 10; ++k) r += c_[10 * j + k] * cache_->pi[j][k];
        }
        for (int k = 0; k < 18; ++k) r += c_[60 + k] * x[6][k];
        res[0] = w_ * r;
        if (jac) {
            for (int j = 0; j < 6; ++j)
                if (jac[j])
                    for (int col = 0; col < 10; ++col) {
                        double s = 0.0;
                        for (int k = 0; k < 10; ++k) s += c_[10 * j + k] * cache_->jac[j][k][col];
                        jac[j][col] = w_ * s;
                    }
            if (jac[6])
                for (int k = 0; k < 18; ++k) jac[6][k] = w_ * c_[60 + k];
        }
        return true;
    }

private:
    const double *c_;
    double b_, w_;
    LinkCache *cache_;
};

struct LinkPrior {
    double p0[10], w[10];
    template <typename T> bool operator()(const T *th, T *r) const
    {
        T pi[10];
        theta_to_pi(th, pi);
        for (int k = 0; k < 10; ++k) r[k] = (pi[k] - p0[k]) * w[k];
        return true;
    }
};

struct DrivePrior {
    double p0[18], w[18];
    template <typename T> bool operator()(const T *d, T *r) const
    {
        for (int k = 0; k < 18; ++k) r[k] = (d[k] - p0[k]) * w[k];
        return true;
    }
};

// Scale of the prior on parameter j (its standard deviation before the 1/√prior weight):
// the nominal value, but at least a fraction of the nominal link's own size (mass, mass × 5 cm,
// mean diagonal inertia about the frame origin), so that a link 1000× lighter than the base
// (the wrist) gets a prior on its own scale, not the base's. Drive terms: at least 0.1 (armature,
// kg·m²) and 1 (viscous, Coulomb). The weight is small (o.prior): it only holds the directions the
// data do not determine.
static double prior_scale(int j, double v, const Eigen::VectorXd &pi0)
{
    if (j >= 60) {
        static const double drive_floor[3] = {0.1, 1.0, 1.0};
        return std::max(std::fabs(v), drive_floor[(j - 60) % 3]);
    }
    const double *p = pi0.data() + 10 * (j / 10);
    const double m = std::max(p[0], 1e-3), I = std::max((p[4] + p[7] + p[9]) / 3.0, 1e-9);
    const double floor = j % 10 == 0 ? m : j % 10 <= 3 ? 0.05 * m : I;
    return std::max(std::fabs(v), floor);
}

// Starting point: each link's θ of the nominal π; the drive terms from the WLS solution where
// a base parameter is that drive term alone (no combination), clamped at 0, else 0.
static void initial_point(const BaseParams &bp, const WlsResult &w, const Eigen::VectorXd &pi0, double theta[6][10],
                          double drive[18])
{
    for (int j = 0; j < 6; ++j) pi_to_theta(pi0.data() + 10 * j, theta[j]);
    for (int k = 0; k < 18; ++k) {
        drive[k] = 0.0;
        const int full = 60 + k;
        for (int b = 0; b < bp.rank; ++b)
            if (bp.base[(size_t)b] == full && bp.K.row(b).cwiseAbs().sum() == 0.0) drive[k] = std::max(0.0, w.beta(b));
    }
}

// The prior residuals (nominal model, weight √o.prior / prior_scale); prior_std = their std.
static void add_priors(ceres::Problem &prob, const Eigen::VectorXd &pi0, const Options &o, double theta[6][10],
                       double drive[18], Eigen::VectorXd &prior_std)
{
    prior_std.resize(NP);
    const double sp = std::sqrt(o.prior);
    for (int j = 0; j < 6; ++j) {
        auto *lp = new LinkPrior;
        for (int k = 0; k < 10; ++k) {
            lp->p0[k] = pi0(10 * j + k);
            const double s = prior_scale(10 * j + k, pi0(10 * j + k), pi0);
            lp->w[k] = sp / s;
            prior_std(10 * j + k) = s / sp;
        }
        prob.AddResidualBlock(new ceres::AutoDiffCostFunction<LinkPrior, 10, 10>(lp), nullptr, theta[j]);
    }
    auto *dp = new DrivePrior;
    for (int k = 0; k < 18; ++k) {
        dp->p0[k] = pi0(60 + k);
        const double s = prior_scale(60 + k, pi0(60 + k), pi0);
        dp->w[k] = sp / s;
        prior_std(60 + k) = s / sp;
    }
    prob.AddResidualBlock(new ceres::AutoDiffCostFunction<DrivePrior, 18, 18>(dp), nullptr, drive);
}

// Drive terms >= 0, and bounds that keep every link a body of this robot's size (necessary
// conditions, far from the nominal values): mass 1 g..1 t; the log-Cholesky diagonal, the root
// of the second moment of the mass distribution about the COM per unit mass along
// (conditional) principal directions, between o.min_extent (1 mm) and 1 m; COM (t) and the
// off-diagonal terms (s, in m) within ±1 m. Without them the directions the data do not
// determine (the realistic wrist, whose armature is 1500× its link's inertia) drift: to a
// flat body on the triangle-inequality boundary, which the model validation rejects, or to
// overflow. The starting point is moved inside the bounds.
static void set_bounds(ceres::Problem &prob, const Options &o, double theta[6][10], double drive[18])
{
    for (int k = 0; k < 18; ++k) prob.SetParameterLowerBound(drive, k, 0.0);
    const double dmin = std::log(o.min_extent), dmax = 0.0;
    for (int j = 0; j < 6; ++j) {
        theta[j][0] = std::min(std::max(theta[j][0], 0.5 * std::log(1e-3)), 0.5 * std::log(1e3));
        prob.SetParameterLowerBound(theta[j], 0, 0.5 * std::log(1e-3));
        prob.SetParameterUpperBound(theta[j], 0, 0.5 * std::log(1e3));
        for (int k = 1; k <= 3; ++k) {
            theta[j][k] = std::min(std::max(theta[j][k], dmin + 1e-3), dmax - 1e-3);
            prob.SetParameterLowerBound(theta[j], k, dmin);
            prob.SetParameterUpperBound(theta[j], k, dmax);
        }
        for (int k = 4; k < 10; ++k) {
            theta[j][k] = std::min(std::max(theta[j][k], -0.999), 0.999);
            prob.SetParameterLowerBound(theta[j], k, -1.0);
            prob.SetParameterUpperBound(theta[j], k, 1.0);
        }
    }
}

static ceres::Solver::Options solver_options(const Options &o)
{
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = 1e-10;
    so.gradient_tolerance = 1e-12;
    so.parameter_tolerance = 1e-10;
    so.num_threads = 1; // the link cache is not thread-safe
    so.logging_type = ceres::SILENT;
    return so;
}

// π of the solution and, per link, ∂π/∂θ at it (for the covariance).
static void read_solution(LinkCache &cache, double theta[6][10], const double drive[18], RefineResult &out,
                          Eigen::Matrix<double, 10, 10> Jl[6])
{
    out.pi.resize(NP);
    for (int j = 0; j < 6; ++j) {
        cache.valid[j] = false;
        cache.update(j, theta[j]);
        for (int k = 0; k < 10; ++k) out.pi(10 * j + k) = cache.pi[j][k];
        for (int r = 0; r < 10; ++r)
            for (int c = 0; c < 10; ++c) Jl[j](r, c) = cache.jac[j][r][c];
    }
    for (int k = 0; k < 18; ++k) out.pi(60 + k) = drive[k];
}

// Covariance of θ, propagated to π: out.pi_std (NaN, and out.covariance false, if Ceres cannot
// compute it).
static void propagate_covariance(ceres::Problem &prob, const std::vector<double *> &blocks, double theta[6][10],
                                 double drive[18], const Eigen::Matrix<double, 10, 10> Jl[6], RefineResult &out)
{
    out.pi_std = Eigen::VectorXd::Constant(NP, NAN);
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    co.min_reciprocal_condition_number = 1e-16;
    co.apply_loss_function = true;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double *, const double *>> pairs;
    for (double *b : blocks) pairs.push_back({b, b});
    if (!cov.Compute(pairs, &prob)) return;
    out.covariance = true;
    for (int j = 0; j < 6; ++j) {
        Eigen::Matrix<double, 10, 10, Eigen::RowMajor> S;
        cov.GetCovarianceBlock(theta[j], theta[j], S.data());
        const Eigen::Matrix<double, 10, 10> Sp = Jl[j] * S * Jl[j].transpose();
        for (int k = 0; k < 10; ++k) out.pi_std(10 * j + k) = std::sqrt(std::max(0.0, Sp(k, k)));
    }
    Eigen::Matrix<double, 18, 18, Eigen::RowMajor> Sd;
    cov.GetCovarianceBlock(drive, drive, Sd.data());
    for (int k = 0; k < 18; ++k) out.pi_std(60 + k) = std::sqrt(std::max(0.0, Sd(k, k)));
}

bool refine(const BaseParams &bp, const Stack &st, const WlsResult &w, const irb140_model &nominal,
            const Options &o, RefineResult &out, std::string &err)
{
    out = RefineResult();
    const int rows = (int)st.A.rows();
    // c_row = A_row · G (78)
    const Eigen::MatrixXd C = st.A * bp.G; // rows × 78
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Cr = C;
    const Eigen::VectorXd pi0 = params_of(nominal);
    double theta[6][10], drive[18];
    initial_point(bp, w, pi0, theta, drive);
    LinkCache cache;
    ceres::Problem::Options po;
    std::vector<double *> blocks = {theta[0], theta[1], theta[2], theta[3], theta[4], theta[5], drive};
    ceres::LossFunction *loss = o.huber > 0.0 ? new ceres::HuberLoss(o.huber) : nullptr;
    if (loss) {
        // one shared loss object: Ceres must not delete it per block
        po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    }
    std::unique_ptr<ceres::LossFunction> loss_owner(loss);
    ceres::Problem prob(po);
    for (int k = 0; k < rows; ++k)
        prob.AddResidualBlock(new RowCost(Cr.data() + (size_t)k * NP, st.b(k), 1.0 / w.sigma[st.joint[(size_t)k]], &cache),
                              loss, blocks);
    add_priors(prob, pi0, o, theta, drive, out.prior_std);
    set_bounds(prob, o, theta, drive);
    ceres::Solver::Summary sum;
    ceres::Solve(solver_options(o), &prob, &sum);
    out.summary = sum.BriefReport();
    out.cost0 = sum.initial_cost;
    out.cost = sum.final_cost;
    out.iterations = (int)sum.iterations.size();
    if (!sum.IsSolutionUsable()) {
        err = "Ceres refinement failed: " + sum.message;
        return false;
    }
    Eigen::Matrix<double, 10, 10> Jl[6];
    read_solution(cache, theta, drive, out, Jl);
    propagate_covariance(prob, blocks, theta, drive, Jl, out);
    out.ok = true;
    return true;
}

} // namespace ident
