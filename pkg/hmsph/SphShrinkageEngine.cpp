#include "SphShrinkageEngine.hpp"

#include <algorithm>
#include <cmath>

namespace yade {

void SphShrinkageEngine::postLoad() {
    auto bad = [](const std::string& attr, const std::string& rule, Real v) {
        throw std::invalid_argument("SphShrinkageEngine." + attr + " must be " + rule + ", got " + std::to_string(v));
    };
    if (form != "eigenstrain" && form != "stress")
        throw std::invalid_argument("SphShrinkageEngine.form must be 'eigenstrain' or 'stress', got '" + form + "'");
    if (mode != "uniform" && mode != "linear" && mode != "perParticle")
        throw std::invalid_argument("SphShrinkageEngine.mode must be 'uniform', 'linear' or 'perParticle', got '" +
                                    mode + "'");
    if (!(std::isfinite(duration) && duration > 0)) bad("duration", "positive and finite", duration);
    if (!std::isfinite(startTime)) bad("startTime", "finite", startTime);
    for (auto [name, value] : {std::pair<const char*, Real>{"finalShrinkage", finalShrinkage},
                               {"topShrinkage", topShrinkage},
                               {"bottomShrinkage", bottomShrinkage},
                               {"zBottom", zBottom},
                               {"zTop", zTop}})
        if (!std::isfinite(value)) bad(name, "finite", value);
    for (auto [name, value] : {std::pair<const char*, Real>{"finalShrinkage", finalShrinkage},
                               {"topShrinkage", topShrinkage},
                               {"bottomShrinkage", bottomShrinkage}})
        if (!(value > -1 && value < 1)) bad(name, "a volumetric strain in (-1, 1)", value);
    if (mode == "linear" && !(zTop > zBottom)) bad("zTop", "above zBottom (" + std::to_string(zBottom) + ")", zTop);
}

Real SphShrinkageEngine::ramp(Real time) const {
    return std::clamp((time - startTime) / duration, Real(0), Real(1));
}

void SphShrinkageEngine::action() {
    static const int stateIndex = FracturingSphState().getClassIndex();
    progress = ramp(scene->time);
    const bool linear = mode == "linear", perParticle = mode == "perParticle", stress = form == "stress";
    for (const shared_ptr<Body>& b : scene->bodies->body) {
        if (!b || !b->state || b->state->getClassIndex() != stateIndex) continue;
        auto& s = static_cast<FracturingSphState&>(*b->state);
        if (s.isBoundary) continue;
        Real final = finalShrinkage;
        if (linear) {
            const Real z = std::clamp((s.refPos[2] - zBottom) / (zTop - zBottom), Real(0), Real(1));
            final = bottomShrinkage + (topShrinkage - bottomShrinkage) * z;
        } else if (perParticle) {
            final = s.finalShrinkage;
        }
        if (stress) {
            // E dEps I added to the stress = the eigenstrain E/K dEps = 3 (1 - 2 nu) dEps
            const auto* m = dynamic_cast<const FracturingSphMat*>(b->material.get());
            if (m) final *= 3 * (1 - 2 * m->poisson);
        }
        s.shrinkageTarget = progress * final;
    }
}

} // namespace yade

HMSPH_REGISTER(SphShrinkageEngine)
