// Zero-phase low-pass filtering: a digital Butterworth low-pass (bilinear transform with
// pre-warping, second-order sections) run forward and backward.
//
// The order-n digital Butterworth low-pass with cut-off f_c at sampling rate f_s has
//     |H(e^{jω})|² = 1 / (1 + (tan(ω/2) / tan(ω_c/2))^{2n}),   ω = 2π f/f_s, ω_c = 2π f_c/f_s,
// and the forward-backward pass has the real, non-negative response |H|²: no phase, no delay,
// −6 dB at f_c (|H|² = 1/2), 8n dB/octave... beyond. Edges: the signal is extended at both
// ends by odd reflection about its end values (3 × the filter's settling length), so that a
// constant or a ramp passes unchanged; the sections start from their steady state.
#ifndef IRB140_IDENT_FILTER_HPP
#define IRB140_IDENT_FILTER_HPP

#include <vector>

namespace ident {

struct Biquad {
    double b0, b1, b2, a1, a2; // y = b0 x + b1 x1 + b2 x2 − a1 y1 − a2 y2
};

class Butterworth {
public:
    // order in 1..8, 0 < fc < fs/2
    Butterworth(int order, double fc, double fs);
    // |H|² of the forward-backward filter at frequency f (the analytic response above)
    double zero_phase_gain(double f) const;
    // forward-backward filtering of x (any length >= 1), in place
    void filtfilt(std::vector<double> &x) const;
    // filtfilt on a strided array: n samples x[0], x[stride], ...
    void filtfilt(double *x, int n, int stride) const;
    int order() const { return order_; }
    double cutoff() const { return fc_; }
    const std::vector<Biquad> &sections() const { return sec_; }
    // samples after which the impulse response has decayed (used for the edge padding)
    int settling() const { return settle_; }

private:
    void pass(std::vector<double> &y) const;
    int order_;
    double fc_, fs_;
    int settle_;
    std::vector<Biquad> sec_;
};

} // namespace ident
#endif
