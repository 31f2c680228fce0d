#include "SphWallShearEngine.hpp"

#include <hmsph/physics/interface.hpp>
#include <hmsph/yade/Interaction.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace yade {

void SphWallShearEngine::postLoad() {
    if (!(std::isfinite(residualShear) && residualShear >= 0))
        throw std::invalid_argument("SphWallShearEngine.residualShear must be >= 0 and finite, got " +
                                    std::to_string(residualShear));
    if (!(std::isfinite(stiffness) && stiffness > 0))
        throw std::invalid_argument("SphWallShearEngine.stiffness must be positive and finite, got " +
                                    std::to_string(stiffness));
    const Real n = normal.norm();
    if (!(std::isfinite(n) && n > 0))
        throw std::invalid_argument("SphWallShearEngine.normal must be a finite, non-zero vector");
    normal /= n;
    bodiesSeen_ = 0; // look at the particles again
}

void SphWallShearEngine::collect() {
    static const int stateIndex = FracturingSphState().getClassIndex();
    const auto& bodies = scene->bodies->body;
    wall_.assign(bodies.size(), 0);
    held_.clear();
    for (const shared_ptr<Body>& b : bodies) {
        if (!b || !b->state || b->state->getClassIndex() != stateIndex) continue;
        const auto& s = static_cast<const FracturingSphState&>(*b->state);
        if (s.isBoundary && !s.smoothMirror()) wall_[b->id] = 1;
    }
    for (const shared_ptr<Body>& b : bodies) {
        if (!b || !b->state || b->state->getClassIndex() != stateIndex) continue;
        auto& s = static_cast<FracturingSphState&>(*b->state);
        if (s.isBoundary) continue;
        if (s.wallPairs < 0) {
            int count = 0;
            for (const auto& [other, I] : b->intrs)
                if (isWall(other) && I && I->isReal()) ++count;
            for (int other : s.severed)
                if (isWall(other)) ++count;
            s.wallPairs = count;
        }
        if (s.wallPairs > 0) held_.push_back(b->id);
    }
    bodiesSeen_ = bodies.size();
}

void SphWallShearEngine::action() {
    static const int stateIndex = FracturingSphState().getClassIndex();
    if (bodiesSeen_ != scene->bodies->body.size()) collect();
    long detached = 0, sliding = 0;
    Real largest = 0;
    for (int id : held_) {
        const shared_ptr<Body>& b = scene->bodies->body[id];
        if (!b || !b->state || b->state->getClassIndex() != stateIndex) continue; // erased, or given another state
        auto& s = static_cast<FracturingSphState&>(*b->state);
        int cut = 0;
        for (int other : s.severed)
            if (isWall(other)) ++cut;
        if (cut == 0) {
            s.wallForce = Vector3r::Zero();
            continue;
        }
        ++detached;
        const auto* m = dynamic_cast<const FracturingSphMat*>(b->material.get());
        if (!m)
            throw std::runtime_error("SphWallShearEngine: body " + std::to_string(id) +
                                     " has a FracturingSphState but no FracturingSphMat");
        const hmsph::MaterialParameters p = m->parametersAtStep(m->waterDependence ? m->waterStep(s.waterContent) : 0);
        const Real volume = s.volume();
        if (!(volume > 0))
            throw std::runtime_error("SphWallShearEngine: body " + std::to_string(id) +
                                     " has no volume (rho = " + std::to_string(s.rho) + ")");
        const Real size = std::cbrt(volume);
        const Real shearModulus = p.young_modulus / (2 * (1 + p.poisson_ratio));
        const Real fraction = std::min(Real(1), Real(cut) / Real(s.wallPairs));
        const Real strength = residualShear * p.cohesion * s.strengthFactor * size * size * fraction;
        const hmsph::WallShear w =
            hmsph::wall_shear(s.pos - s.refPos, s.wallSlip, normal, stiffness * shearModulus * size, strength);
        s.wallSlip = w.slip;
        s.wallForce = w.force;
        dissipation += w.dissipated;
        if (w.slipping) ++sliding;
        largest = std::max(largest, Real(w.slip.norm()));
        scene->forces.addForce(id, w.force);
    }
    nWallParticles = held_.size();
    nDetached = detached;
    nSliding = sliding;
    maxSlip = largest;
}

} // namespace yade

HMSPH_REGISTER(SphWallShearEngine)
