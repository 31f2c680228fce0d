#include "hmsph/physics/elasticity.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hmsph {

namespace {

void check_young_poisson(double young, double poisson) {
    if (!(young > 0.0) || !std::isfinite(young)) {
        std::ostringstream msg;
        msg << "young_modulus must be positive, got " << young << " Pa";
        throw std::invalid_argument(msg.str());
    }
    if (!(poisson > -1.0 && poisson < 0.5)) {
        std::ostringstream msg;
        msg << "poisson_ratio must lie in (-1, 0.5), got " << poisson;
        throw std::invalid_argument(msg.str());
    }
}

} // namespace

IsotropicElasticity IsotropicElasticity::from_young_poisson(double young, double poisson) {
    check_young_poisson(young, poisson);
    IsotropicElasticity d;
    d.shear = young / (2.0 * (1.0 + poisson));
    d.lambda = young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
    return d;
}

double bulk_modulus(double young, double poisson) {
    check_young_poisson(young, poisson);
    return young / (3.0 * (1.0 - 2.0 * poisson));
}

double shear_modulus(double young, double poisson) {
    check_young_poisson(young, poisson);
    return young / (2.0 * (1.0 + poisson));
}

double p_wave_modulus(double young, double poisson) {
    return bulk_modulus(young, poisson) + 4.0 * shear_modulus(young, poisson) / 3.0;
}

Matrix3 incremental_rotation(const Matrix3& w) {
    // For skew W with axial vector a (W x = a x x): (I - W/2)^-1 (I + W/2)
    //   = I + (W + W^2 / 2) / (1 + |a|^2 / 4).
    const Matrix3 ws = skw(w);
    const double a2 = ws(2, 1) * ws(2, 1) + ws(0, 2) * ws(0, 2) + ws(1, 0) * ws(1, 0);
    return Matrix3::Identity() + (ws + 0.5 * ws * ws) / (1.0 + 0.25 * a2);
}

} // namespace hmsph
