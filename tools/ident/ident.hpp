// Identification of the IRB 140's dynamic parameters (docs/identification.md).
#ifndef IRB140_IDENT_IDENT_HPP
#define IRB140_IDENT_IDENT_HPP

#include <string>
#include <vector>
#include <Eigen/Dense>
#include "logio.hpp"
extern "C" {
#include "irb140/irb140.h"
#include "irb140/drive/drive.h"
}

namespace ident {

constexpr int NP = IRB140_REGRESSOR_COLS(6); // 78 full parameters

// Names of the full parameters ("L2.m", "L3.Ixy", "J4.armature", ...).
std::string param_name(int j);

// Base parameters of a geometry: β = G π, Y π = Y_B β with Y_B = Y[:, base].
struct BaseParams {
    int rank = 0;
    std::vector<int> base; // r full-parameter indices (the QR pivots)
    std::vector<int> dep;  // the others
    Eigen::MatrixXd K;     // r × (78 − r): β = π_base + K π_dep
    Eigen::MatrixXd G;     // r × 78
    std::string composition(int b) const; // "L2.Izz + 0.36*L3.m + ..."
};
BaseParams compute_base(const irb140_model &geometry, unsigned seed = 1);

struct Options {
    std::string channel = "IRB140_JOINT_STATE";
    double fc = 10.0;        // Hz, zero-phase Butterworth cut-off
    int order = 4;           // per pass (forward-backward: 2× attenuation in dB, zero phase)
    int decimate = 10;       // keep every n-th sample after filtering
    double vmin = 0.05;      // rad/s: rows of joints slower than this (near reversals) are dropped
    double shift = 0.5;      // samples: torque of sample k is taken at k + shift (see docs)
    double min_seconds = 5.0;
    double rate = 0.0;       // Hz: time = cycle/rate (0: from the log, see read_joint_states)
    double max_cond = 1e4;   // column-scaled condition number above which the data do not excite
    bool use_current = false;// torque = N·k_t·current with the drive file's gains
    bool refine = true;      // Ceres refinement
    int max_iterations = 100; // Ceres
    double huber = 3.0;      // robust loss scale, in units of each joint's σ
    double prior = 1e-3;     // weight of the prior (nominal model) relative to the data
    int threads = 1;
    double min_extent = 1e-3; // m: lower bound of each link's mass-distribution extent (Ceres)
};

// Filtered, decimated data ready for the regressor.
struct Data {
    std::vector<Vec6> q, qd, qdd, tau;
    std::vector<unsigned> keep; // bit i: joint i's equation used
    double rate = 0.0;          // Hz after decimation
    double seconds = 0.0;
};
bool preprocess(const Series &s, const Options &o, const irb140_drive_profile *gains, Data &d, std::string &err);

// The stacked base regressor and torques of the kept rows.
struct Stack {
    Eigen::MatrixXd A; // rows × r
    Eigen::VectorXd b;
    std::vector<int> joint; // joint of each row
};
void stack_rows(const irb140_model &geom, const BaseParams &bp, const Data &d, Stack &st);

struct WlsResult {
    Eigen::VectorXd beta, std;
    double sigma[6] = {0};   // per-joint residual std (filtered data), N·m
    int rows[6] = {0};
    double cond = 0.0, cond_scaled = 0.0;
    int rank = 0;
    std::string unexcited;   // names of the base parameters in the weakest direction
};
// OLS, per-joint σ_i, then WLS with weights 1/σ_i. False (with err) on rank deficiency.
bool wls(const BaseParams &bp, const Stack &st, const Options &o, WlsResult &r, std::string &err);

struct RefineResult {
    Eigen::VectorXd pi, pi_std, prior_std;
    bool ok = false;
    std::string summary;
    double cost0 = 0.0, cost = 0.0;
    int iterations = 0;
    bool covariance = false;
};
// Ceres refinement of the full, physically consistent parameter set (log-Cholesky of each
// link's pseudo-inertia; drive terms >= 0), Huber loss, prior = `nominal`'s parameters.
bool refine(const BaseParams &bp, const Stack &st, const WlsResult &w, const irb140_model &nominal,
            const Options &o, RefineResult &r, std::string &err);

// The body (mass, COM, inertia about the COM, in the link's frame) of a link's 10 parameters
// [m, m c, I_o] about its frame's origin (irb140_model_parameters' order); mass 0 and no
// COM when m <= 0.
irb140_inertial body_of_params(const double *p);

// A model with the parameters π (links' inertia, armature, viscous, coulomb) on `geometry`.
bool model_from_params(const irb140_model &geometry, const Eigen::VectorXd &pi, irb140_model &out, std::string &err);
Eigen::VectorXd params_of(const irb140_model &m);

// Per-joint torque prediction of a model on data (filtered rows that are kept).
struct Prediction {
    double rms_err[6] = {0}, rms_tau[6] = {0};
    int n[6] = {0};
};
void predict(const irb140_model &m, const Data &d, Prediction &p);

} // namespace ident
#endif
