// Isotropic linear elasticity, the Jaumann (objective) rotation of the stress and the
// shrinkage eigenstrain (doc/physics.md sections 1.5 and 5.1). Stress positive in tension.
#pragma once

#include "hmsph/physics/types.hpp"

namespace hmsph {

/// Isotropic elasticity D_o, stored as the Lame constants.
struct IsotropicElasticity {
    double lambda = 0.0; ///< first Lame constant [Pa]
    double shear = 0.0;  ///< shear modulus G [Pa]

    /// From Young's modulus E [Pa] and Poisson's ratio nu [-]. Throws std::invalid_argument
    /// for E <= 0 or nu outside (-1, 0.5).
    static IsotropicElasticity from_young_poisson(double young, double poisson);

    double bulk() const { return lambda + 2.0 * shear / 3.0; } ///< K [Pa]
    double p_wave() const { return lambda + 2.0 * shear; }     ///< M = K + 4G/3 [Pa]
    double young() const { return shear * (3.0 * lambda + 2.0 * shear) / (lambda + shear); }
    double poisson() const { return 0.5 * lambda / (lambda + shear); }

    /// D_o : eps = lambda tr(eps) I + 2 G eps (eps symmetric).
    Matrix3 stress(const Matrix3& strain) const {
        return (lambda * strain.trace()) * Matrix3::Identity() + (2.0 * shear) * strain;
    }
    /// D_o : sym(a (x) b) = lambda (a.b) I + G (a (x) b + b (x) a).
    Matrix3 stress_of_dyad(const Vector3& a, const Vector3& b) const {
        const Matrix3 ab = a * b.transpose();
        return (lambda * a.dot(b)) * Matrix3::Identity() + shear * (ab + ab.transpose());
    }
};

double bulk_modulus(double young, double poisson);   ///< K = E / (3 (1 - 2 nu))
double shear_modulus(double young, double poisson);  ///< G = E / (2 (1 + nu))
double p_wave_modulus(double young, double poisson); ///< M = K + 4 G / 3

/// Incremental rotation of the Jaumann rate for a spin increment W = skw(L) dt:
/// the Cayley (Hughes-Winget) map Q = (I - W/2)^-1 (I + W/2), exactly orthogonal, so
/// Q sigma Q^T keeps the principal stresses to round-off; to first order it is
/// sigma + W sigma - sigma W (the Jaumann term, doc/physics.md section 1.5).
Matrix3 incremental_rotation(const Matrix3& spin_increment);

/// Q sigma Q^T.
inline Matrix3 rotate_tensor(const Matrix3& q, const Matrix3& sigma) {
    return q * sigma * q.transpose();
}

/// The shrinkage eigenstrain increment for a volumetric shrinkage increment d_eps_sh
/// (negative for shrinkage): (d_eps_sh / 3) I.
inline Matrix3 shrinkage_strain_increment(double d_eps_sh) {
    return (d_eps_sh / 3.0) * Matrix3::Identity();
}

/// The strain increment that drives the stress: total minus the eigenstrain,
/// sym(L dt) - (d_eps_sh / 3) I (doc/physics.md section 5.1).
inline Matrix3 mechanical_strain_increment(const Matrix3& total_strain_increment, double d_eps_sh) {
    return total_strain_increment - shrinkage_strain_increment(d_eps_sh);
}

} // namespace hmsph
