// Excitation trajectories: a finite Fourier series per joint (Swevers et al. 1997) whose
// coefficients minimise the condition number of the stacked, column-scaled base regressor,
// subject to joint range, velocity, acceleration, torque and torque-rate limits and a floor
// (TCP above z_min), starting and ending at rest at a given configuration.
#ifndef IRB140_IDENT_EXCITE_HPP
#define IRB140_IDENT_EXCITE_HPP

#include <string>
#include "ident.hpp"

namespace ident {

struct ExciteOptions {
    int harmonics = 5;
    double frequency = 0.1;   // Hz
    int periods = 3;
    double q_start[6] = {0, 0, 0, 0, 0, 0};
    double limit_fraction = 0.7; // of qd_max, qdd_max, tau_max
    double margin = 0.0873;      // rad kept from q_min/q_max (5°)
    double z_min = 0.15;         // m, TCP height
    int samples = 200;           // per period, for the cost and the constraints
    int starts = 4;
    int iterations = 40;
    unsigned seed = 1;
};

struct ExciteResult {
    irb140_fourier fourier;
    double cond = 0.0, cond_scaled = 0.0; // of the stacked base regressor over one period
    double worst = 0.0;                    // largest constraint ratio (<= 1: feasible)
    std::string worst_what;
};

// `model`: geometry and limits; `plant`: the model with drive terms for the torques (may be
// the same). Returns false with err when no feasible series was found.
bool excite(const irb140_model &model, const irb140_model &plant, const BaseParams &bp, const ExciteOptions &o,
            ExciteResult &r, std::string &err);

// Evaluate a series: condition numbers and the worst constraint ratio.
void excite_evaluate(const irb140_model &model, const irb140_model &plant, const BaseParams &bp,
                     const ExciteOptions &o, const irb140_fourier &f, ExciteResult &r);

// The program file (irb140-program/1, angle_unit rad) of a series from o.q_start.
bool write_program(const std::string &path, const std::string &name, const std::string &comment,
                   const ExciteOptions &o, const irb140_fourier &f, std::string &err);

} // namespace ident
#endif
