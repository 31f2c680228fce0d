// SphMoistureEngine: drying. The water content of the SPH particles diffuses through the
// particles (the physics core's SPH diffusion operator, pkg/hmsph/physics/moisture.hpp),
// evaporates at the drying surface and through the faces of open cracks, and drives the
// shrinkage eigenstrain through the material's shrinkage law.
#pragma once
#include "FracturingSph.hpp"
#include <hmsph/yade/Engine.hpp>

namespace yade {

class SphMoistureEngine : public GlobalEngine {
public:
    Real timeScale = 1e4;            // drying seconds per mechanical second [-]
    std::string surfaceLaw = "flux"; // 'flux', 'exchange' or 'sealed'
    Real evaporationFlux = 2.3e-5;   // water mass per area and time, 'flux' [kg/(m^2 s)]
    Real transferCoefficient = 1e-7; // 'exchange': q = k rho_d (w - airWaterContent) [m/s]
    Real airWaterContent = 0.05;     // 'exchange': water content in equilibrium with the air [-]
    Real crackDrying = 1;            // evaporation through crack faces, x that of the surface [-]
    bool shrinkage = true;           // set the shrinkage eigenstrain from the water content
    Real stability = 0.5;            // fraction of the largest stable substep [-]
    // read-only
    Real dryingTime = 0;       // [s]
    Real evaporated = 0;       // [kg]
    Real water = 0;            // [kg]
    Real meanWaterContent = 0; // [-]
    Real surfaceArea = 0;      // [m^2]
    Real crackArea = 0;        // [m^2]
    long substeps = 0;

    HMSPH_CLASS(
        SphMoistureEngine, GlobalEngine,
        "Drying of fracturing SPH particles. Every step it advances the water content w "
        "(FracturingSphState.waterContent) of the real particles over timeScale x dt of drying time: diffusion "
        "through the particles with the diffusivity law of their material (FracturingSphMat.diffusivityLaw), an SPH "
        "second-derivative form written pair by pair, so that water is conserved to round-off and the error falls as "
        "dx^2 (doc/physics.md, section 5.6), in explicit substeps small enough that no new extremum of w appears; and "
        "evaporation, surfaceLaw's flux through each particle's dryingArea (the sample's drying surface) and "
        "crackDrying x that through its crackFaceArea (the faces of its pairs cut by full fractures). Pairs cut by a "
        "fracture carry no water; the diffusion uses the reference positions (refPos: small strains). A virtual "
        "particle with a mirror takes its mirror's w, so that a wall of them (the base) is sealed: the field's "
        "normal gradient is zero there; particles without neighbours across a free face are sealed there too. With "
        "shrinkage, it sets each real particle's shrinkage eigenstrain (FracturingSphState.shrinkageTarget) from its "
        "w through its material's shrinkage law, in place of a SphShrinkageEngine (which must then not be in the "
        "engine list). The water of a particle is its mass of solids dryDensity x spacing^3 times w; its mechanical "
        "mass is left as it is (the drying is slow, the mechanics quasi-static). Put it after SphStressEngine.")
    template <class V>
    static void attributes(V& v) {
        using hmsph::reg::ReadOnly;
        v(&SphMoistureEngine::timeScale, "timeScale",
          "Drying time per mechanical time [-], > 0: the drying (hours) is run on a clock timeScale times faster than "
          "the mechanics, which stays quasi-static as long as the shrinkage it drives ramps over many transit times of "
          "the sample (doc/physics.md, section 5.6).");
        v(&SphMoistureEngine::surfaceLaw, "surfaceLaw",
          "Evaporation at the drying surfaces: 'flux' (evaporationFlux, while w > the material's "
          "residualWaterContent), 'exchange' (transferCoefficient x dryDensity x (w - airWaterContent)) or "
          "'sealed' (none).");
        v(&SphMoistureEngine::evaporationFlux, "evaporationFlux",
          "Water mass evaporated per unit area and drying time, surfaceLaw 'flux' [kg/(m^2 s)], >= 0; 2.3e-5 is "
          "2 mm of water a day, a laboratory drying rate.");
        v(&SphMoistureEngine::transferCoefficient, "transferCoefficient",
          "Surface transfer coefficient k of surfaceLaw 'exchange' [m/s], >= 0: the flux is k rho_d (w - "
          "airWaterContent).");
        v(&SphMoistureEngine::airWaterContent, "airWaterContent",
          "Water content in equilibrium with the air, surfaceLaw 'exchange' [-], >= 0.");
        v(&SphMoistureEngine::crackDrying, "crackDrying",
          "Evaporation through crack faces as a fraction of that through the drying surface [-], in [0, 1] (the air "
          "in a narrow crack is moister than above the sample).");
        v(&SphMoistureEngine::shrinkage, "shrinkage",
          "Whether the water content sets the particles' shrinkage eigenstrain (the material's shrinkage law).");
        v(&SphMoistureEngine::stability, "stability",
          "Substep as a fraction of the largest step that keeps every new w a convex combination of the old ones [-], "
          "in (0, 1].");
        v(&SphMoistureEngine::dryingTime, "dryingTime", "Drying time so far [s].", ReadOnly);
        v(&SphMoistureEngine::evaporated, "evaporated", "Water mass evaporated so far [kg].", ReadOnly);
        v(&SphMoistureEngine::water, "water", "Water mass in the real particles at the last step [kg].", ReadOnly);
        v(&SphMoistureEngine::meanWaterContent, "meanWaterContent",
          "Water over solids of all real particles at the last step [-].", ReadOnly);
        v(&SphMoistureEngine::surfaceArea, "surfaceArea", "Drying surface (sum of dryingArea) [m^2].", ReadOnly);
        v(&SphMoistureEngine::crackArea, "crackArea", "Crack faces (sum of crackFaceArea) [m^2].", ReadOnly);
        v(&SphMoistureEngine::substeps, "substeps", "Diffusion substeps of the last step.", ReadOnly);
    }
    void postLoad();
    void action() override;

private:
    struct Particle {
        const Body* body;
        FracturingSphState* state;
        const FracturingSphMat* material;
        Real spacing, smoothingLength;
    };
    std::vector<Particle> real_; // the real SPH particles
    std::vector<int> valueOf_;   // body id -> index in real_ of the particle whose w it has, -1 none
    std::vector<int> imageOf_;   // body id -> 1 if it is a virtual particle with a mirror
    std::vector<hmsph::DiffusionPair> pairs_;
    std::vector<Real> norm_, volume_, dryDensity_, solidMass_;
    std::vector<Real> shepard_;               // sum_j V_j W_ij over the pairs (and itself), at the reference positions
    std::vector<hmsph::DiffusivityLaw> laws_; // one per material
    std::vector<int> lawOf_;                  // per real particle: its material's law in laws_
    std::vector<const Body*> lastBodies_;     // real_'s bodies when the pairs were collected
    // the state of the lists: rebuilt when one of these changes
    unsigned long pairChanges_ = ~0ul;
    size_t interactionCount_ = 0, bodyCount_ = 0;
    long severedCount_ = -1;
    void collect();
    void collectPairs();
    void crackFaces();
    void check() const;
};

} // namespace yade
