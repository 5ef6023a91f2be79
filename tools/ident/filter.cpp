#include "filter.hpp"
#include <cmath>
#include <stdexcept>

namespace ident {

Butterworth::Butterworth(int order, double fc, double fs) : order_(order), fc_(fc), fs_(fs)
{
    if (order < 1 || order > 8 || !(fc > 0.0) || !(fc < 0.5 * fs))
        throw std::invalid_argument("Butterworth: need order 1..8 and 0 < fc < fs/2");
    const double K = std::tan(M_PI * fc / fs); // pre-warped analog cut-off (bilinear, T = 2)
    // analog poles s_k = K·exp(jπ(2k + n + 1)/(2n)), k = 0..n-1, in conjugate pairs
    for (int k = 0; k < order / 2; ++k) {
        const double th = M_PI * (2.0 * k + order + 1) / (2.0 * order);
        const double re = K * std::cos(th), mag2 = K * K; // pole pair: s² − 2 re s + K²
        // H(s) = K² / (s² − 2 re s + K²), s = (1 − z⁻¹)/(1 + z⁻¹)
        const double a0 = 1.0 - 2.0 * re + mag2;
        Biquad b;
        b.b0 = mag2 / a0;
        b.b1 = 2.0 * mag2 / a0;
        b.b2 = mag2 / a0;
        b.a1 = 2.0 * (mag2 - 1.0) / a0;
        b.a2 = (1.0 + 2.0 * re + mag2) / a0;
        sec_.push_back(b);
    }
    if (order % 2) { // real pole s = −K: H = K/(s + K)
        const double a0 = 1.0 + K;
        sec_.push_back({K / a0, K / a0, 0.0, (K - 1.0) / a0, 0.0});
    }
    // the slowest pole's decay: |z| per sample; settle to 1e-9
    double rmax = 0.0;
    for (const Biquad &b : sec_) {
        const double r = b.a2 > 0.0 ? std::sqrt(b.a2) : std::fabs(b.a1);
        rmax = std::fmax(rmax, r);
    }
    settle_ = rmax < 1.0 ? (int)std::ceil(std::log(1e-9) / std::log(rmax)) : 1000;
    if (settle_ < 3) settle_ = 3;
}

double Butterworth::zero_phase_gain(double f) const
{
    const double r = std::tan(M_PI * f / fs_) / std::tan(M_PI * fc_ / fs_);
    return 1.0 / (1.0 + std::pow(r, 2.0 * order_));
}

void Butterworth::pass(std::vector<double> &y) const
{
    for (const Biquad &b : sec_) {
        // steady state for a constant input y[0] (DC gain 1): direct form II transposed
        const double x0 = y[0];
        double z1 = x0 * (1.0 - b.b0), z2 = x0 * (b.b2 - b.a2);
        for (double &v : y) {
            const double x = v, out = b.b0 * x + z1;
            z1 = b.b1 * x - b.a1 * out + z2;
            z2 = b.b2 * x - b.a2 * out;
            v = out;
        }
    }
}

void Butterworth::filtfilt(double *x, int n, int stride) const
{
    if (n <= 0) return;
    const int pad = n > 1 ? std::min(3 * settle_, 3 * (n - 1)) : 0;
    const int padr = std::min(pad, n - 1);
    std::vector<double> y((size_t)(n + 2 * padr));
    const double x0 = x[0], xn = x[(size_t)(n - 1) * stride];
    for (int i = 0; i < padr; ++i) y[(size_t)i] = 2.0 * x0 - x[(size_t)(padr - i) * stride];
    for (int i = 0; i < n; ++i) y[(size_t)(padr + i)] = x[(size_t)i * stride];
    for (int i = 0; i < padr; ++i) y[(size_t)(padr + n + i)] = 2.0 * xn - x[(size_t)(n - 2 - i) * stride];
    pass(y);
    std::vector<double> r(y.rbegin(), y.rend());
    pass(r);
    for (int i = 0; i < n; ++i) x[(size_t)i * stride] = r[r.size() - 1 - (size_t)(padr + i)];
}

void Butterworth::filtfilt(std::vector<double> &x) const { filtfilt(x.data(), (int)x.size(), 1); }

} // namespace ident
