// SphShrinkageEngine: the imposed volumetric shrinkage of drying, ramped in time.
#pragma once
#include "FracturingSph.hpp"
#include <hmsph/yade/Engine.hpp>

namespace yade {

class SphShrinkageEngine : public GlobalEngine {
public:
    std::string mode = "uniform";     // 'uniform', 'linear' (over height) or 'perParticle'
    std::string form = "eigenstrain"; // 'eigenstrain' or 'stress' (the paper's shrinkage stress E x strain)
    Real finalShrinkage = -0.01;      // uniform mode [-]
    Real topShrinkage = -0.02;        // linear mode, at zTop [-]
    Real bottomShrinkage = -0.01;     // linear mode, at zBottom [-]
    Real zBottom = 0, zTop = 1;       // heights of the bottom and top layers (reference positions) [m]
    Real startTime = 0;               // ramp start [s]
    Real duration = 1;                // ramp duration [s]
    Real progress = 0;                // fraction of the ramp done (read-only)

    HMSPH_CLASS(
        SphShrinkageEngine, GlobalEngine,
        "Imposes drying shrinkage on the real SPH particles as a volumetric eigenstrain (negative = shrinkage), ramped "
        "linearly in time from startTime over duration, then held. mode='uniform': finalShrinkage everywhere; "
        "'linear': from bottomShrinkage at zBottom to topShrinkage at zTop (particle reference height refPos.z, "
        "clamped); 'perParticle': each particle's FracturingSphState.finalShrinkage. form='stress' reads these "
        "values as the paper's shrinkage-stress strains (see form). It sets FracturingSphState.shrinkageTarget; "
        "SphStressEngine applies it.")
    template <class V>
    static void attributes(V& v) {
        v(&SphShrinkageEngine::mode, "mode", "'uniform', 'linear' (over height) or 'perParticle'.");
        v(&SphShrinkageEngine::form, "form",
          "How the shrinkage values load the particles. 'eigenstrain': each is the volumetric eigenstrain imposed (the "
          "stress follows the total strain minus it). 'stress': each is the paper's volumetric strain whose shrinkage "
          "stress, E x the strain's increment, is added isotropically at every step, which is the eigenstrain "
          "3 (1 - 2 nu) x the strain (E / K): 1.8 x for nu = 0.2, 1.2 x for nu = 0.3. "
          "FracturingSphState.shrinkage holds the eigenstrain applied.");
        v(&SphShrinkageEngine::finalShrinkage, "finalShrinkage", "Final volumetric shrinkage in 'uniform' mode [-].");
        v(&SphShrinkageEngine::topShrinkage, "topShrinkage",
          "Final volumetric shrinkage at zTop in 'linear' mode [-].");
        v(&SphShrinkageEngine::bottomShrinkage, "bottomShrinkage",
          "Final volumetric shrinkage at zBottom in 'linear' mode [-].");
        v(&SphShrinkageEngine::zBottom, "zBottom", "Height of the bottom layer for 'linear' mode [m].");
        v(&SphShrinkageEngine::zTop, "zTop", "Height of the top layer for 'linear' mode [m].");
        v(&SphShrinkageEngine::startTime, "startTime", "Time at which shrinkage starts [s].");
        v(&SphShrinkageEngine::duration, "duration", "Time over which shrinkage ramps to its final value [s].");
        v(&SphShrinkageEngine::progress, "progress", "Fraction of the ramp done at the last step [-].",
          hmsph::reg::ReadOnly);
    }
    void postLoad();
    void action() override;
    Real ramp(Real time) const;
};

} // namespace yade
