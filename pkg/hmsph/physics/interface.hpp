// The shear of a particle on a rigid wall once its bond to the wall is broken: an
// elastic-perfectly-plastic slider (doc/physics.md, section 5.3). Plain C++, no YADE type.
#pragma once

#include "hmsph/physics/types.hpp"

namespace hmsph {

/// What a step of the slider gives: the force on the particle [N] (in the wall's plane),
/// the slip after the step [m] (in the wall's plane) and the energy dissipated by the
/// step's slip [J].
struct WallShear {
    Vector3 force = Vector3::Zero();
    Vector3 slip = Vector3::Zero();
    double dissipated = 0;
    bool slipping = false; // the force is at the strength
};

/// One step of the slider: `displacement` is the particle's displacement from its reference
/// position, `slip` the slip of the last step, `normal` the wall's unit normal. The part of
/// the displacement in the wall's plane, u, less the slip is the elastic stretch: the force
/// is F = -stiffness (u - slip). Where |F| exceeds `strength` [N] it is scaled back to it
/// and the slip moves to u + F / stiffness (a radial return: the slip goes along the force's
/// line, against the force), dissipating strength x |slip increment|. A strength of zero
/// gives no force and a slip that follows u. Throws std::invalid_argument for a stiffness
/// that is not positive and finite, a strength that is negative or not finite, or a normal
/// that is not of unit length (to 1e-9).
WallShear wall_shear(const Vector3& displacement, const Vector3& slip, const Vector3& normal, double stiffness,
                     double strength);

} // namespace hmsph
