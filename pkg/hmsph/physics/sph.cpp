#include "hmsph/physics/sph.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hmsph/physics/elasticity.hpp"

namespace hmsph {

namespace {

void require(bool ok, const char* name, double value, const char* rule) {
    if (!ok) {
        std::ostringstream msg;
        msg << name << " = " << value << ": " << rule;
        throw std::invalid_argument(msg.str());
    }
}

} // namespace

Vector3 pair_force(double m_i, double m_j, double rho_i, double rho_j, const Matrix3& sigma_i, const Matrix3& sigma_j,
                   const Matrix3& artificial_i, const Matrix3& artificial_j, double f_n, double viscosity,
                   const Vector3& grad_W_ij) {
    // Every sum below has two operands, so swapping i and j gives the same bits.
    Matrix3 t = sigma_i / (rho_i * rho_i) + sigma_j / (rho_j * rho_j);
    t += (artificial_i + artificial_j) * f_n;
    t.diagonal().array() -= viscosity;
    return (m_i * m_j) * (t * grad_W_ij);
}

Vector3 corrected_pair_force(double m_i, double m_j, double V_i, double V_j, const Matrix3& sigma_i,
                             const Matrix3& sigma_j, const Vector3& G_ij, const Vector3& G_ji,
                             const Matrix3& artificial_i, const Matrix3& artificial_j, double f_n, double viscosity,
                             const Vector3& grad_W_ij) {
    // Differences and sums of two operands only, so that swapping i and j gives the
    // negated bits.
    const Vector3 stress = sigma_i * G_ij - sigma_j * G_ji;
    Matrix3 extra = (artificial_i + artificial_j) * f_n;
    extra.diagonal().array() -= viscosity;
    return (V_i * V_j) * stress + (m_i * m_j) * (extra * grad_W_ij);
}

Matrix3 artificial_stress(const Matrix3& sigma, double rho, double epsilon) {
    Eigen::SelfAdjointEigenSolver<Matrix3> es;
    es.computeDirect(sigma);
    Vector3 r = Vector3::Zero();
    for (int a = 0; a < 3; ++a) {
        const double s = es.eigenvalues()(a);
        if (s > 0.0) r(a) = -epsilon * s / (rho * rho);
    }
    if (r.isZero(0.0)) return Matrix3::Zero();
    const Matrix3& v = es.eigenvectors();
    return v * r.asDiagonal() * v.transpose();
}

double artificial_stress_factor(double w_ij, double w_dp, double exponent) {
    return std::pow(w_ij / w_dp, exponent);
}

double monaghan_viscosity(const Vector3& x_ij, const Vector3& v_ij, double h, double c_i, double c_j, double rho_i,
                          double rho_j, double alpha, double beta) {
    const double vx = v_ij.dot(x_ij);
    if (!(vx < 0.0)) return 0.0;
    const double mu = h * vx / (x_ij.squaredNorm() + 0.01 * h * h);
    const double c = 0.5 * (c_i + c_j);
    const double rho = 0.5 * (rho_i + rho_j);
    return (-alpha * c * mu + beta * mu * mu) / rho;
}

double p_wave_speed(double young, double poisson, double rho) {
    require(rho > 0.0 && std::isfinite(rho), "density rho [kg/m^3]", rho, "must be positive");
    return std::sqrt(p_wave_modulus(young, poisson) / rho);
}

double cfl_time_step(double courant, double h, double c_p, double max_speed) {
    require(courant > 0.0 && std::isfinite(courant), "CFL number", courant, "must be positive");
    require(h > 0.0 && std::isfinite(h), "smoothing length h [m]", h, "must be positive");
    require(c_p > 0.0 && std::isfinite(c_p), "p-wave speed c_p [m/s]", c_p, "must be positive");
    require(max_speed >= 0.0 && std::isfinite(max_speed), "max particle speed [m/s]", max_speed,
            "must be non-negative");
    return courant * h / (c_p + max_speed);
}

} // namespace hmsph
