// The log-Cholesky parametrisation of a rigid body's pseudo-inertia (Rucker & Wensing 2022):
//   J = [[Σ, h], [hᵀ, m]] = U Uᵀ,  U = e^α [[e^d1, s12, s13, t1], [0, e^d2, s23, t2],
//                                         [0, 0, e^d3, t3], [0, 0, 0, 1]],
//   Σ = ½ tr(I) 1 − I  (I about the body frame's origin), θ = [α, d1, d2, d3, s12, s23, s13,
//   t1, t2, t3], so J ≻ 0 for every θ ∈ R¹⁰: positive mass, positive-definite inertia and the
//   triangle inequalities hold. π = [m, m cx, m cy, m cz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz] as in
//   the library's regressor (irb140_model_parameters). Used by refine.cpp and payload.cpp.
#ifndef IRB140_IDENT_PSEUDO_INERTIA_HPP
#define IRB140_IDENT_PSEUDO_INERTIA_HPP

#include <algorithm>
#include <cmath>
#include <Eigen/Dense>

namespace ident {

template <typename T> inline void theta_to_pi(const T *th, T *pi)
{
    using std::exp;
    const T e = exp(th[0]);
    T U[4][4];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) U[r][c] = T(0.0);
    U[0][0] = exp(th[1]); U[1][1] = exp(th[2]); U[2][2] = exp(th[3]);
    U[0][1] = th[4]; U[1][2] = th[5]; U[0][2] = th[6];
    U[0][3] = th[7]; U[1][3] = th[8]; U[2][3] = th[9]; U[3][3] = T(1.0);
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) U[r][c] *= e;
    T J[4][4];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            T s = T(0.0);
            for (int k = 0; k < 4; ++k) s += U[r][k] * U[c][k];
            J[r][c] = s;
        }
    const T tr = J[0][0] + J[1][1] + J[2][2];
    pi[0] = J[3][3];
    pi[1] = J[0][3]; pi[2] = J[1][3]; pi[3] = J[2][3];
    pi[4] = tr - J[0][0]; // Ixx
    pi[5] = -J[0][1];     // Ixy
    pi[6] = -J[0][2];     // Ixz
    pi[7] = tr - J[1][1]; // Iyy
    pi[8] = -J[1][2];     // Iyz
    pi[9] = tr - J[2][2]; // Izz
}

// θ of a link's π (pseudo-inertia made positive definite by a small margin if needed).
inline void pi_to_theta(const double *pi, double *th)
{
    Eigen::Matrix3d I;
    I << pi[4], pi[5], pi[6], pi[5], pi[7], pi[8], pi[6], pi[8], pi[9];
    Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
    J.topLeftCorner<3, 3>() = 0.5 * I.trace() * Eigen::Matrix3d::Identity() - I;
    J(0, 3) = J(3, 0) = pi[1];
    J(1, 3) = J(3, 1) = pi[2];
    J(2, 3) = J(3, 2) = pi[3];
    J(3, 3) = std::max(pi[0], 1e-6);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(J);
    const double floor = 1e-6 * std::max(1e-9, es.eigenvalues().maxCoeff());
    if (es.eigenvalues().minCoeff() < floor) {
        Eigen::Vector4d ev = es.eigenvalues().cwiseMax(floor);
        J = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    }
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    for (int i = 0; i < 4; ++i) P(i, 3 - i) = 1.0;
    const Eigen::Matrix4d L = (P * J * P).llt().matrixL();
    Eigen::Matrix4d U = P * L * P;
    const double u33 = U(3, 3);
    U /= u33;
    th[0] = std::log(u33);
    th[1] = std::log(U(0, 0)); th[2] = std::log(U(1, 1)); th[3] = std::log(U(2, 2));
    th[4] = U(0, 1); th[5] = U(1, 2); th[6] = U(0, 2);
    th[7] = U(0, 3); th[8] = U(1, 3); th[9] = U(2, 3);
}

} // namespace ident
#endif
