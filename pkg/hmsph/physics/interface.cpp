#include "hmsph/physics/interface.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hmsph {

WallShear wall_shear(const Vector3& displacement, const Vector3& slip, const Vector3& normal, double stiffness,
                     double strength) {
    if (!(std::isfinite(stiffness) && stiffness > 0))
        throw std::invalid_argument("wall_shear: stiffness must be positive and finite, got " +
                                    std::to_string(stiffness));
    if (!(std::isfinite(strength) && strength >= 0))
        throw std::invalid_argument("wall_shear: strength must be >= 0 and finite, got " + std::to_string(strength));
    if (!(std::abs(normal.norm() - 1) <= 1e-9))
        throw std::invalid_argument("wall_shear: the normal must be a unit vector");
    WallShear out;
    const Vector3 u = displacement - normal.dot(displacement) * normal;
    const Vector3 s = slip - normal.dot(slip) * normal;
    const Vector3 trial = -stiffness * (u - s);
    const double magnitude = trial.norm();
    if (magnitude <= strength) {
        out.force = trial;
        out.slip = s;
        return out;
    }
    out.force = strength == 0 ? Vector3::Zero() : Vector3(trial * (strength / magnitude));
    out.slip = u + out.force / stiffness;
    out.dissipated = strength * (out.slip - s).norm();
    out.slipping = true;
    return out;
}

} // namespace hmsph
