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
    bool keepPairs = true;           // keep the pair list while no SPH pair is made (False: collect it every step)
    // read-only
    Real dryingTime = 0;       // [s]
    Real evaporated = 0;       // [kg]
    Real water = 0;            // [kg]
    Real meanWaterContent = 0; // [-]
    Real surfaceArea = 0;      // [m^2]
    Real crackArea = 0;        // [m^2]
    long substeps = 0;
    long nPairCollections = 0; // steps that collected the pair list from the interactions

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
        v(&SphMoistureEngine::keepPairs, "keepPairs",
          "Keep the list of pairs from step to step while no SPH pair is made, dropping from it the pairs whose "
          "interaction was erased (cut by a fracture, or out of the kernel support), instead of collecting it from the "
          "interactions at every step that erased one (False). The results are the same bit for bit; False is slower "
          "where pairs are cut, and is there to check that.");
        v(&SphMoistureEngine::dryingTime, "dryingTime", "Drying time so far [s].", ReadOnly);
        v(&SphMoistureEngine::evaporated, "evaporated", "Water mass evaporated so far [kg].", ReadOnly);
        v(&SphMoistureEngine::water, "water", "Water mass in the real particles at the last step [kg].", ReadOnly);
        v(&SphMoistureEngine::meanWaterContent, "meanWaterContent",
          "Water over solids of all real particles at the last step [-].", ReadOnly);
        v(&SphMoistureEngine::surfaceArea, "surfaceArea", "Drying surface (sum of dryingArea) [m^2].", ReadOnly);
        v(&SphMoistureEngine::crackArea, "crackArea", "Crack faces (sum of crackFaceArea) [m^2].", ReadOnly);
        v(&SphMoistureEngine::substeps, "substeps", "Diffusion substeps of the last step.", ReadOnly);
        v(&SphMoistureEngine::nPairCollections, "nPairCollections",
          "Steps at which the pair list was collected from the interactions, since the engine was made or loaded "
          "(at the others it was kept).",
          ReadOnly | hmsph::reg::NoSave);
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
    // A pair of the list, from the interaction (geom) it was collected from.
    struct Entry {
        int id1, id2; // body ids, id1 real
        hmsph::DiffusionPair pair;
        Real moment;
        const void* geom; // the interaction's SphGeom when the list was collected
        // its terms of the kernel sums: w1 to shepard_[s1], w2 to shepard_[s2] (s2 -1: none)
        int s1, s2;
        Real w1, w2;
        bool operator<(const Entry& o) const { return id1 != o.id1 ? id1 < o.id1 : id2 < o.id2; }
    };
    std::vector<Entry> entries_;    // sorted by body ids: the list's order whatever the interactions' order
    std::vector<Real> selfShepard_; // V_i W(0) of each real particle
    std::vector<hmsph::DiffusionPair> pairs_;
    std::vector<Real> norm_, volume_, dryDensity_, solidMass_;
    std::vector<Real> shepard_;               // sum_j V_j W_ij over the pairs (and itself), at the reference positions
    std::vector<hmsph::DiffusivityLaw> laws_; // one per material
    std::vector<int> lawOf_;                  // per real particle: its material's law in laws_
    std::vector<const Body*> lastBodies_;     // real_'s bodies when the pairs were collected
    // The pair list is kept while the real particles stay the same and no SphGeom or SphPhys
    // is made (SphPairLog); the entries whose SphGeom was destroyed since leave it.
    size_t bodyCount_ = 0;
    bool collected_ = false;
    unsigned long pairsMade_ = 0;    // SphPairLog::made() when the list was collected
    unsigned long destructions_ = 0; // SphPairLog's destructions when they were last read
    long severedCount_ = -1;
    void collect();
    void collectPairs();
    bool dropPairs(std::vector<const void*>& destroyed);
    void finishPairs(); // pairs_, norm_ and shepard_ from entries_
    void crackFaces();
    void check() const;
};

} // namespace yade
