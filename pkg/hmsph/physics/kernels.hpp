// SPH kernels in 3D and the Bonet-Lok kernel-gradient correction (doc/physics.md section 1).
//
// Conventions
//   r_ij = x_i - x_j,  r = |r_ij|,  q = r / h.
//   grad_i W_ij = dW/dr (r) * r_ij / r      (the gradient with respect to x_i; it is
//   antisymmetric: grad_j W_ji = -grad_i W_ij, bit for bit).
//   Both kernels have compact support 2h (radius).
#pragma once

#include "hmsph/physics/types.hpp"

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
    Vector3 gradient(const Vector3& r_ij) const;

private:
    KernelType type_;
    double h_;
    double inv_h_;
    double value_factor_;      // normalisation / h^3
    double derivative_factor_; // normalisation / h^4
};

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

} // namespace hmsph
