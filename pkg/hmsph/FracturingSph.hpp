// The fracturing-SPH model family, the YADE way: the particle's Shape and its Bo1
// functor, the Material and its State, the pair's IGeom and IPhys with their Ig2 and
// Ip2 functors, and the Law2 functor of the SPH momentum equation.
// The physics is in pkg/hmsph/physics (no YADE type there); these classes store state
// and call it. Units: SI (m, s, kg, Pa, N/m).
#pragma once
#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <vector>
#include <hmsph/physics/physics.hpp>
#include <hmsph/yade/Body.hpp>
#include <hmsph/yade/Bound.hpp>
#include <hmsph/yade/Functor.hpp>
#include <hmsph/yade/Interaction.hpp>
#include <hmsph/yade/Material.hpp>
#include <hmsph/yade/Registration.hpp>
#include <hmsph/yade/Scene.hpp>
#include <hmsph/yade/Shape.hpp>
#include <hmsph/yade/State.hpp>

namespace yade {

// ---------------------------------------------------------------------------------
// Shape
// ---------------------------------------------------------------------------------
class SphParticle : public Sphere {
public:
    Real spacing = 1e-3;           // initial particle spacing dx [m]
    Real smoothingLength = 1.3e-3; // kernel smoothing length h [m]

    SphParticle() {
        createIndex();
        radius = spacing / 2;
    }
    HMSPH_CLASS(SphParticle, Sphere,
                "An SPH particle of a continuum. It is a Sphere (radius = spacing/2) for YADE's renderer and "
                "exporters; its kernel reaches 2 smoothingLength. Use hmsph.particle() to make one.")
    HMSPH_INDEXABLE(SphParticle, Sphere)
    template <class V>
    static void attributes(V& v) {
        v(&SphParticle::spacing, "spacing", "Initial particle spacing dx [m]; the particle's volume is dx^3.");
        v(&SphParticle::smoothingLength, "smoothingLength", "Kernel smoothing length h [m]; the kernel support is 2h.");
    }
    void postLoad();
    Real supportRadius() const { return 2 * smoothingLength; }
};

// Axis-aligned box covering half the kernel support around the particle, so that the
// boxes of two particles overlap whenever they are within each other's support.
class Bo1_SphParticle_Aabb : public BoundFunctor {
public:
    Real aabbEnlargeFactor = 1.0;

    HMSPH_CLASS(Bo1_SphParticle_Aabb, BoundFunctor,
                "Bounding box of an SphParticle: +/- aabbEnlargeFactor x smoothingLength around it (half the kernel "
                "support), so that the collider finds every pair within the kernel support.")
    template <class V>
    static void attributes(V& v) {
        v(&Bo1_SphParticle_Aabb::aabbEnlargeFactor, "aabbEnlargeFactor",
          "Factor on the box half-size smoothingLength [-]; >= 1.");
    }
    void postLoad();
    std::string get1DFunctorType1() const override { return "SphParticle"; }
    void go(const shared_ptr<Shape>& shape, shared_ptr<Bound>& bound, const Se3r& se3, const Body*) override;
};

// ---------------------------------------------------------------------------------
// Material and State
// ---------------------------------------------------------------------------------
class FracturingSphState;

// The default clay of FracturingSphMat, defined once: Werribee clay as the samples are
// prepared (hmsph::werribee_clay at hmsph::kWerribeeSampleGwc).
inline const hmsph::MaterialParameters& defaultClay() {
    static const hmsph::MaterialParameters clay = hmsph::werribee_clay(hmsph::kWerribeeSampleGwc);
    return clay;
}

class FracturingSphMat : public FrictMat {
public:
    // young, poisson, density and frictionAngle (the crack's, radians) come from FrictMat;
    // the constructor sets them from defaultClay() too.
    Real tensileStrength = defaultClay().tensile_strength;    // sigma_t [Pa]
    Real cohesion = defaultClay().cohesion;                   // C [Pa]
    Real fractureEnergyI = defaultClay().fracture_energy_I;   // G_I [N/m]
    Real fractureEnergyII = defaultClay().fracture_energy_II; // G_II [N/m]
    Real crackPenalty = defaultClay().crack_penalty;          // kappa [-]
    Real effectiveSizeRatio = 2.0;                            // H = ratio x smoothing length
    std::string kernel = "CubicSpline";                       // or "WendlandC2"
    Real smoothingRatio = 1.3;                                // h / dx
    bool kernelCorrection = true;                             // Bonet-Lok correction of the velocity gradient
    bool secondOrderCorrection = true;                        // quadratic-exact gradient where the support is cut
    Real hourglassControl = 0.1;                              // alpha_hg: stiffness against zero-energy modes, x young
    Real correctionFloor = 0.25;                              // smallest singular value of the moment matrix inverted
    Real crackCutRadius = 0.75;           // reach of a full fracture's cut across its plane, x spacing
    Real viscosityAlpha = 1.0;            // Monaghan alpha
    Real viscosityBeta = 0.0;             // Monaghan beta
    Real artificialStressEpsilon = 0.3;   // Monaghan/Gray epsilon
    Real artificialStressExponent = 2.55; // exponent n of f_ij = W(r)/W(dx)
    // moisture (SphMoistureEngine); water contents are gravimetric fractions (0.8 = 80 % GWC)
    Real dryDensity = 0; // rho_d [kg/m^3]; the constructor: the slurry's at 80 %
    std::string diffusivityLaw = "constant";
    Real diffusivity = 1e-8;                                        // D at referenceWaterContent [m^2/s]
    Real diffusivityExponent = 0;                                   // d ln D / dw, exponential law [-]
    std::vector<Real> diffusivityTableWater, diffusivityTableValue; // table law [-], [m^2/s]
    Real referenceWaterContent = 0.8;          // w of the material's properties, zero shrinkage [-]
    Real residualWaterContent = 0.05;          // evaporation stops here [-]
    Real shrinkageCoefficient = 0;             // volumetric strain per unit w [-]; constructor: rho_d / rho_w
    Real shrinkageLimit = 0.2;                 // no shrinkage below [-]
    bool waterDependence = false;              // E, strengths, energies follow the water content
    Real youngWaterExponent = -10.29;          // d ln E / dw [-] (Werribee clay)
    Real strengthWaterExponent = -11.1;        // d ln sigma_t / dw = d ln C / dw [-]
    Real fractureEnergyWaterExponent = -14.69; // d ln G_I / dw = d ln G_II / dw [-]
    // The properties change in steps of this water content (0.01 % GWC), counted from
    // referenceWaterContent, where they are exactly the material's.
    static constexpr Real kWaterContentStep = 1e-4;

    FracturingSphMat();
    HMSPH_CLASS(FracturingSphMat, FrictMat,
                "Clay as fracturing SPH particles: isotropic elasticity (young, poisson) with an embedded "
                "cohesive-frictional crack per particle (tensileStrength, cohesion, frictionAngle [rad], "
                "fractureEnergyI/II), and the SPH settings of the particles made of it. Defaults: Werribee clay at "
                "80 % water content. Bodies made of it need a FracturingSphState (newAssocState gives one).")
    HMSPH_INDEXABLE(FracturingSphMat, FrictMat)
    template <class V>
    static void attributes(V& v) {
        v(&FracturingSphMat::tensileStrength, "tensileStrength", "Tensile strength sigma_t of the crack law [Pa].");
        v(&FracturingSphMat::cohesion, "cohesion", "Cohesion C of the crack law [Pa].");
        v(&FracturingSphMat::fractureEnergyI, "fractureEnergyI", "Mode-I fracture energy G_I [N/m].");
        v(&FracturingSphMat::fractureEnergyII, "fractureEnergyII", "Mode-II fracture energy G_II [N/m].");
        v(&FracturingSphMat::crackPenalty, "crackPenalty",
          "Penalty kappa of the crack's elastic stiffness kappa E/H [-].");
        v(&FracturingSphMat::effectiveSizeRatio, "effectiveSizeRatio",
          "Effective size H of a particle in its crack law, as a multiple of its smoothing length h [-]. The paper's "
          "H = V/S is dx for a lattice particle; here H is the width of a crack band: an SPH crack localises in a band "
          "about one kernel support wide (2h, some three particles), each of which cracks, and with H = 2h a crack "
          "dissipates about G_I per unit area (the notched bar of doc/validation.md; doc/physics.md, section 2.2). "
          "smoothingRatio x effectiveSizeRatio = 1 gives the paper's H = dx.");
        v(&FracturingSphMat::kernel, "kernel", "SPH kernel: 'CubicSpline' or 'WendlandC2' (both of support 2h).");
        v(&FracturingSphMat::smoothingRatio, "smoothingRatio",
          "Smoothing length over particle spacing h/dx [-], in [1, 2] (1.2-1.3 usual; a particle has about "
          "4.2 (2 h/dx)^3 neighbours, 80 at 1.3).");
        v(&FracturingSphMat::kernelCorrection, "kernelCorrection",
          "Whether the velocity gradient uses the Bonet-Lok kernel-gradient correction.");
        v(&FracturingSphMat::secondOrderCorrection, "secondOrderCorrection",
          "Whether particles whose kernel support is cut (free surfaces, edges; h |sum_j V_j grad W_ij| > 0.02) use "
          "the second-order correction, exact for quadratic fields, instead of the Bonet-Lok one, exact for linear "
          "fields only: at a free surface the latter gives the gradient a fraction of a spacing inside the particle, so "
          "that a beam 8 particles thick bends with 0.90 of its stiffness (0.98 with this). Needs kernelCorrection. "
          "Where cracking has begun (the particle or one of its neighbours has damage) and where the neighbourhood is "
          "too degenerate for it (a corner with few neighbours), the particle keeps the Bonet-Lok correction: a crack "
          "face's neighbourhood changes abruptly, and second-order weights there made a cracking bar unstable.");
        v(&FracturingSphMat::hourglassControl, "hourglassControl",
          "Stiffness alpha_hg against the zero-energy (hourglass) modes of the particle discretisation, as a multiple of "
          "young [-], >= 0 (0 switches it off). SPH computes each particle's strain from its neighbours' motion, so "
          "motions that alternate from particle to particle can leave every strain unchanged and meet no resistance (in a "
          "bar 4 particles thick, pulled at its ends, the core slid 40 um against the shell). Each pair of real, intact "
          "particles then carries a spring on its stretch not explained by the particles' velocity gradients "
          "(SphPhys.hourglass), which is zero for any motion up to quadratic, so that bending and uniform strains are "
          "unaffected; pairs with a cracked particle carry none.");
        v(&FracturingSphMat::correctionFloor, "correctionFloor",
          "Floor on the singular values of a particle's kernel moment matrix before it is inverted into the correction "
          "B [-], in (0, 1]: |B| <= 1/correctionFloor for particles with few neighbours (corners, crack faces).");
        v(&FracturingSphMat::crackCutRadius, "crackCutRadius",
          "When a particle fully fractures, the pairs of its neighbours that cross its crack plane within crackCutRadius x "
          "spacing of it are cut too (as well as its own pairs with the far side), so that a layer of fractured "
          "particles separates the two sides [-]; 0.75 covers a lattice plane (> 1/sqrt(2)).");
        v(&FracturingSphMat::viscosityAlpha, "viscosityAlpha", "Monaghan artificial viscosity alpha [-].");
        v(&FracturingSphMat::viscosityBeta, "viscosityBeta", "Monaghan artificial viscosity beta [-].");
        v(&FracturingSphMat::artificialStressEpsilon, "artificialStressEpsilon",
          "Artificial stress epsilon against the tensile instability [-] (0.3-0.5; 0 switches it off).");
        v(&FracturingSphMat::artificialStressExponent, "artificialStressExponent",
          "Exponent n of the artificial stress factor (W(r)/W(dx))^n [-] (2.55-4).");
        v(&FracturingSphMat::dryDensity, "dryDensity",
          "Dry density rho_d, mass of solids per unit volume [kg/m^3], for SphMoistureEngine: a particle holds "
          "rho_d spacing^3 of solids and rho_d spacing^3 w of water. Default: the saturated slurry of the default "
          "density, at 80 % water content with solids of specific gravity 2.7 (854.4).");
        v(&FracturingSphMat::diffusivityLaw, "diffusivityLaw",
          "Law of the moisture diffusivity D(w): 'constant' (diffusivity), 'exponential' (diffusivity x "
          "exp(diffusivityExponent (w - referenceWaterContent))) or 'table' (linear between the points "
          "(diffusivityTableWater, diffusivityTableValue); water contents outside the table are refused).");
        v(&FracturingSphMat::diffusivity, "diffusivity",
          "Moisture diffusivity D at referenceWaterContent [m^2/s] ('constant' and 'exponential' laws). Default "
          "1e-8, a value of the order reported for clays (1e-9 to 1e-7), not a measurement on Werribee clay.");
        v(&FracturingSphMat::diffusivityExponent, "diffusivityExponent",
          "d ln D / dw of the 'exponential' law [-] (per unit water content: 10 means D changes e-fold over 10 % "
          "GWC).");
        v(&FracturingSphMat::diffusivityTableWater, "diffusivityTableWater",
          "Water contents of the 'table' law, increasing [-].");
        v(&FracturingSphMat::diffusivityTableValue, "diffusivityTableValue",
          "Diffusivities of the 'table' law at diffusivityTableWater [m^2/s], positive.");
        v(&FracturingSphMat::referenceWaterContent, "referenceWaterContent",
          "Water content w0 the material's properties belong to, where the shrinkage strain is zero and the "
          "exponential diffusivity equals diffusivity [-] (0.8: the samples' 80 % GWC).");
        v(&FracturingSphMat::residualWaterContent, "residualWaterContent",
          "Water content below which a drying surface evaporates no more (air-dry) [-], >= 0.");
        v(&FracturingSphMat::shrinkageCoefficient, "shrinkageCoefficient",
          "Volumetric shrinkage strain per unit water content lost, above shrinkageLimit [-]: SphMoistureEngine "
          "imposes the eigenstrain shrinkageCoefficient (max(w, shrinkageLimit) - referenceWaterContent). Default: "
          "dryDensity / 1000, the volume of the water a saturated clay loses (normal shrinkage).");
        v(&FracturingSphMat::shrinkageLimit, "shrinkageLimit",
          "Shrinkage limit w_SL [-]: below it the clay loses water without shrinking (air enters the pores). Default "
          "0.2, a choice made here (no measured value for Werribee clay).");
        v(&FracturingSphMat::waterDependence, "waterDependence",
          "Whether a particle's Young's modulus, strengths (tensileStrength, cohesion) and fracture energies follow its "
          "water content w (FracturingSphState.waterContent): each is the material's value at referenceWaterContent "
          "w0 times exp(k (w - w0)), k its exponent (youngWaterExponent, strengthWaterExponent, "
          "fractureEnergyWaterExponent), in steps of 1e-4 of w. Poisson's ratio, the friction angle, the density, the "
          "pair constants (sound speed of the artificial viscosity, hourglass stiffness) and the time step's "
          "reference stay the material's, but SphTimeStepper uses each particle's modulus.");
        v(&FracturingSphMat::youngWaterExponent, "youngWaterExponent",
          "d ln E / dw [-], per unit water content (waterDependence). Default -10.29: Werribee clay, E = 1256 "
          "exp(-0.1029 GWC) MPa (Tran et al. 2020).");
        v(&FracturingSphMat::strengthWaterExponent, "strengthWaterExponent",
          "d ln sigma_t / dw, also that of the cohesion [-] (waterDependence). Default -11.1: Werribee clay, "
          "sigma_t = 5331.9 exp(-0.111 GWC) kPa.");
        v(&FracturingSphMat::fractureEnergyWaterExponent, "fractureEnergyWaterExponent",
          "d ln G_I / dw, also that of G_II [-] (waterDependence). Default -14.69: Werribee clay, G_I = 3063 "
          "exp(-0.1469 GWC) N/m.");
    }
    void postLoad();
    shared_ptr<State> newAssocState() const override;
    bool stateTypeOk(State* s) const override;

    // The physics core's parameters and kernel type of this material.
    hmsph::MaterialParameters parameters() const;
    hmsph::KernelType kernelType() const;
    Real pWaveSpeed() const;                        // sqrt((K + 4G/3)/rho) [m/s]
    hmsph::DiffusivityLaw diffusivityModel() const; // D(w) of the physics core
    hmsph::ShrinkageLaw shrinkageModel() const;     // its shrinkage law
    // waterDependence: the step of water content w lies in, and the parameters there
    // (parameters() exactly at step 0).
    long waterStep(Real w) const { return std::lround((w - referenceWaterContent) / kWaterContentStep); }
    hmsph::MaterialParameters parametersAtStep(long step) const;
    Real youngAt(Real w) const; // E of a particle at w (the material's without waterDependence)
};

class FracturingSphState : public State {
public:
    Matrix3r stress = Matrix3r::Zero();           // Cauchy stress, tension positive [Pa]
    Matrix3r velGrad = Matrix3r::Zero();          // velocity gradient L [1/s]
    Matrix3r artificialStress = Matrix3r::Zero(); // R [Pa m^6/kg^2]
    Matrix3r correction = Matrix3r::Identity();   // Bonet-Lok correction matrix B of the last step [-]
    Real rho = 0;                                 // current density [kg/m^3]
    Real effectiveSize = 0;                       // H [m]
    Real shrinkage = 0;                           // imposed volumetric eigenstrain so far [-]
    Real shrinkageTarget = 0;                     // imposed volumetric eigenstrain to reach [-]
    Real finalShrinkage = 0;                      // this particle's final shrinkage (per-particle mode)
    bool isBoundary = false;                      // virtual boundary particle
    int mirror = -1;                              // real particle whose stress a virtual one takes
    Matrix3r mirrorReflection = Matrix3r::Zero(); // zero: a rough wall; else the reflection of a smooth one
    Real strengthFactor = 1;                      // this particle's strengths over the material's
    bool crackActive = false;
    Vector3r crackNormal = Vector3r::UnitX();
    Vector3r crackTangent1 = Vector3r::UnitY();
    Vector3r crackTangent2 = Vector3r::UnitZ();
    Vector3r jump = Vector3r::Zero();        // (u_n, u_s1, u_s2) [m]
    Vector3r plasticJump = Vector3r::Zero(); // [m]
    Real accumulatedPlasticJump = 0;         // u^p [m]
    Real damage = 0;                         // D [-]
    int fullFractures = 0;
    Real maxDamage = 0;                             // largest D this particle reached [-]
    int crackInitiations = 0;                       // cracks opened in this particle
    Vector3r lastFractureNormal = Vector3r::Zero(); // normal of the last full fracture
    int joinedSide = 0;                             // side of that crack the particle joined: +1 (+normal), -1, 0 none
    std::vector<int> severed;                       // ids of neighbours cut off for good
    int solverFailures = 0;                         // steps whose local solve did not converge
    Real crackWork = 0;                             // work of the traction on the current crack's jump [J/m^2]
    Real fractureEnergy = 0;                        // energy dissipated by the cracks closed so far [J/m^2]
    Real dissipation = 0;                           // energy dissipated by all cracks of the particle [J/m^2]
    Real waterContent = 0.8;                        // gravimetric water content w [-]
    Real dryingArea = 0;                            // area of drying surface (not crack faces) [m^2]
    Real crackFaceArea = 0;                         // area of its crack faces (SphMoistureEngine) [m^2]
    int wallPairs = -1;                             // its pairs with a rough wall (SphWallShearEngine; -1 not counted)
    Vector3r wallSlip = Vector3r::Zero();           // slip on the wall after its bond broke [m]
    Vector3r wallForce = Vector3r::Zero();          // the wall's shear force on it at the last step [N]

    FracturingSphState() { createIndex(); }
    HMSPH_CLASS(FracturingSphState, State,
                "State of a fracturing SPH particle: its stress, velocity gradient, density, effective size, imposed "
                "shrinkage and embedded crack.")
    HMSPH_INDEXABLE(FracturingSphState, State)
    template <class V>
    static void attributes(V& v) {
        v(&FracturingSphState::stress, "stress", "Cauchy stress, tension positive [Pa].");
        v(&FracturingSphState::velGrad, "velGrad",
          "Velocity gradient L = grad v of the last step [1/s]; 0 for a virtual particle (its stress is that of "
          "the real particle it mirrors, and the hourglass control acts between real particles only, so it would "
          "enter nothing).");
        v(&FracturingSphState::artificialStress, "artificialStress",
          "Artificial stress R of the momentum equation [Pa m^6/kg^2].");
        v(&FracturingSphState::correction, "correction",
          "Kernel-gradient correction matrix B of the last step [-] (identity without correction, and for a virtual "
          "particle with no real neighbour); used by the velocity gradient and by the pair forces.");
        v(&FracturingSphState::rho, "rho", "Current density [kg/m^3].");
        v(&FracturingSphState::effectiveSize, "effectiveSize", "Effective size H = V/S of the particle [m].");
        v(&FracturingSphState::shrinkage, "shrinkage",
          "Volumetric eigenstrain imposed so far (negative = shrinkage) [-].");
        v(&FracturingSphState::shrinkageTarget, "shrinkageTarget",
          "Volumetric eigenstrain to be reached at the next stress update (set by SphShrinkageEngine) [-].");
        v(&FracturingSphState::finalShrinkage, "finalShrinkage",
          "Final volumetric shrinkage of this particle, used by SphShrinkageEngine(mode='perParticle') [-].");
        v(&FracturingSphState::isBoundary, "isBoundary",
          "Virtual boundary particle: fixed (its velocity is prescribed), part of the kernel sums; it does not deform "
          "and never cracks, and takes the stress of the real particle it mirrors (see mirror).");
        v(&FracturingSphState::strengthFactor, "strengthFactor",
          "This particle's tensile strength, cohesion and fracture energies over its material's [-], > 0: the scatter of "
          "strength of a natural soil (hmsph.materials.strength_field draws it; 1 for none). Strengths and energies "
          "scale together, so the critical jumps stay the material's.");
        v(&FracturingSphState::mirror, "mirror",
          "Id of the real SPH particle a virtual one mirrors across its wall (the real particle at its reflection in the "
          "wall plane), -1 for none. In the SPH sums the virtual particle then acts as that particle's image in a "
          "rigid, rough wall: it takes its stress (so the stress field extends evenly into the wall and the wall "
          "carries the traction the soil has there) and the image velocity 2 v - v_mirror, v its own prescribed "
          "velocity (so the velocity is v on the wall plane: no slip, no penetration). It integrates no strain of its "
          "own. Without a mirror it keeps its stress as set (zero by default: a traction-free wall) and its own "
          "velocity. hmsph.scene.add_sample sets it for the base; hmsph.scene.mirror_across() for any plane.");
        v(&FracturingSphState::mirrorReflection, "mirrorReflection",
          "Zero (the default): the wall of a virtual particle with a mirror is rigid and rough (see mirror). A "
          "reflection R (symmetric, orthogonal: I - 2 n n^T for a wall of normal n, the product of two for the corner "
          "of two walls): the wall is smooth, a plane of symmetry. The virtual particle then moves as v + R (v_mirror - "
          "v) and takes the stress R sigma_mirror R: the normal velocity is zero on the wall, the tangential one free, "
          "as on the symmetry plane of a wider sample. hmsph.scene.mirror_across(..., smooth=True) sets it.");
        v(&FracturingSphState::crackActive, "crackActive", "Whether the particle holds an embedded crack.");
        v(&FracturingSphState::crackNormal, "crackNormal", "Unit normal n of the crack (global frame).");
        v(&FracturingSphState::crackTangent1, "crackTangent1", "First in-plane unit vector s1 of the crack frame.");
        v(&FracturingSphState::crackTangent2, "crackTangent2", "Second in-plane unit vector s2 = n x s1.");
        v(&FracturingSphState::jump, "jump", "Displacement jump across the crack, (normal, shear1, shear2) [m].");
        v(&FracturingSphState::plasticJump, "plasticJump", "Plastic part of the jump, crack frame [m].");
        v(&FracturingSphState::accumulatedPlasticJump, "accumulatedPlasticJump", "Accumulated plastic jump u^p [m].");
        v(&FracturingSphState::damage, "damage", "Damage D of the crack [-], 0 intact to 1 fully open.");
        v(&FracturingSphState::fullFractures, "fullFractures", "Times the crack reached D = 1 (and was reset).");
        v(&FracturingSphState::maxDamage, "maxDamage", "Largest damage reached, 1 after a full fracture [-].");
        v(&FracturingSphState::crackInitiations, "crackInitiations", "Number of cracks opened in this particle.");
        v(&FracturingSphState::lastFractureNormal, "lastFractureNormal",
          "Crack normal of the last full fracture (0 if none).");
        v(&FracturingSphState::joinedSide, "joinedSide",
          "Side of its last full fracture the particle joined: +1 the side lastFractureNormal points to, -1 the other, 0 none.");
        v(&FracturingSphState::severed, "severed",
          "Ids of neighbours whose interaction was removed for good by a full fracture. An id taken out of the list "
          "(from Python, between steps) makes the pair again within two steps: InteractionLoop passes a cut "
          "candidate by once it has seen it cut, until SphStressEngine sees the shorter list.");
        v(&FracturingSphState::solverFailures, "solverFailures",
          "Steps in which the local traction-continuity solve failed.");
        v(&FracturingSphState::crackWork, "crackWork",
          "Work done by the traction on the current crack's jump, integral of t . du [J/m^2].");
        v(&FracturingSphState::fractureEnergy, "fractureEnergy",
          "Energy dissipated by the particle's fully fractured cracks so far, per unit crack area [J/m^2].");
        v(&FracturingSphState::dissipation, "dissipation",
          "Energy dissipated by all the particle's cracks, per unit crack area [J/m^2]: fractureEnergy + crackWork - "
          "the energy still stored in the crack. Times the crack area V/H it gives Joules.");
        v(&FracturingSphState::waterContent, "waterContent",
          "Gravimetric water content w, mass of water over mass of solids [-] (0.8 = 80 % GWC). SphMoistureEngine "
          "advances it; a virtual particle with a mirror takes its mirror's.");
        v(&FracturingSphState::dryingArea, "dryingArea",
          "Area of the sample's drying surface (the top of a mould, say) this particle evaporates through [m^2], "
          ">= 0; 0 for a sealed particle. hmsph.scene.add_sample sets spacing^2 on the top layer when asked to.");
        v(&FracturingSphState::crackFaceArea, "crackFaceArea",
          "Area of crack face this particle exposes [m^2], set by SphMoistureEngine from the pairs cut by full "
          "fractures: 2 V_i |sum_j V_j grad_i W_ij| over its cut neighbours j, which, summed over one side of a plane "
          "cut through a lattice, is the area of the cut.",
          hmsph::reg::ReadOnly);
        v(&FracturingSphState::wallPairs, "wallPairs",
          "Pairs this real particle had with the virtual particles of a rough wall (cut ones included), counted by "
          "SphWallShearEngine the first time it saw the particle; -1 not counted yet, 0 not next to a wall.");
        v(&FracturingSphState::wallSlip, "wallSlip",
          "Slip of the particle on the rough wall, in the wall's plane, since its first pair with the wall was cut "
          "(SphWallShearEngine) [m]. Its displacement from refPos less this slip is the slider's elastic stretch.");
        v(&FracturingSphState::wallForce, "wallForce",
          "Shear force of the rough wall on the particle at the last step, in the wall's plane (SphWallShearEngine) "
          "[N].",
          hmsph::reg::ReadOnly);
    }
    template <class C>
    static void pyExtras(C& cls) {
        cls.add_property("volume", &FracturingSphState::volume, "Current volume mass/rho [m^3].");
        cls.add_property("crackOpening", &FracturingSphState::crackOpening,
                         "Normal opening u_n of the crack, 0 without one [m].");
        cls.add_property("crackArea", &FracturingSphState::crackArea, "Crack area S = V/H of the particle [m^2].");
        cls.add_property("crackTraction", &FracturingSphState::crackTraction,
                         "Traction on the crack in its frame (normal, shear1, shear2) [Pa]; zero without a crack.");
    }

    void postLoad();
    bool isSevered(int otherId) const {
        return !severed.empty() && std::binary_search(severed.begin(), severed.end(), otherId);
    }
    // Copies to and from the physics core's particle state.
    hmsph::ParticleState particleState() const;
    void setParticleState(const hmsph::ParticleState& s);
    Real volume() const { return rho > 0 ? mass / rho : 0; }
    bool smoothMirror() const { return mirrorReflection.cwiseAbs().maxCoeff() > 0; }
    Real crackOpening() const { return crackActive ? jump[0] : 0; }
    // Traction sigma n of the current crack, in its frame (t_n, t_s1, t_s2) [Pa].
    Vector3r crackTraction() const;
    // Crack area S = V / H of the particle [m^2].
    Real crackArea() const { return effectiveSize > 0 ? volume() / effectiveSize : 0; }
};

// ---------------------------------------------------------------------------------
// Interaction: geometry, physics, their functors, the law. The Ig2 functor keeps the
// pair while it is within the kernel support (2h); the Law2 functor evaluates the
// kernel (its type is a material property, known from the SphPhys) and the force.
// ---------------------------------------------------------------------------------

// The SphGeoms and SphPhys this process made, as a count, and the addresses of those it
// destroyed, as a log. SphStressEngine and SphMoistureEngine keep their lists of pairs
// from step to step: while none was made, the log says which of the listed pairs are gone,
// and the rest are alive.
struct SphPairLog {
    static std::atomic<unsigned long>& made();
    static void destroyed(const void* object); // from the destructors
    // Appends the addresses destroyed from the since-th destruction of the process on to
    // `out` and sets `now` to the number of destructions so far. False (and `out` as it
    // was) if the log no longer holds them all: it keeps about the last million, and all
    // from the lowest pinned position on.
    static bool destroyedSince(unsigned long since, std::vector<const void*>& out, unsigned long& now);
    // The number of destructions so far, pinned: the log keeps every destruction from
    // there on, however many, until unpinDestructions(that number). For a reader that
    // must not lose them (SphStressEngine's held values, read only when written).
    static unsigned long pinDestructions();
    static void unpinDestructions(unsigned long position);
    // The pairs Ig2 gave an SphGeom, by their body ids, as a log of the same kind:
    // SphStressEngine adds them to its kept list instead of collecting it again.
    static void madeByIg2(int id1, int id2);
    static bool madeByIg2Since(unsigned long since, std::vector<std::pair<int, int>>& out, unsigned long& now);
    static unsigned long destructions(); // the number of destructions so far
};

// SphStressEngine keeps its pairs' geometry, force and hourglass stretch in its own arrays
// and writes them to the SphGeoms and SphPhys only when something reads those: Python (the
// attributes, dict()), a save, or another engine. It registers here after each step whose
// values it holds; write() has every registered engine write its values and forgets them.
// C++ code reading SphGeom or SphPhys values calls write() first. The mutex is held by
// SphStressEngine for its whole step and by write(), so that a read from Python while a run
// goes on waits for the step to end.
struct SphPairValues {
    static void write();
    static void hold(const void* engine, std::function<void()> writer); // replaces a former one
    static void release(const void* engine);                            // without writing
    static std::recursive_mutex& mutex();
    // Values set from Python (or loaded) into SphPhys: SphStressEngine takes the
    // hourglass stretches from them again when the count changed.
    static std::atomic<unsigned long>& pythonWrites();
};

class SphGeom : public IGeom {
public:
    Vector3r rij = Vector3r::Zero();            // x_1 - x_2 [m] (Ig2)
    Real distance = 0;                          // |x_1 - x_2| [m] (Ig2)
    Real kernelValue = 0;                       // W(r) [1/m^3] (Law2)
    Vector3r kernelGradient = Vector3r::Zero(); // grad_1 W_12 [1/m^4] (Law2)
    Real support = 0;                           // kernel support radius 2h of the pair [m] (Ig2)
    bool severed = false;                       // the pair was cut by a full fracture (Ig2)
    long engineIter = -1;                       // iteration whose geometry SphStressEngine wrote (not saved)
    bool erasePending = false;                  // SphStressEngine cut the pair: Law2 removes it next step
    long computedIter = -1;                     // iteration at which Ig2 last computed it (not saved, not in Python)

    SphGeom() {
        createIndex();
        ++SphPairLog::made();
    }
    ~SphGeom() override { SphPairLog::destroyed(this); }
    static void hmsphBeforeAccess() { SphPairValues::write(); } // Python and saves read current values
    // SphStressEngine computed the geometry at the iteration before `iter` (and computes it at
    // `iter`), as it says on the Interaction, where Ig2 and Law2 read it without loading the
    // SphGeom: Interaction::iterLastSeen (hidden from Python and not
    // saved), which the colliders that use it set to the iteration, >= 0, and YADE starts
    // at -1, so that the stamp -2 - (2 iter + erase) is none of theirs. `erase`: the engine
    // cut the pair at that iteration, and Law2 removes it (erasePending).
    static long engineStamp(long iter, bool erase) { return -2 - (2 * iter + (erase ? 1 : 0)); }
    static bool leftToEngine(const Interaction& I, long iter) {
        return I.iterLastSeen <= -2 && ((-2 - I.iterLastSeen) >> 1) == iter - 1;
    }
    static bool erasePendingOn(const Interaction& I) { return ((-2 - I.iterLastSeen) & 1) != 0; }
    HMSPH_CLASS(
        SphGeom, IGeom,
        "Geometry of an SPH pair (1, 2): pair vector, distance, kernel value and gradient, of the last step: set "
        "by Ig2 and Law2 when the pair is made, then computed by SphStressEngine from the positions of each step "
        "(engineIter) and written here when it is read, from Python, by a save or by another engine "
        "(SphStressEngine.deferPairValues).")
    HMSPH_INDEXABLE(SphGeom, IGeom)
    template <class V>
    static void attributes(V& v) {
        v(&SphGeom::rij, "rij", "Pair vector x_1 - x_2 [m].", hmsph::reg::ReadOnly);
        v(&SphGeom::distance, "distance", "Distance |x_1 - x_2| [m].", hmsph::reg::ReadOnly);
        v(&SphGeom::kernelValue, "kernelValue", "Kernel value W(r) [1/m^3].", hmsph::reg::ReadOnly);
        v(&SphGeom::kernelGradient, "kernelGradient", "Kernel gradient grad_1 W_12 [1/m^4].", hmsph::reg::ReadOnly);
        v(&SphGeom::support, "support", "Kernel support radius 2h of the pair [m].", hmsph::reg::ReadOnly);
        v(&SphGeom::severed, "severed", "The pair was cut for good by a full fracture.", hmsph::reg::ReadOnly);
        v(&SphGeom::engineIter, "engineIter",
          "Iteration from whose positions SphStressEngine last computed rij, distance, support, kernelValue and "
          "kernelGradient (-1: never since the pair was made or the scene loaded). At the next iteration "
          "Ig2_SphParticle_SphParticle_SphGeom and Law2_SphGeom_SphPhys_FracturingSph leave the pair to "
          "SphStressEngine, which computes them again; without it they compute them themselves.",
          hmsph::reg::ReadOnly | hmsph::reg::NoSave);
    }
};

class SphPhys : public IPhys {
public:
    Real smoothingLength = 0;          // pair h [m]
    int kernel = 0;                    // hmsph::KernelType of the pair (0 cubic spline, 1 Wendland C2)
    Real soundSpeed = 0;               // mean p-wave speed of the pair [m/s]
    Real kernelAtSpacing = 0;          // W(dx) [1/m^3]
    Real alpha = 0, beta = 0;          // artificial viscosity
    Real exponent = 0;                 // artificial stress exponent
    Vector3r force = Vector3r::Zero(); // last force on particle 1 [N]
    Real hourglassStiffness = 0;       // alpha_hg E of the pair [Pa]
    Real hourglass = 0;                // accumulated non-affine stretch of the pair [m]

    SphPhys() {
        createIndex();
        ++SphPairLog::made();
    }
    ~SphPhys() override { SphPairLog::destroyed(this); }
    static void hmsphBeforeAccess() { SphPairValues::write(); } // Python and saves read current values
    void postLoad() { ++SphPairValues::pythonWrites(); }        // set from Python or loaded
    HMSPH_CLASS(SphPhys, IPhys,
                "Constants of an SPH pair, the last pair force and the hourglass stretch. SphStressEngine holds the "
                "force and the stretch between steps and writes them here when they are read, from Python, by a save "
                "or by another engine (SphStressEngine.deferPairValues); a stretch set from Python is taken at the "
                "next step.")
    HMSPH_INDEXABLE(SphPhys, IPhys)
    template <class V>
    static void attributes(V& v) {
        v(&SphPhys::smoothingLength, "smoothingLength", "Pair smoothing length (mean of the two) [m].",
          hmsph::reg::ReadOnly);
        v(&SphPhys::kernel, "kernel", "Kernel of the pair: 0 cubic spline, 1 Wendland C2.", hmsph::reg::ReadOnly);
        v(&SphPhys::soundSpeed, "soundSpeed", "Mean p-wave speed of the pair [m/s].", hmsph::reg::ReadOnly);
        v(&SphPhys::kernelAtSpacing, "kernelAtSpacing", "W(dx), the artificial stress's reference [1/m^3].",
          hmsph::reg::ReadOnly);
        v(&SphPhys::alpha, "alpha", "Artificial viscosity alpha [-].", hmsph::reg::ReadOnly);
        v(&SphPhys::beta, "beta", "Artificial viscosity beta [-].", hmsph::reg::ReadOnly);
        v(&SphPhys::exponent, "exponent", "Artificial stress exponent n [-].", hmsph::reg::ReadOnly);
        v(&SphPhys::force, "force",
          "Force on particle 1 from particle 2 [N], of the last step (computed by SphStressEngine after its stress "
          "update).",
          hmsph::reg::ReadOnly);
        v(&SphPhys::hourglassStiffness, "hourglassStiffness",
          "Hourglass stiffness of the pair, the mean of the materials' hourglassControl x young [Pa].",
          hmsph::reg::ReadOnly);
        v(&SphPhys::hourglass, "hourglass",
          "Stretch of the pair not explained by its particles' velocity gradients, accumulated while both are real and "
          "intact [m]: e += ((v_2 - v_1) - (L_1 + L_2)/2 (x_2 - x_1)) . n dt, n the pair's unit vector. Zero for a "
          "smooth (up to quadratic) motion; its spring force k e n, k = hourglassStiffness V_1 V_2 W / r^2, resists the "
          "zero-energy modes of the particle discretisation.");
    }
    hmsph::Kernel makeKernel() const { return hmsph::Kernel(static_cast<hmsph::KernelType>(kernel), smoothingLength); }
    // The kernel of a pair (1, 2): material 1's kernel at the mean smoothing length. Ip2
    // stores it (kernel, smoothingLength); SphStressEngine uses it for its virtual pairs.
    static hmsph::Kernel pairKernel(const FracturingSphMat& m1, Real h1, Real h2) {
        return hmsph::Kernel(m1.kernelType(), 0.5 * (h1 + h2));
    }
};

class Ig2_SphParticle_SphParticle_SphGeom : public IGeomFunctor {
public:
    HMSPH_CLASS(
        Ig2_SphParticle_SphParticle_SphGeom, IGeomFunctor,
        "Creates and updates the SphGeom of two SphParticles within each other's kernel support (2h); pairs cut by a "
        "full fracture are never created again. Two virtual particles (FracturingSphState.isBoundary) are never made "
        "an interaction (unless forced): they do not move, and SphStressEngine finds and keeps their pairs itself. A "
        "pair whose geometry SphStressEngine set at the last iteration (SphGeom.engineIter) is left to it: "
        "SphStressEngine computes it from this iteration's positions and removes the pair if it left the support.")
    template <class V>
    static void attributes(V&) {}
    std::string get2DFunctorType1() const override { return "SphParticle"; }
    std::string get2DFunctorType2() const override { return "SphParticle"; }
    std::string checkOrder() const override { return "SphParticle SphParticle"; }
    bool go(const shared_ptr<Shape>& s1, const shared_ptr<Shape>& s2, const State& st1, const State& st2,
            const Vector3r& shift2, const bool& force, const shared_ptr<Interaction>& I) override;
    bool goReverse(const shared_ptr<Shape>& s1, const shared_ptr<Shape>& s2, const State& st1, const State& st2,
                   const Vector3r& shift2, const bool& force, const shared_ptr<Interaction>& I) override;
};

class Ip2_FracturingSphMat_FracturingSphMat_SphPhys : public IPhysFunctor {
public:
    HMSPH_CLASS(
        Ip2_FracturingSphMat_FracturingSphMat_SphPhys, IPhysFunctor,
        "Creates the SphPhys of a pair of FracturingSphMat particles: pair smoothing length, sound speed, W(dx) and "
        "the artificial viscosity and stress constants.")
    template <class V>
    static void attributes(V&) {}
    std::string get2DFunctorType1() const override { return "FracturingSphMat"; }
    std::string get2DFunctorType2() const override { return "FracturingSphMat"; }
    void go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& I) override;
};

class Law2_SphGeom_SphPhys_FracturingSph : public LawFunctor {
public:
    HMSPH_CLASS(
        Law2_SphGeom_SphPhys_FracturingSph, LawFunctor,
        "SPH pair law: the kernel value and gradient of the pair at the current positions (SphGeom). The pair force "
        "(stress terms in the corrected form, Monaghan artificial viscosity, artificial stress; pairForce) needs the "
        "stresses of this step, so SphStressEngine computes it after its stress update, stores it in SphPhys.force "
        "and applies F to particle 1 and -F to particle 2. Removes the pair when it leaves the kernel support or was "
        "cut by a fracture. A pair whose geometry SphStressEngine set at the last iteration (SphGeom.engineIter) is "
        "left to it: only a pair it cut is removed here.")
    template <class V>
    static void attributes(V&) {}
    std::string get2DFunctorType1() const override { return "SphGeom"; }
    std::string get2DFunctorType2() const override { return "SphPhys"; }
    bool go(shared_ptr<IGeom>& geom, shared_ptr<IPhys>& phys, Interaction* I) override;
    // The SPH pair force on particle 1 [N], the one definition of it: stress terms in the
    // corrected form, Monaghan viscosity and
    // artificial stress, from the pair's current kernel gradient and the states' current
    // stresses. Zero for two virtual particles, or a state without density.
    // g12, g21: the corrected gradient weights of the pair in the two particles' velocity
    // gradients (SphStressEngine: B1 grad_1 W_12 and B2 grad_2 W_21 with the Bonet-Lok
    // correction, or the second-order weights where a support is cut).
    // v12: the relative velocity v1 - v2 the artificial viscosity and the hourglass spring see
    // (that of the states, or of a virtual particle's image, see FracturingSphState.mirror).
    // The hourglass spring's stretch (SphPhys.hourglass) advances by dt with the pair's
    // non-affine stretch rate, from the states' velocity gradients (of this step).
    // A side is a FracturingSphState or anything with the same members read here (rho,
    // mass, volume(), stress, artificialStress, velGrad, maxDamage, isBoundary): SphStressEngine
    // passes a contiguous copy of them. The geometry g is an SphGeom or anything with its
    // members rij, distance, kernelValue and kernelGradient: SphStressEngine passes its own
    // copy of the pair's, which it also writes to the SphGeom. The pair's constants ph are
    // an SphPhys or anything with its members read here (smoothingLength, soundSpeed,
    // kernelAtSpacing, alpha, beta, exponent, hourglassStiffness) and its hourglass, which
    // this advances while the pair is intact (intactPair) and sets to zero when not:
    // SphStressEngine passes its own copy of the constants, and hands the hourglass to and
    // from the SphPhys.
    template <class Geometry, class Side, class Phys>
    static Vector3r pairForce(const Geometry& g, Phys& ph, const Side& s1, const Side& s2, const Vector3r& v12,
                              const Vector3r& g12, const Vector3r& g21, Real dt);
    // Both particles real and never damaged: the pair's hourglass control acts.
    template <class Side>
    static bool intactPair(const Side& s1, const Side& s2) {
        return !s1.isBoundary && !s2.isBoundary && s1.maxDamage == 0 && s2.maxDamage == 0;
    }
};

template <class Geometry, class Side, class Phys>
Vector3r Law2_SphGeom_SphPhys_FracturingSph::pairForce(const Geometry& g, Phys& ph, const Side& s1, const Side& s2,
                                                       const Vector3r& v12, const Vector3r& g12, const Vector3r& g21,
                                                       Real dt) {
    if (!(s1.rho > 0) || !(s2.rho > 0)) return Vector3r::Zero(); // SphStressEngine reports such bodies
    if (s1.isBoundary && s2.isBoundary) return Vector3r::Zero(); // both fixed: the force would act on nothing
    const Real fn = ph.exponent > 0 && ph.kernelAtSpacing > 0
                        ? hmsph::artificial_stress_factor(g.kernelValue, ph.kernelAtSpacing, ph.exponent)
                        : 0.0;
    const Real viscosity = hmsph::monaghan_viscosity(g.rij, v12, ph.smoothingLength, ph.soundSpeed, ph.soundSpeed,
                                                     s1.rho, s2.rho, ph.alpha, ph.beta);
    // The stress part in the corrected form, consistent with the corrected velocity gradients
    // of SphStressEngine (the weights of this step).
    const Vector3r f =
        hmsph::corrected_pair_force(s1.mass, s2.mass, s1.volume(), s2.volume(), s1.stress, s2.stress, g12, g21,
                                    s1.artificialStress, s2.artificialStress, fn, viscosity, g.kernelGradient);
    if (!(ph.hourglassStiffness > 0) || !intactPair(s1, s2) || !(g.distance > 0)) {
        ph.hourglass = 0;
        return f;
    }
    // x_2 - x_1 = -rij; the pair's stretch rate less what the mean velocity gradient explains
    const Vector3r n = -g.rij / g.distance;
    const Vector3r nonAffine = -v12 - 0.5 * (s1.velGrad + s2.velGrad) * (-g.rij);
    ph.hourglass += nonAffine.dot(n) * dt;
    const Real k = ph.hourglassStiffness * s1.volume() * s2.volume() * g.kernelValue / (g.distance * g.distance);
    return f + k * ph.hourglass * n; // a stretched pair pulls particle 1 towards 2
}

} // namespace yade
