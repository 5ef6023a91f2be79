// The zero-phase Butterworth against its analytic response |H|² = 1/(1 + (tan(ω/2)/tan(ω_c/2))^{2n}):
// steady-state sinusoids in the middle of a long record keep their phase and are scaled by
// exactly that gain; constants and ramps pass unchanged (edge handling); the design is stable.
#include <cmath>
#include <cstdio>
#include <vector>
#include "filter.hpp"

static int failures = 0;
#define CHECK(cond, ...)                                                                         \
    do {                                                                                         \
        if (!(cond)) {                                                                           \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__);                                 \
            fprintf(stderr, __VA_ARGS__);                                                        \
            fprintf(stderr, "\n");                                                               \
            ++failures;                                                                          \
        }                                                                                        \
    } while (0)

int main()
{
    const double fs = 1000.0;
    for (int order : {2, 3, 4}) {
        for (double fc : {5.0, 10.0, 50.0}) {
            ident::Butterworth bw(order, fc, fs);
            CHECK(std::fabs(bw.zero_phase_gain(fc) - 0.5) < 1e-12, "gain at fc");
            for (double f : {0.5, 2.0, fc, 1.5 * fc, 3.0 * fc}) {
                if (f >= 0.45 * fs) continue;
                const int n = 40000;
                std::vector<double> x(n), c(n);
                const double ph = 0.3;
                for (int k = 0; k < n; ++k) {
                    x[k] = std::sin(2 * M_PI * f * k / fs + ph);
                    c[k] = std::cos(2 * M_PI * f * k / fs + ph);
                }
                bw.filtfilt(x);
                // least-squares fit of x ≈ α sin + β cos over the middle half
                double ss = 0, sc = 0, cc = 0, xs = 0, xc = 0;
                for (int k = n / 4; k < 3 * n / 4; ++k) {
                    const double s = std::sin(2 * M_PI * f * k / fs + ph);
                    ss += s * s; sc += s * c[k]; cc += c[k] * c[k];
                    xs += x[k] * s; xc += x[k] * c[k];
                }
                const double det = ss * cc - sc * sc;
                const double al = (xs * cc - xc * sc) / det, be = (xc * ss - xs * sc) / det;
                const double g = bw.zero_phase_gain(f);
                CHECK(std::fabs(al - g) < 1e-6 + 1e-6 * g, "order %d fc %g f %g: gain %.9g, analytic %.9g", order, fc, f, al, g);
                CHECK(std::fabs(be) < 1e-6, "order %d fc %g f %g: phase term %.3g (zero phase expected)", order, fc, f, be);
            }
            // constant and ramp through unchanged
            std::vector<double> r(5000);
            for (int k = 0; k < 5000; ++k) r[k] = 2.0 + 0.01 * k;
            bw.filtfilt(r);
            double e = 0;
            for (int k = 0; k < 5000; ++k) e = std::fmax(e, std::fabs(r[k] - (2.0 + 0.01 * k)));
            CHECK(e < 1e-8, "ramp changed by %.3g", e);
        }
    }
    // a short signal (shorter than the padding) is handled
    ident::Butterworth bw(4, 10.0, fs);
    std::vector<double> s = {1.0, 2.0, 3.0};
    bw.filtfilt(s);
    CHECK(std::isfinite(s[0]) && std::isfinite(s[2]), "short signal");
    bool threw = false;
    try { ident::Butterworth bad(4, 600.0, fs); } catch (...) { threw = true; }
    CHECK(threw, "cut-off above Nyquist accepted");
    printf("%s (%d failures)\n", failures ? "FAILED" : "ok", failures);
    return failures ? 1 : 0;
}
