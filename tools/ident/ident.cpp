#include "ident.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include "filter.hpp"

namespace ident {

std::string param_name(int j)
{
    static const char *link[10] = {"m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
    static const char *drive[3] = {"armature", "viscous", "coulomb"};
    char buf[32];
    if (j < 60) snprintf(buf, sizeof buf, "L%d.%s", j / 10 + 1, link[j % 10]);
    else snprintf(buf, sizeof buf, "J%d.%s", (j - 60) / 3 + 1, drive[(j - 60) % 3]);
    return buf;
}

BaseParams compute_base(const irb140_model &g, unsigned seed)
{
    const int S = 200;
    Eigen::MatrixXd Y(6 * S, NP);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    irb140_data data;
    std::vector<double> Yk(6 * NP);
    for (int s = 0; s < S; ++s) {
        double q[6], qd[6], qdd[6];
        for (int i = 0; i < 6; ++i) {
            const irb140_link &l = g.link[i];
            q[i] = 0.5 * (l.q_min + l.q_max) + 0.5 * (l.q_max - l.q_min) * u(rng);
            qd[i] = 2.0 * u(rng);
            qdd[i] = 10.0 * u(rng);
        }
        irb140_regressor(&g, &data, q, qd, qdd, Yk.data());
        for (int r = 0; r < 6; ++r)
            for (int c = 0; c < NP; ++c) Y(6 * s + r, c) = Yk[(size_t)(r * NP + c)];
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Y);
    qr.setThreshold(1e-9);
    BaseParams bp;
    bp.rank = (int)qr.rank();
    const int r = bp.rank;
    const Eigen::VectorXi perm = qr.colsPermutation().indices();
    for (int i = 0; i < NP; ++i) (i < r ? bp.base : bp.dep).push_back(perm(i));
    const Eigen::MatrixXd R = qr.matrixQR().topRows(r).triangularView<Eigen::Upper>();
    const Eigen::MatrixXd R11 = R.leftCols(r), R12 = R.rightCols(NP - r);
    bp.K = R11.triangularView<Eigen::Upper>().solve(R12);
    for (int i = 0; i < bp.K.size(); ++i)
        if (std::fabs(bp.K.data()[i]) < 1e-10) bp.K.data()[i] = 0.0;
    bp.G = Eigen::MatrixXd::Zero(r, NP);
    for (int b = 0; b < r; ++b) {
        bp.G(b, bp.base[(size_t)b]) = 1.0;
        for (int d = 0; d < NP - r; ++d) bp.G(b, bp.dep[(size_t)d]) = bp.K(b, d);
    }
    return bp;
}

std::string BaseParams::composition(int b) const
{
    std::string s = param_name(base[(size_t)b]);
    char buf[64];
    for (int d = 0; d < (int)dep.size(); ++d) {
        const double k = K(b, d);
        if (k == 0.0) continue;
        if (std::fabs(k - 1.0) < 1e-9) snprintf(buf, sizeof buf, " + %s", param_name(dep[(size_t)d]).c_str());
        else if (std::fabs(k + 1.0) < 1e-9) snprintf(buf, sizeof buf, " - %s", param_name(dep[(size_t)d]).c_str());
        else snprintf(buf, sizeof buf, " %s %.6g*%s", k < 0 ? "-" : "+", std::fabs(k), param_name(dep[(size_t)d]).c_str());
        s += buf;
    }
    return s;
}

bool preprocess(const Series &s, const Options &o, const irb140_drive_profile *gains, Data &d, std::string &err)
{
    const int n = (int)s.t.size();
    const double fs = 1.0 / s.period;
    if (!(o.fc < 0.45 * fs)) {
        err = "filter cut-off " + std::to_string(o.fc) + " Hz is not below 0.45 x the sample rate";
        return false;
    }
    Butterworth bw(o.order, o.fc, fs);
    // column-major signals: q, qd, tau per joint
    std::vector<double> q((size_t)n), qd((size_t)n), tau((size_t)n);
    const int D = std::max(1, o.decimate);
    const int edge = bw.settling() / 2 + 2;
    const int m = (n - 2 * edge) / D;
    if (m < 10) {
        err = "too short after removing the filter's edges";
        return false;
    }
    d = Data();
    d.q.resize((size_t)m);
    d.qd.resize((size_t)m);
    d.qdd.resize((size_t)m);
    d.tau.resize((size_t)m);
    d.keep.assign((size_t)m, 0u);
    d.rate = fs / D;
    d.seconds = m / d.rate;
    for (int i = 0; i < 6; ++i) {
        double gain = 1.0;
        if (o.use_current) gain = gains->joint[i].gear_ratio * gains->joint[i].torque_constant;
        for (int k = 0; k < n; ++k) {
            q[(size_t)k] = s.q[(size_t)k][i];
            qd[(size_t)k] = s.qd[(size_t)k][i];
            // torque at k + shift (linear interpolation, clamped at the ends)
            const double x = k + o.shift;
            int k0 = (int)std::floor(x);
            double f = x - k0;
            if (k0 < 0) { k0 = 0; f = 0.0; }
            if (k0 >= n - 1) { k0 = n - 1; f = 0.0; }
            const auto val = [&](int j) { return o.use_current ? gain * s.current[(size_t)j][i] : s.torque[(size_t)j][i]; };
            tau[(size_t)k] = f > 0.0 ? (1.0 - f) * val(k0) + f * val(k0 + 1) : val(k0);
        }
        // rows near a velocity reversal (raw |q̇| < vmin within ± the filter's length)
        std::vector<int> slow((size_t)n + 1, 0);
        for (int k = 0; k < n; ++k) slow[(size_t)k + 1] = slow[(size_t)k] + (std::fabs(qd[(size_t)k]) < o.vmin);
        bw.filtfilt(q);
        bw.filtfilt(qd);
        bw.filtfilt(tau);
        for (int j = 0; j < m; ++j) {
            const int k = edge + j * D;
            d.q[(size_t)j][i] = q[(size_t)k];
            d.qd[(size_t)j][i] = qd[(size_t)k];
            d.qdd[(size_t)j][i] = (qd[(size_t)k + 1] - qd[(size_t)k - 1]) * 0.5 * fs;
            d.tau[(size_t)j][i] = tau[(size_t)k];
            const int win = (int)std::ceil(0.5 * fs / o.fc); // half a cut-off period each side
            const int lo = std::max(0, k - win), hi = std::min(n, k + win + 1);
            if (slow[(size_t)hi] - slow[(size_t)lo] == 0) d.keep[(size_t)j] |= 1u << i;
        }
    }
    return true;
}

void stack_rows(const irb140_model &g, const BaseParams &bp, const Data &d, Stack &st)
{
    const int r = bp.rank, m = (int)d.q.size();
    int rows = 0;
    for (unsigned k : d.keep) rows += __builtin_popcount(k);
    st.A.resize(rows, r);
    st.b.resize(rows);
    st.joint.resize((size_t)rows);
    irb140_data data;
    std::vector<double> Y(6 * NP);
    int row = 0;
    for (int j = 0; j < m; ++j) {
        if (!d.keep[(size_t)j]) continue;
        irb140_regressor(&g, &data, d.q[(size_t)j].data(), d.qd[(size_t)j].data(), d.qdd[(size_t)j].data(), Y.data());
        for (int i = 0; i < 6; ++i) {
            if (!(d.keep[(size_t)j] >> i & 1u)) continue;
            for (int c = 0; c < r; ++c) st.A(row, c) = Y[(size_t)(i * NP + bp.base[(size_t)c])];
            st.b(row) = d.tau[(size_t)j][i];
            st.joint[(size_t)row] = i;
            ++row;
        }
    }
}

// 1 / column norm of each column (1 for a zero column): the excitation check and the solves
// work on the column-scaled regressor, so that parameters of different units compare.
static Eigen::VectorXd column_scale(const Eigen::MatrixXd &A)
{
    Eigen::VectorXd scale(A.cols());
    for (int c = 0; c < (int)A.cols(); ++c) {
        const double nc = A.col(c).norm();
        scale(c) = nc > 0.0 ? 1.0 / nc : 1.0;
    }
    return scale;
}

// The refusal of data that do not excite the parameters: names the base parameters of the
// weakest direction (the last right singular vector of the scaled regressor).
static std::string excitation_error(const BaseParams &bp, const Eigen::MatrixXd &V, const Options &o, WlsResult &w)
{
    const int r = bp.rank;
    const Eigen::VectorXd v = V.col(r - 1);
    std::vector<std::pair<double, int>> comp;
    for (int c = 0; c < r; ++c) comp.push_back({std::fabs(v(c)), c});
    std::sort(comp.rbegin(), comp.rend());
    std::string names;
    for (int c = 0; c < std::min(r, 4); ++c) {
        if (comp[(size_t)c].first < 0.1) break;
        names += (names.empty() ? "" : ", ") + param_name(bp.base[(size_t)comp[(size_t)c].second]);
    }
    w.unexcited = names;
    char buf[512];
    snprintf(buf, sizeof buf,
             "the trajectory does not excite the parameters: regressor rank %d of %d base parameters, condition "
             "number %.3g (column-scaled; limit %.3g); weakest direction: %s; equations per joint %d %d %d %d %d %d",
             w.rank, r, w.cond_scaled, o.max_cond, names.c_str(), w.rows[0], w.rows[1], w.rows[2], w.rows[3],
             w.rows[4], w.rows[5]);
    return buf;
}

// σ_i per joint: the residuals' RMS over the joint's degrees of freedom (its equations less
// its share, by equation count, of the r parameters).
static void joint_sigma(const Stack &st, const Eigen::VectorXd &res, int r, const int rows_of_joint[6], double sigma[6])
{
    const int rows = (int)st.A.rows();
    double ss[6] = {0};
    for (int k = 0; k < rows; ++k) ss[st.joint[(size_t)k]] += res(k) * res(k);
    for (int i = 0; i < 6; ++i)
        sigma[i] = std::sqrt(ss[i] / std::max(1.0, rows_of_joint[i] - (double)r * rows_of_joint[i] / rows));
}

bool wls(const BaseParams &bp, const Stack &st, const Options &o, WlsResult &w, std::string &err)
{
    const int r = bp.rank, rows = (int)st.A.rows();
    w = WlsResult();
    if (rows < 2 * r) {
        char buf[512];
        snprintf(buf, sizeof buf, "not enough usable equations: %d rows for %d base parameters (joints at rest or too slow?)",
                 rows, r);
        err = buf;
        return false;
    }
    for (int k = 0; k < rows; ++k) w.rows[st.joint[(size_t)k]]++;
    // excitation: singular values of the column-scaled regressor
    const Eigen::VectorXd scale = column_scale(st.A);
    Eigen::MatrixXd As = st.A * scale.asDiagonal();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(As, Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    w.cond_scaled = sv(0) / sv(r - 1);
    {
        Eigen::JacobiSVD<Eigen::MatrixXd> svr(st.A);
        w.cond = svr.singularValues()(0) / svr.singularValues()(r - 1);
    }
    w.rank = 0;
    for (int c = 0; c < r; ++c) w.rank += sv(c) > sv(0) * 1e-10;
    if (!(w.cond_scaled <= o.max_cond) || w.rank < r) {
        err = excitation_error(bp, svd.matrixV(), o, w);
        return false;
    }
    // OLS, then σ_i per joint, then WLS
    Eigen::VectorXd beta = (As.colPivHouseholderQr().solve(st.b)).cwiseProduct(scale);
    joint_sigma(st, st.b - st.A * beta, r, w.rows, w.sigma);
    for (int i = 0; i < 6; ++i)
        if (!(w.sigma[i] > 0.0)) w.sigma[i] = 1e-12;
    Eigen::VectorXd wt(rows);
    for (int k = 0; k < rows; ++k) wt(k) = 1.0 / w.sigma[st.joint[(size_t)k]];
    const Eigen::MatrixXd Aw = wt.asDiagonal() * As;
    const Eigen::VectorXd bw = wt.cwiseProduct(st.b);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Aw);
    w.beta = qr.solve(bw).cwiseProduct(scale);
    // covariance (Aᵀ W² A)⁻¹ via the scaled normal matrix
    const Eigen::MatrixXd N = Aw.transpose() * Aw;
    const Eigen::MatrixXd Ci = N.ldlt().solve(Eigen::MatrixXd::Identity(r, r));
    w.std.resize(r);
    for (int c = 0; c < r; ++c) w.std(c) = std::sqrt(std::max(0.0, Ci(c, c))) * scale(c);
    // recompute σ_i with the WLS solution
    joint_sigma(st, st.b - st.A * w.beta, r, w.rows, w.sigma);
    return true;
}

Eigen::VectorXd params_of(const irb140_model &m)
{
    Eigen::VectorXd pi(NP);
    irb140_model_parameters(&m, pi.data());
    return pi;
}

irb140_inertial body_of_params(const double *p)
{
    irb140_inertial b{};
    const double m = p[0];
    b.mass = m;
    if (!(m > 0.0)) return b;
    const double c[3] = {p[1] / m, p[2] / m, p[3] / m}, cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    for (int k = 0; k < 3; ++k) b.com[k] = c[k];
    // about the COM: I_c = I_o − m(|c|²1 − c cᵀ); stored xx yy zz yz xz xy
    b.inertia[0] = p[4] - m * (cc - c[0] * c[0]);
    b.inertia[1] = p[7] - m * (cc - c[1] * c[1]);
    b.inertia[2] = p[9] - m * (cc - c[2] * c[2]);
    b.inertia[3] = p[8] + m * c[1] * c[2];
    b.inertia[4] = p[6] + m * c[0] * c[2];
    b.inertia[5] = p[5] + m * c[0] * c[1];
    return b;
}

bool model_from_params(const irb140_model &g, const Eigen::VectorXd &pi, irb140_model &out, std::string &err)
{
    out = g;
    out.payload.mass = 0.0;
    for (int k = 0; k < 3; ++k) out.payload.com[k] = 0.0;
    for (int k = 0; k < 6; ++k) out.payload.inertia[k] = 0.0;
    for (int i = 0; i < 6; ++i) {
        const double *p = pi.data() + 10 * i;
        if (!(p[0] > 0.0)) {
            err = "link " + std::to_string(i + 1) + ": mass " + std::to_string(p[0]) + " is not positive";
            return false;
        }
        out.link[i].body = body_of_params(p);
        out.link[i].armature = std::max(0.0, pi(60 + 3 * i));
        out.link[i].viscous = std::max(0.0, pi(61 + 3 * i));
        out.link[i].coulomb = std::max(0.0, pi(62 + 3 * i));
    }
    irb140_error e;
    if (irb140_model_finalize(&out, &e)) {
        char msg[600];
        irb140_error_format(&e, msg, sizeof msg);
        err = std::string("identified model is not valid: ") + msg;
        return false;
    }
    return true;
}

void predict(const irb140_model &m, const Data &d, Prediction &p)
{
    p = Prediction();
    irb140_data data;
    double se[6] = {0}, st[6] = {0};
    for (size_t j = 0; j < d.q.size(); ++j) {
        if (!d.keep[j]) continue;
        double tau[6];
        irb140_rnea(&m, &data, d.q[j].data(), d.qd[j].data(), d.qdd[j].data(), tau);
        for (int i = 0; i < 6; ++i) {
            if (!(d.keep[j] >> i & 1u)) continue;
            const double e = d.tau[j][i] - tau[i];
            se[i] += e * e;
            st[i] += d.tau[j][i] * d.tau[j][i];
            p.n[i]++;
        }
    }
    for (int i = 0; i < 6; ++i) {
        p.rms_err[i] = p.n[i] ? std::sqrt(se[i] / p.n[i]) : 0.0;
        p.rms_tau[i] = p.n[i] ? std::sqrt(st[i] / p.n[i]) : 0.0;
    }
}

} // namespace ident
