#include "SphTimeStepper.hpp"

#include <cmath>
#include <vector>

namespace yade {

void SphTimeStepper::postLoad() {
    if (!(std::isfinite(courant) && courant > 0 && courant <= 1))
        throw std::invalid_argument("SphTimeStepper.courant must be in (0, 1], got " + std::to_string(courant));
    if (period < 1) throw std::invalid_argument("SphTimeStepper.period must be >= 1, got " + std::to_string(period));
    if (!(std::isfinite(dtMax) && dtMax >= 0))
        throw std::invalid_argument("SphTimeStepper.dtMax must be >= 0, got " + std::to_string(dtMax));
}

Real SphTimeStepper::stableDt() const {
    static const int shapeIndex = SphParticle().getClassIndex();
    static const int materialIndex = FracturingSphMat().getClassIndex();
    static const int stateIndex = FracturingSphState().getClassIndex();
    struct Item {
        Real h, young, poisson, rho;
    };
    std::vector<Item> items;
    Real vmax = 0;
    for (const shared_ptr<Body>& b : scene->bodies->body) {
        if (!b || !b->shape || b->shape->getClassIndex() != shapeIndex) continue;
        if (!b->material || b->material->getClassIndex() != materialIndex) continue;
        const auto& m = static_cast<const FracturingSphMat&>(*b->material);
        Real rho = m.density, young = m.young;
        if (b->state && b->state->getClassIndex() == stateIndex) {
            const auto& s = static_cast<const FracturingSphState&>(*b->state);
            if (s.rho > 0) rho = s.rho;
            if (!s.isBoundary) vmax = std::max(vmax, s.vel.norm());
            if (!s.isBoundary) young = m.youngAt(s.waterContent); // a drier particle is stiffer
        }
        items.push_back({static_cast<const SphParticle&>(*b->shape).smoothingLength, young, m.poisson, rho});
    }
    Real dt = 0;
    for (const Item& it : items) {
        const Real d = hmsph::cfl_time_step(courant, it.h, hmsph::p_wave_speed(it.young, it.poisson, it.rho), vmax);
        if (dt == 0 || d < dt) dt = d;
    }
    return dt;
}

void SphTimeStepper::action() {
    if (scene->iter % period != 0 && computedDt > 0) return;
    Real dt = stableDt();
    if (!(dt > 0)) return;
    if (dtMax > 0) dt = std::min(dt, dtMax);
    computedDt = dt;
    scene->dt = dt;
}

} // namespace yade

HMSPH_REGISTER(SphTimeStepper)
