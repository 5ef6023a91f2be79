// Identification of a payload on the flange with the arm's model fixed (docs/identification.md,
// "Payload"). The payload's 10 inertial parameters φ = [m, m·c, I_o] (I_o about the flange
// frame's origin, axes of the flange frame {S_6}) enter the dynamics linearly, through the
// last link's columns of the library's regressor:
//     τ − Y(q, q̇, q̈)·π_arm = Y_6(q, q̇, q̈)·φ,   Y_6 = Y[:, 50..59]   (irb140_regressor's layout)
// π_arm: the arm's parameters with no payload (links, armature, friction). WLS with per-joint
// weights 1/σ_i (σ_i from the OLS residuals), covariance (AᵀWA)⁻¹; then the physically
// consistent estimate: the log-Cholesky θ of the pseudo-inertia minimising the same WLS cost,
// which is (φ − φ̂)ᵀ AᵀWA (φ − φ̂) + const (Ceres; equal to φ̂ when φ̂ is consistent).
#ifndef IRB140_IDENT_PAYLOAD_HPP
#define IRB140_IDENT_PAYLOAD_HPP

#include <string>
#include <Eigen/Dense>
#include "ident.hpp"

namespace ident {

struct PayloadFit {
    Eigen::Matrix<double, 10, 1> phi_wls, phi, phi_std; // φ (WLS, consistent) and its std
    Eigen::Matrix<double, 10, 10> cov;                   // covariance of φ_wls
    irb140_inertial payload{};                           // from φ: mass, COM, inertia about the COM
    double mass_std = 0.0, com_std[3] = {0, 0, 0};       // kg, m (first-order propagation)
    double sigma[6] = {0}; // per-joint residual std of the WLS fit, N·m
    int rows[6] = {0};
    double cond_scaled = 0.0;  // condition number of A with columns scaled to unit norm
    bool wls_consistent = false;
    std::string ceres_summary;
};

// The fit of `d` (filtered data with the payload on the flange) against `arm` (its payload,
// if any, is ignored). False with err when the data do not determine φ (condition number of
// the column-scaled A above o.max_cond, naming the weakest parameters) or too few rows.
bool identify_payload(const irb140_model &arm, const Data &d, const Options &o, PayloadFit &f, std::string &err);


} // namespace ident
#endif
