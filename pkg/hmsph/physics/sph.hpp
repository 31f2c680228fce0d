// SPH pair helpers for the momentum equation of a solid (doc/physics.md section 1.4), so that no
// physics sits in the YADE interaction law. Stress positive in tension.
//
//   dv_i/dt = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I + (R_i + R_j) f_ij^n)
//             . grad_i W_ij + b
//
// Sign of the viscous term: Pi_ij >= 0 (Monaghan's form below) is a pressure, so in the
// tension-positive stress form it enters as -Pi_ij I (Bui et al. 2008); with +Pi_ij I it
// would pull approaching particles together and feed energy in.
#pragma once

#include "hmsph/physics/types.hpp"

namespace hmsph {

/// Force on particle i from particle j [N]:
///   F_ij = m_i m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I + (R_i + R_j) f_n) grad_i W_ij
/// Apply +F_ij to i and -F_ij to j: momentum is then conserved bit for bit. The formula is
/// itself antisymmetric: pair_force(j, i, ..., -grad) == -pair_force(i, j, ..., grad)
/// exactly, provided Pi and f_n are symmetric (as the helpers below compute them).
/// Use the uncorrected (antisymmetric) kernel gradient here.
Vector3 pair_force(double m_i, double m_j, double rho_i, double rho_j, const Matrix3& sigma_i, const Matrix3& sigma_j,
                   const Matrix3& artificial_i, const Matrix3& artificial_j, double f_n, double viscosity,
                   const Vector3& grad_W_ij);

/// Force on particle i from particle j [N] in the kernel-gradient-corrected form:
///   F_ij = V_i V_j (sigma_i G_ij - sigma_j G_ji)
///          + m_i m_j ((R_i + R_j) f_n - Pi_ij I) grad_i W_ij,
/// G_ij the corrected gradient weight of neighbour j in particle i's velocity gradient
/// L_i = sum_j V_j (v_j - v_i) (x) G_ij, and G_ji that of i in j's: B_i grad_i W_ij and
/// B_j grad_j W_ji with the Bonet-Lok correction (Bonet & Lok 1999), or the second-order
/// weights of quadratic_gradient. The stress part is minus the derivative, with respect to
/// the velocities, of the stress power sum_i V_i sigma_i : L_i: the work of these forces
/// equals minus that power exactly, whatever the weights, and a free surface is no longer
/// seen as softer. Antisymmetric bit for bit like pair_force; with G_ij = -G_ji =
/// grad_i W_ij and equal densities it equals pair_force.
Vector3 corrected_pair_force(double m_i, double m_j, double V_i, double V_j, const Matrix3& sigma_i,
                             const Matrix3& sigma_j, const Vector3& G_ij, const Vector3& G_ji,
                             const Matrix3& artificial_i, const Matrix3& artificial_j, double f_n, double viscosity,
                             const Vector3& grad_W_ij);

/// Artificial stress of one particle (Monaghan 2000; Gray, Monaghan & Swift 2001): in the
/// principal frame of sigma, R_a = -epsilon sigma_a / rho^2 for sigma_a > 0 (tension),
/// 0 otherwise; rotated back. [Pa m^6/kg^2]. Typical epsilon 0.3-0.5.
Matrix3 artificial_stress(const Matrix3& sigma, double rho, double epsilon);

/// f_ij^n = (W(r_ij) / W(dp))^n, dp the initial particle spacing, n typically 2.55-4.
double artificial_stress_factor(double w_ij, double w_dp, double exponent);

/// Monaghan artificial viscosity Pi_ij [m^2/s^2] (>= 0), for x_ij = x_i - x_j,
/// v_ij = v_i - v_j: if v_ij . x_ij < 0,
///   mu = h v_ij.x_ij / (|x_ij|^2 + 0.01 h^2),  Pi = (-alpha c_ij mu + beta mu^2) / rho_ij,
/// with c_ij, rho_ij the pair means; 0 otherwise. Symmetric in i, j bit for bit.
double monaghan_viscosity(const Vector3& x_ij, const Vector3& v_ij, double h, double c_i, double c_j, double rho_i,
                          double rho_j, double alpha, double beta);

/// P-wave speed c_p = sqrt((K + 4G/3) / rho) [m/s]. Throws for non-positive E, rho or
/// nu outside (-1, 0.5).
double p_wave_speed(double young, double poisson, double rho);

/// CFL time step dt = courant h / (c_p + |v|max) [s]. Throws std::invalid_argument for
/// non-positive courant, h, c_p or negative |v|max.
double cfl_time_step(double courant, double h, double p_wave_speed, double max_speed);

} // namespace hmsph
