// SPH kernels in 3D and the Bonet-Lok kernel-gradient correction (doc/physics.md section 1).
//
// Conventions
//   r_ij = x_i - x_j,  r = |r_ij|,  q = r / h.
//   grad_i W_ij = dW/dr (r) * r_ij / r      (the gradient with respect to x_i; it is
//   antisymmetric: grad_j W_ji = -grad_i W_ij, bit for bit).
//   Both kernels have compact support 2h (radius).
#pragma once

#include "hmsph/physics/types.hpp"

#include <cmath>

namespace hmsph {

enum class KernelType {
    CubicSpline, ///< Monaghan & Lattanzio (1985) cubic B-spline, support 2h
    WendlandC2,  ///< Wendland C2 in 3D (Dehnen & Aly 2012 scaling), support 2h
};

/// h = ratio * spacing. Throws std::invalid_argument for non-positive ratio or spacing.
double smoothing_length(double ratio, double spacing);

/// A kernel of fixed type and smoothing length h [m]. Cheap to copy; all methods const.
class Kernel {
public:
    /// Throws std::invalid_argument if h is not positive and finite.
    Kernel(KernelType type, double h);

    KernelType type() const { return type_; }
    double smoothing_length() const { return h_; }
    /// Radius beyond which W and grad W vanish: 2h for both kernels.
    double support_radius() const { return 2.0 * h_; }

    /// W(r, h) [1/m^3].
    double value(double r) const;
    /// dW/dr [1/m^4] (non-positive).
    double derivative(double r) const;
    /// grad_i W_ij for r_ij = x_i - x_j [1/m^4]. Zero at r = 0 and for r >= 2h.
    Vector3 gradient(const Vector3& r_ij) const { return gradient(r_ij, r_ij.norm()); }
    /// The same, with r = |r_ij| known (the same bits as gradient(r_ij) when r is r_ij.norm()).
    Vector3 gradient(const Vector3& r_ij, double r) const;

private:
    [[noreturn]] static void invalid_smoothing_length(double h);
    KernelType type_;
    double h_;
    double inv_h_;
    double value_factor_;      // normalisation / h^3
    double derivative_factor_; // normalisation / h^4
};

// Defined here, inline: the pair loops call them for every pair and step.

constexpr double kKernelPi = 3.14159265358979323846;

inline Kernel::Kernel(KernelType type, double h) : type_(type), h_(h) {
    if (!(h > 0.0) || !std::isfinite(h)) invalid_smoothing_length(h);
    inv_h_ = 1.0 / h;
    const double norm = (type == KernelType::CubicSpline) ? 1.0 / kKernelPi : 21.0 / (16.0 * kKernelPi);
    value_factor_ = norm * inv_h_ * inv_h_ * inv_h_;
    derivative_factor_ = value_factor_ * inv_h_;
}

inline double Kernel::value(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    if (type_ == KernelType::CubicSpline) {
        if (q < 1.0) return value_factor_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
        const double a = 2.0 - q;
        return value_factor_ * 0.25 * a * a * a;
    }
    // Wendland C2: (1 - q/2)^4 (2q + 1)
    const double a = 1.0 - 0.5 * q;
    const double a2 = a * a;
    return value_factor_ * a2 * a2 * (2.0 * q + 1.0);
}

inline double Kernel::derivative(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    if (type_ == KernelType::CubicSpline) {
        if (q < 1.0) return derivative_factor_ * (-3.0 * q + 2.25 * q * q);
        const double a = 2.0 - q;
        return derivative_factor_ * (-0.75 * a * a);
    }
    const double a = 1.0 - 0.5 * q;
    return derivative_factor_ * (-5.0 * q * a * a * a);
}

inline Vector3 Kernel::gradient(const Vector3& r_ij, double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return Vector3::Zero();
    // grad = (dW/dr / r) r_ij, with (dW/dr)/r = derivative_factor / h * (f'(q)/q): no 1/r.
    double fq_over_q;
    if (type_ == KernelType::CubicSpline) {
        if (q < 1.0) {
            fq_over_q = -3.0 + 2.25 * q;
        } else {
            const double a = 2.0 - q;
            fq_over_q = -0.75 * a * a / q;
        }
    } else {
        const double a = 1.0 - 0.5 * q;
        fq_over_q = -5.0 * a * a * a;
    }
    return (derivative_factor_ * inv_h_ * fq_over_q) * r_ij;
}

// ---------------------------------------------------------------------------------------
// Kernel-gradient correction (Bonet & Lok 1999).
//
// The moment matrix of particle i is
//     M_i = sum_j V_j  grad_i W_ij (x) (x_j - x_i)        [(a,b) = (gradW)_a (x_j - x_i)_b]
// which is the identity for a full, regular neighbourhood. The correction matrix is
//     B_i = M_i^-1
// and the corrected gradient is B_i grad_i W_ij. With it, for any linear field v = G x,
//     L_i = sum_j V_j (v_j - v_i) (x) (B_i grad_i W_ij) = G    exactly (to round-off).
// (Note: M_i is the transpose of sum_j V_j (x_j - x_i) (x) grad_i W_ij.)
// ---------------------------------------------------------------------------------------

/// One neighbour's contribution to M_i: V_j grad_i W_ij (x) x_ji, with x_ji = x_j - x_i.
inline Matrix3 gradient_moment_term(double V_j, const Vector3& x_ji, const Vector3& grad_W) {
    return V_j * grad_W * x_ji.transpose();
}

/// Default largest accepted Frobenius condition number of M_i.
constexpr double kDefaultMaxCorrectionCondition = 1e6;

/// B_i = M_i^-1, or the identity (no correction) when M_i is singular or ill-conditioned
/// (too few neighbours, all neighbours in a plane, ...): Frobenius condition number
/// |M|_F |M^-1|_F above max_condition, non-positive determinant, or a non-finite entry.
/// `applied` (optional) tells which of the two was returned. Never returns NaN/Inf.
Matrix3 correction_matrix(const Matrix3& moment, bool* applied = nullptr,
                          double max_condition = kDefaultMaxCorrectionCondition);

/// B_i = M_i^-1 with the singular values of M_i floored at min_singular_value (a
/// regularised inverse: V diag(1/max(s_k, floor)) U^T for M = U diag(s) V^T), so that
/// |B_i| <= 1/min_singular_value. A full neighbourhood (M close to I) is unaffected; a
/// particle left with few neighbours (a corner, or after its pairs were cut by a
/// fracture) gets a bounded correction instead of an arbitrarily large one, which would
/// amplify its pair forces without bound. Non-finite M: the identity. Never NaN/Inf.
/// Throws std::invalid_argument unless 0 < min_singular_value <= 1.
Matrix3 bounded_correction_matrix(const Matrix3& moment, double min_singular_value);

/// One neighbour's contribution to the velocity gradient L_i:
/// V_j (v_j - v_i) (x) grad, where grad is grad_i W_ij or the corrected B_i grad_i W_ij.
inline Matrix3 velocity_gradient_term(double V_j, const Vector3& v_ji, const Vector3& grad) {
    return V_j * v_ji * grad.transpose();
}

// ---------------------------------------------------------------------------------------
// Second-order (quadratic-exact) gradient correction, for particles whose kernel support
// is cut: free surfaces, crack faces, the edges of a sample.
//
// There the Bonet-Lok gradient is exact for linear fields only: for a quadratic field it
// returns the gradient at the centroid of the one-sided neighbourhood, a fraction of a
// spacing inside the particle. In bending the surface strain, the largest, comes out too
// small (a beam 5 particles thick has 0.79 of its bending stiffness, 8 thick 0.90). The
// correction here solves for the gradient and the Hessian together (Finite Particle
// Method with kernel-gradient test functions): for every neighbour j,
//     t_j = (g, g_x d_x, g_y d_y, g_z d_z, g_x d_y + g_y d_x, g_x d_z + g_z d_x, g_y d_z + g_z d_y)
//     p_j = (d, d_x^2/2, d_y^2/2, d_z^2/2, d_x d_y, d_x d_z, d_y d_z),
// with g = grad_i W_ij and d = x_j - x_i; A_i = sum_j V_j t_j (x) p_j (9 x 9), and the
// gradient weight of neighbour j is G_j = R_i t_j with R_i the first three rows of A_i^-1:
//     grad f_i = sum_j V_j (f_j - f_i) G_j,   exact for every quadratic field f.
// In a symmetric neighbourhood the gradient and Hessian parts decouple and G_j = M_i^-1 g_j,
// the Bonet-Lok gradient.
// ---------------------------------------------------------------------------------------

using Vector9 = Eigen::Matrix<double, 9, 1>;
using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Matrix39 = Eigen::Matrix<double, 3, 9>;

/// The test vector t_j of a neighbour (see above): g = grad_i W_ij, d = x_j - x_i.
inline Vector9 quadratic_test_vector(const Vector3& g, const Vector3& d) {
    Vector9 t;
    t << g(0), g(1), g(2), g(0) * d(0), g(1) * d(1), g(2) * d(2), g(0) * d(1) + g(1) * d(0), g(0) * d(2) + g(2) * d(0),
        g(1) * d(2) + g(2) * d(1);
    return t;
}

/// The basis vector p_j of a neighbour at offset d = x_j - x_i (see above).
inline Vector9 quadratic_basis(const Vector3& d) {
    Vector9 p;
    p << d(0), d(1), d(2), 0.5 * d(0) * d(0), 0.5 * d(1) * d(1), 0.5 * d(2) * d(2), d(0) * d(1), d(0) * d(2),
        d(1) * d(2);
    return p;
}

/// One neighbour's contribution to A_i: V_j t_j (x) p_j.
inline Matrix9 quadratic_moment_term(double V_j, const Vector3& g, const Vector3& d) {
    return V_j * quadratic_test_vector(g, d) * quadratic_basis(d).transpose();
}

/// a += quadratic_moment_term(V_j, g, d), the same bits, without the 9 x 9 temporary.
inline void add_quadratic_moment_term(Matrix9& a, double V_j, const Vector3& g, const Vector3& d) {
    a.noalias() += (V_j * quadratic_test_vector(g, d)) * quadratic_basis(d).transpose();
}

/// R_i, the first three rows of A_i^-1, so that G_j = R_i t_j. `h` is the smoothing
/// length, which scales A's Hessian part (for the conditioning test). Returns false, and
/// leaves `rows` untouched, when A_i is singular or too ill-conditioned to be inverted
/// reliably (a reciprocal condition number of the scaled matrix below min_rcond: too
/// few neighbours, all in a plane...); the caller then uses the Bonet-Lok correction.
bool quadratic_correction_rows(const Matrix9& moment, double h, Matrix39& rows, double min_rcond = 1e-6);

/// The second-order gradient weight of a neighbour: G_j = R_i t_j.
inline Vector3 quadratic_gradient(const Matrix39& rows, const Vector3& g, const Vector3& d) {
    return rows * quadratic_test_vector(g, d);
}

} // namespace hmsph
