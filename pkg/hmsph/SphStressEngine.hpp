// SphStressEngine: every step, each SPH particle's velocity gradient from its pairs,
// then its density, stress and embedded crack through the physics core.
#pragma once
#include "FracturingSph.hpp"
#include <hmsph/yade/Engine.hpp>

#include <algorithm>
#include <map>
#include <memory>

namespace yade {

class SphStressEngine : public GlobalEngine {
public:
    std::string colorBy = "damage";  // how the 3D view colours particles
    Real colorMin = 0, colorMax = 0; // range of the coloured field; equal: the range of this step
    Real maxSpeed = 0;               // stop above this particle speed [m/s]; 0: 10 x the largest p-wave speed
    bool keepPairs = true;           // keep the pair list from step to step (False: collect it every step)
    bool geometryInEngine = true;    // compute the pairs' geometry here (False: leave it to Ig2 and Law2)
    bool deferPairValues = true;     // write SphGeom and SphPhys values when they are read (False: every step)
    std::string wallCuts = "across"; // which full fractures cut pairs with a wall's virtual particles
    long nPairCollections = 0;       // steps that collected the pair list from the interactions
    long nPairsAdded = 0;            // pairs made by Ig2 that were added to the kept list
    // statistics of the last step (read-only)
    long nParticles = 0, nCracked = 0, nActiveCracks = 0, nFullyFractured = 0;
    long nInitiations = 0, nFullFractures = 0, nSevered = 0, nSolverFailures = 0; // cumulative
    Real maxDamage = 0;

    HMSPH_CLASS(
        SphStressEngine, GlobalEngine,
        "Advances every SPH particle (SphParticle + FracturingSphMat + FracturingSphState) by one step: the geometry "
        "of its SphGeom pairs at this step's positions (geometryInEngine), velocity gradient from them (Bonet-Lok "
        "corrected if the material says so), density (continuity), "
        "Jaumann stress update with the embedded crack (initiation, growth, full fracture, which cuts the pairs "
        "across the crack for good), shrinkage eigenstrain, artificial stress; virtual particles take the stress of "
        "the real particle they mirror (FracturingSphState.mirror). Then the pair forces from these stresses "
        "(Law2_SphGeom_SphPhys_FracturingSph.pairForce), stored in SphPhys.force and applied through "
        "Scene::forces: each particle's are summed in the order of its neighbours' ids and added once, so that the "
        "result does not depend on the number of threads. The forces thus use the stress of the current positions "
        "(as a leapfrog scheme must: a stress one step old makes the undamped solid unstable). Runs in parallel "
        "(OpenMP) without data races. Put it after InteractionLoop and before NewtonIntegrator. Stops the run with a "
        "message naming the body and iteration if a stress, velocity or position stops being finite or a speed "
        "exceeds maxSpeed.")
    template <class V>
    static void attributes(V& v) {
        v(&SphStressEngine::colorBy, "colorBy",
          "Colour of the particles in the 3D view: 'damage' (blue intact to red, black fully fractured); a field, "
          "blue at colorMin to red at colorMax: 'maxPrincipalStress' [Pa], 'meanStress' [Pa], 'crackOpening' [m], "
          "'shrinkage' [-]; 'none' (colours left as they are). Virtual particles are grey.");
        v(&SphStressEngine::colorMin, "colorMin",
          "Value of the coloured field shown blue. When colorMin == colorMax (the default, 0 and 0) the range is that "
          "of the real particles at each step.");
        v(&SphStressEngine::colorMax, "colorMax", "Value of the coloured field shown red (see colorMin).");
        v(&SphStressEngine::maxSpeed, "maxSpeed",
          "Speed above which the run is stopped as unstable [m/s]; 0: 10 x the largest p-wave speed of the materials.");
        v(&SphStressEngine::keepPairs, "keepPairs",
          "Keep the list of pairs from step to step, dropping from it the pairs that full fractures cut and those "
          "that leave the support and adding the pairs that Ig2 made (nPairsAdded), instead of collecting it from "
          "the interactions every step (False). It is collected again where that cannot be done: the particles "
          "changed, an SphGeom or SphPhys was made or destroyed other than by those events, or a row has no room "
          "for the pairs made. The results are the same bit for bit; False is slower where pairs are cut or made, "
          "and is there to check that.");
        v(&SphStressEngine::geometryInEngine, "geometryInEngine",
          "Compute each pair's geometry (pair vector, distance, kernel value and gradient) here, from this step's "
          "positions and in the pair list's contiguous arrays, write it to its SphGeom, and remove the pairs that left "
          "the support; Ig2 and Law2 then skip the pairs at the next step (SphGeom.engineIter). False: Ig2 and Law2 "
          "compute it at every step, as for a pair just made, and the SphGeoms hold their values. The results are the "
          "same bit for bit; False is slower, and is there to check that.");
        v(&SphStressEngine::deferPairValues, "deferPairValues",
          "Hold each pair's geometry (SphGeom: rij, distance, support, kernelValue, kernelGradient, engineIter), force "
          "and hourglass stretch (SphPhys.force, SphPhys.hourglass) in the pair list between steps, and write them to "
          "the SphGeoms and SphPhys when they are read: an attribute read or set from Python, dict(), O.save, another "
          "engine that reads them (SphMoistureEngine), or this engine's removal. What is read is thus the value of "
          "the last step, as if it were written at every step. False: written at every step. The results are the "
          "same bit for bit; False is slower, and is there to check that.");
        v(&SphStressEngine::wallCuts, "wallCuts",
          "Which full fractures cut the pairs of a real particle with the virtual particles of a wall (the base). "
          "'across' (the default): as with real particles, those strictly beyond the crack plane, so that a crack "
          "across the wall (a vertical crack next to the base) cuts the particle from the part of the wall beyond "
          "it. 'parting': the wall is one rigid body, cut from the particle only by a crack with every virtual "
          "neighbour beyond its plane (the soil parts from the wall); a crack with wall on both sides cuts none of "
          "its pairs with the wall. 'never': a fully bonded wall, no such pair is ever cut. Pairs between real "
          "particles are cut alike in all three; so are those of a real and a virtual particle that cross the crack "
          "plane near the particle (crackCutRadius), under the same rule.");
        using hmsph::reg::NoSave;
        using hmsph::reg::ReadOnly;
        v(&SphStressEngine::nPairCollections, "nPairCollections",
          "Steps at which the pair list was collected from the interactions, since the engine was made or loaded "
          "(at the others it was kept).",
          ReadOnly | NoSave);
        v(&SphStressEngine::nPairsAdded, "nPairsAdded",
          "Pairs that Ig2_SphParticle_SphParticle_SphGeom made and that were added to the kept pair list (and to its "
          "rows, in neighbour order) without collecting the list again, since the engine was made or loaded.",
          ReadOnly | NoSave);
        v(&SphStressEngine::nParticles, "nParticles", "SPH particles (real and virtual) at the last step.",
          ReadOnly | NoSave);
        v(&SphStressEngine::nCracked, "nCracked",
          "Real particles that hold or held a crack (maxDamage > 0) at the last step.", ReadOnly | NoSave);
        v(&SphStressEngine::nActiveCracks, "nActiveCracks", "Particles holding an active crack at the last step.",
          ReadOnly | NoSave);
        v(&SphStressEngine::nFullyFractured, "nFullyFractured", "Particles fully fractured at least once.",
          ReadOnly | NoSave);
        v(&SphStressEngine::nInitiations, "nInitiations", "Cracks opened so far.", ReadOnly);
        v(&SphStressEngine::nFullFractures, "nFullFractures", "Full fractures so far.", ReadOnly);
        v(&SphStressEngine::nSevered, "nSevered", "Pairs cut for good so far.", ReadOnly);
        v(&SphStressEngine::nSolverFailures, "nSolverFailures", "Particle updates whose local solve failed so far.",
          ReadOnly);
        v(&SphStressEngine::maxDamage, "maxDamage", "Largest damage of any particle at the last step [-].",
          ReadOnly | NoSave);
    }
    void postLoad();
    void action() override;
    ~SphStressEngine() override;

private:
    struct Particle {
        Body* body;
        SphParticle* shape;
        FracturingSphState* state;
        const FracturingSphMat* material;
    };
    std::vector<Particle> particles_;     // the SPH particles of this step (collected anew every step)
    std::vector<Particle> lastParticles_; // those of the last step
    bool particlesChanged_ = true;        // particles_ differs from lastParticles_
    // This step's pairs within the kernel support, as compressed rows: the neighbours
    // of particle k are neighbours_[rowStart_[k] .. rowEnd_[k]), in neighbour order. A row
    // is collected with room for kRowRoom more entries after it, for pairs made later, and
    // ends further before the next one starts once pairs were dropped from the kept list.
    struct Neighbour {
        int k;             // index of the neighbour in particles_
        int pairEntry;     // 2 x its pair's index + (0 in k1's row, 1 in k2's), as the rows were built
        Vector3r gradient; // grad_i W_ij, as seen from the row's particle
        bool operator<(const Neighbour& o) const { return k < o.k; }
    };
    // A pair: its constants, copied when the list is collected, and its geometry at this
    // step's positions, computed here (pairGeometry) and written to its SphGeom for the user.
    struct Pair {
        int k1, k2; // k1 < 0: a pair dropped from the kept list (cut), no longer in the rows
        Vector3r gradient;
        SphPhys* phys = nullptr;            // null for two virtual particles (no interaction)
        SphGeom* geom = nullptr;            // null for two virtual particles
        Interaction* interaction = nullptr; // null for two virtual particles
        Real smoothingLength = 0;           // the pair kernel's h (SphPhys)
        Real distance = 0;                  // |x_1 - x_2|
        Real kernelValue = 0;               // W(distance)
        int kernelType = 0;                 // hmsph::KernelType (SphPhys)
        bool cutNow = false;                // cut by a full fracture of this step (markCutPairs): no force
        // What pairForce reads of the pair's SphPhys, copied when the list is collected, so
        // that the pair loop loads nothing from the scattered SphPhys but the hourglass
        // stretch of an intact pair (as Python may have set it): it only stores the force and
        // the stretch, and a store does not wait for the cache line as a load does.
        Real soundSpeed = 0, kernelAtSpacing = 0, alpha = 0, beta = 0, exponent = 0;
        Real hourglassStiffness = 0, hourglass = 0;
    };
    static Pair makePair(int k1, int k2, Interaction& I, SphPhys& ph, SphGeom& g);
    // What pairForce reads of a pair's geometry (an SphGeom's members of the same names).
    struct PairGeometry {
        Vector3r rij;
        Real distance, kernelValue;
        Vector3r kernelGradient;
    };
    // The pair's geometry at this step's positions, as Ig2 and Law2 compute it (the same
    // bits): false, and nothing set but the distance, if it is out of the support.
    // `kernel` is the caller's last kernel, made again only when the pair's h or type differ
    // (the same constants, so the same bits, without a division per pair).
    bool pairGeometry(Pair& p, hmsph::Kernel& kernel) const;
    void writeGeometry(const Pair& p) const; // to its SphGeom (not deferPairValues), stamped with this iteration
    void setGeometry(SphGeom& g, const Pair& p, long iter) const;
    // The values held for the SphGeoms and SphPhys (deferPairValues): each listed pair's
    // hourglass stretch, newer than its SphPhys's since the list was collected or the
    // values written (valuesHeld_), and the geometry and force of iteration heldIter_,
    // from the arrays of that step (geometryHeld_, until the next step starts). Written
    // to the pairs' objects that were not destroyed since heldDestructions_ (SphPairLog),
    // a position pinned in the log while the values are held.
    bool valuesHeld_ = false, geometryHeld_ = false;
    long heldIter_ = -1;
    unsigned long heldDestructions_ = 0;
    unsigned long pythonWrites_ = 0; // SphPairValues::pythonWrites() when the stretches were last taken
    void writePairValues();
    void takeHourglass(); // each listed pair's stretch from its SphPhys
    Vector3r pairVector(const Pair& p) const {
        return kinematics_[p.k1].pos - (kinematics_[p.k2].pos + Vector3r::Zero()); // as Ig2 (shift2 = 0)
    }
    // Interactions whose pair left the support at this step, or was cut from Python: reset
    // here, as Law2 did in this step's InteractionLoop when Ig2 computed the geometry.
    std::vector<std::pair<int, int>> leaving_; // their body ids
    void eraseLeaving();
    bool mustCollect_ = true; // the pair log holds destructions that are not the engine's own
    // Each particle's smoothing length and length of its severed list at the start of
    // this step, and the severed lists' lengths left by the last step (counted up by
    // fractureParticles): a list changed in between (from Python) makes the pair list be
    // collected again, and a shortened one its particle's cut candidates be looked at again.
    std::vector<Real> smoothing_, lastSmoothing_;
    std::vector<long> severedCount_, severedLeft_;
    bool severedChanged_ = true;
    std::vector<int> particleOf_; // body id -> index in particles_, -1 if not an SPH particle
    std::vector<long> rowStart_, rowEnd_;
    std::vector<Neighbour> neighbours_;
    // This step's pair forces in the rows' order: entry e of particle k's row holds the
    // force of that pair on k (written through the pair's slots, then summed along the row
    // in sequence). The entries of pairs of two virtual particles are not written.
    std::vector<Vector3r> pairForces_;
    std::vector<Vector3r> particleForces_; // each particle's sum of them (particles_ order)
    // This step's pairs: one list per chunk of the interactions, then the pairs of two
    // virtual particles (chunk virtualChunk_), then those added since the list was collected.
    std::vector<std::vector<Pair>> chunks_;
    int virtualChunk_ = -1;
    std::vector<long> chunkOffset_; // pair q of chunk t is pair chunkOffset_[t] + q of the list
    // The pairs (k1, k2) of the last step, in the interaction list's order, and where their
    // two entries went in the sorted rows: while the list does not change (most steps), the
    // rows are filled through these slots, without sorting.
    std::vector<std::pair<int, int>> lastKeys_;
    std::vector<long> slots_;
    std::vector<long> entryPair_; // the inverse of slots_: row entry -> 2 x pair + (0 in k1's row, 1 in k2's)
    // Position, velocity and volume of every particle, copied once per step into one
    // contiguous array: the neighbour sums then read one cache line per neighbour.
    struct Kinematics {
        Vector3r pos, vel;
        Real volume;
        bool damaged;  // maxDamage > 0 at the start of the step
        bool boundary; // a virtual particle
    };
    std::vector<Kinematics> kinematics_;
    // What the pair forces read of each particle, copied once after the stress update into
    // one contiguous array (the pairForce members of a FracturingSphState, and B).
    struct ForceSide {
        Matrix3r stress, artificialStress, velGrad, correction;
        Real mass, rho, maxDamage;
        Real volumeNow; // mass / rho, divided once per particle, not in each of its pairs
        bool isBoundary;
        Real volume() const { return volumeNow; } // as FracturingSphState::volume()
    };
    std::vector<ForceSide> sides_; // this step's, written as updateParticles finishes each particle
    static ForceSide forceSide(const FracturingSphState& s) {
        return {s.stress, s.artificialStress, s.velGrad,  s.correction, s.mass,
                s.rho,    s.maxDamage,        s.volume(), s.isBoundary};
    }
    void collectPairs(int threads); // at most `threads` OpenMP threads
    // Pairs of two virtual particles are no YADE interactions (Ig2 does not make them):
    // virtual particles do not move, so their pairs within the support are found here and
    // kept while the virtual particles stay where they were (checked every step). They
    // enter the rows (kernel correction, velocity gradient) as interactions would, with the
    // same gradient, and carry no force (both ends fixed). phys and geom are null.
    struct VirtualParticle {
        const Body* body;
        Vector3r pos;
        Real smoothingLength;
    };
    // The pair list of the last step is kept (only the kernel gradients are read again)
    // while the particles stay the same, every SphGeom and SphPhys made since is one of a
    // pair Ig2 made (SphPairLog), and the virtual pairs that are not cut stay the same.
    // Pairs cut by a full fracture are then dropped from it (dropCutPairs) when every SphGeom
    // and SphPhys destroyed since is one of theirs, and the pairs made are added to it
    // (addPairs) where their rows have room; otherwise it is collected again from the
    // interactions.
    static constexpr long kRowRoom = 2;
    unsigned long pairsMade_ = 0;               // SphPairLog::made() when the list was last checked
    unsigned long madeLogged_ = 0;              // SphPairLog's pairs made by Ig2 when last checked
    unsigned long destructions_ = 0;            // SphPairLog's destructions when it was last checked
    long virtualLive_ = 0;                      // the virtual pairs in the list (not dropped)
    bool rowsCompact_ = false;                  // no pair dropped or added since the rows were sorted
    std::vector<std::pair<int, int>> cutPairs_; // (k1, k2) cut by the full fractures since
    long uncutVirtual_ = -1;                    // the virtual pairs not cut (-1: not counted yet)
    long virtualSevered_ = 0;                   // the virtual particles' cut pairs when they were counted
    bool uncut(const Pair& p) const {           // neither particle's severed list holds the other
        return !particles_[p.k1].state->isSevered(particles_[p.k2].body->id) &&
               !particles_[p.k2].state->isSevered(particles_[p.k1].body->id);
    }
    void refreshPairs(int threads);
    void fillRows(int threads);
    // Calls f(t, i, pair, slots) for every pair of the list that is not dropped: t its
    // chunk, i its index in the list, slots those of its entries in the rows of k1 and k2.
    // The chunks run in parallel. withVirtual false: not the chunk of the pairs of two
    // virtual particles.
    template <class F>
    void forEachPair(int threads, F&& f, bool withVirtual = true) {
        const int lists = chunks_.size();
#pragma omp parallel for schedule(static, 1) num_threads(chunkThreads(threads))
        for (int t = 0; t < lists; ++t) {
            if (!withVirtual && t == virtualChunk_) continue;
            const long* slot = slots_.data() + 2 * chunkOffset_[t];
            for (size_t q = 0; q < chunks_[t].size(); ++q) {
                Pair& p = chunks_[t][q];
                if (p.k1 >= 0) f(t, chunkOffset_[t] + long(q), p, slot + 2 * q);
            }
        }
    }
    void fillEntries(const Pair& p, const long* slots) {
        neighbours_[slots[0]].k = p.k2;
        neighbours_[slots[0]].gradient = p.gradient;
        neighbours_[slots[1]].k = p.k1;
        neighbours_[slots[1]].gradient = -p.gradient;
    }
    void markCutPairs();
    bool dropCutPairs(std::vector<const void*>& destroyed);
    bool addPairs(std::vector<std::pair<int, int>>& added);
    void dropEntry(long entry, int row);
    void insertEntry(int row, const Neighbour& entry); // in neighbour order; the row must have room
    long listedPair(int row, int k) const;             // index in the list of the pair of particles row and k, or -1
    Pair& pairAt(long i);                              // pair i of the list
    // Threads of the loops over the chunks of the pair list: one per chunk of the
    // interactions (the lists of the virtual pairs and of the pairs added go to some of them).
    int chunkThreads(int threads) const {
        return std::max(1, std::min(threads, virtualChunk_));
    }
    std::vector<VirtualParticle> virtualParticles_; // the virtual particles the list was found for
    std::vector<Pair> virtualPairs_;                // all their pairs, cut ones included
    bool virtualParticlesMoved() const;
    void findVirtualPairs();
    std::map<const FracturingSphMat*, std::shared_ptr<const hmsph::FracturingModel>> models_;
    // Materials with waterDependence: a model per water-content step in use, and each
    // particle's model (particles_ order).
    std::map<std::pair<const FracturingSphMat*, long>, std::shared_ptr<const hmsph::FracturingModel>> wetModels_;
    std::vector<const hmsph::FracturingModel*> modelOf_;

    // Particles whose kernel support is cut use the second-order correction, R = rows_[k]
    // (valid where quadratic_[k]); a cut support is h |sum_j V_j grad W_ij| > kCutSupport.
    static constexpr Real kCutSupport = 0.02;
    std::vector<char> quadratic_;
    std::vector<hmsph::Matrix39> rows_;
    // The corrected gradient weight of a neighbour at offset d (= x_j - x_k) in particle k's
    // velocity gradient, g = grad_k W_kj: second order where k's support is cut, Bonet-Lok
    // (or none) elsewhere.
    Vector3r gradientWeight(long k, const Vector3r& g, const Vector3r& d) const {
        return quadratic_[k] ? Vector3r(hmsph::quadratic_gradient(rows_[k], g, d)) : Vector3r(sides_[k].correction * g);
    }
    std::vector<char> fractured_;           // particles that fractured fully in this step
    std::vector<Vector3r> fractureNormals_; // and the normals of their cracks

    // The steps of action(), in order.
    void collectParticles();
    void buildModels();
    void copyKinematics(int threads);
    void rearmUncutCandidates();
    void velocityGradients(int threads);
    struct StepCounts {
        long cracked = 0, active = 0, fully = 0, initiations = 0, fractures = 0, severed = 0, failures = 0;
        Real maxDamage = 0;
    };
    StepCounts updateParticles(int threads);
    void updateBoundaryParticle(const Particle& p) const;
    void updateArtificialStress(const Particle& p) const;
    hmsph::UpdateResult updateRealParticle(const Particle& p, const hmsph::FracturingModel& model,
                                           const Matrix3r& rateDt, const Matrix3r& spinDt) const;
    long fractureParticles();
    long fractureParticle(long k);
    long cutPairsAcrossPlane(long k, const Vector3r& normal, bool cutWall);
    void pairForces(int threads);
    void colourByField(int threads);
    void checkStability(int threads) const;
};

} // namespace yade
