// SphWallShearEngine: a rough wall keeps a shear strength for the soil that broke away
// from it (an elastic-perfectly-plastic slider per particle, through the physics core).
#pragma once
#include "FracturingSph.hpp"
#include <hmsph/yade/Engine.hpp>

namespace yade {

class SphWallShearEngine : public GlobalEngine {
public:
    Real residualShear = 0.5;               // the slider's strength per area over the particle's cohesion [-]
    Real stiffness = 1;                     // the slider's stiffness over G V^(1/3) [-]
    Vector3r normal = Vector3r::UnitZ();    // the wall's unit normal
    Real dissipation = 0;                   // energy dissipated by slip so far [J]
    long nWallParticles = 0, nDetached = 0; // last step (read-only)
    long nSliding = 0;                      // last step (read-only)
    Real maxSlip = 0;                       // last step [m] (read-only)

    HMSPH_CLASS(
        SphWallShearEngine, GlobalEngine,
        "The shear strength a rough wall (the base: virtual SPH particles, FracturingSphState.isBoundary, that are not "
        "a smooth mirror) keeps for the soil that broke away from it, as the soil keyed into sandpaper does. A real "
        "particle with pairs to the wall's virtual particles (FracturingSphState.wallPairs, counted the first time "
        "the engine sees it) is held by a slider in the wall's plane once some of those pairs are cut "
        "by full fractures: a spring of stiffness k = stiffness x G V^(1/3) between its displacement from refPos and "
        "its slip (FracturingSphState.wallSlip) whose force is capped at the strength residualShear x C x "
        "strengthFactor x V^(2/3) x (the fraction of its wall pairs cut), C the cohesion and G the shear modulus of "
        "its material at its water content, V its volume. Beyond the cap the particle slips (a radial return), "
        "dissipating the cap times the slip (dissipation). While none of its wall pairs is cut the slider carries "
        "nothing: the pairs hold the particle. Put it after SphStressEngine and before NewtonIntegrator; it adds "
        "the force to Scene::forces from one thread, so a run does not depend on the number of threads.")
    template <class V>
    static void attributes(V& v) {
        v(&SphWallShearEngine::residualShear, "residualShear",
          "Strength of the slider per area of the particle's footprint V^(2/3), over its cohesion "
          "(FracturingSphMat.cohesion x FracturingSphState.strengthFactor, at its water content) [-], >= 0. "
          "0 gives no force: the broken soil slides freely, as without the engine.");
        v(&SphWallShearEngine::stiffness, "stiffness",
          "Stiffness of the slider over G V^(1/3), G the shear modulus of the particle's material at its water "
          "content [-], > 0: 1 is the shear stiffness of a particle's own height of soil.");
        v(&SphWallShearEngine::normal, "normal",
          "Unit normal of the wall (the base's: +z); the slider acts in the plane normal to it. Set to any non-zero "
          "vector, it is normalised.");
        v(&SphWallShearEngine::dissipation, "dissipation", "Energy dissipated by the sliders' slip so far [J].");
        using hmsph::reg::NoSave;
        using hmsph::reg::ReadOnly;
        v(&SphWallShearEngine::nWallParticles, "nWallParticles",
          "Real particles with pairs to a rough wall at the last step.", ReadOnly | NoSave);
        v(&SphWallShearEngine::nDetached, "nDetached",
          "Of them, those with some of their wall pairs cut (held by the slider) at the last step.", ReadOnly | NoSave);
        v(&SphWallShearEngine::nSliding, "nSliding", "Of them, those slipping at the last step.", ReadOnly | NoSave);
        v(&SphWallShearEngine::maxSlip, "maxSlip", "Largest slip of any particle at the last step [m].",
          ReadOnly | NoSave);
    }
    void postLoad();
    void action() override;

private:
    std::vector<char> wall_; // body id -> a virtual particle of a rough wall
    std::vector<int> held_;  // ids of the real particles with wall pairs
    size_t bodiesSeen_ = 0;  // the body count when wall_ and held_ were made
    bool isWall(int id) const { return id >= 0 && size_t(id) < wall_.size() && wall_[id]; }
    void collect();
};

} // namespace yade
