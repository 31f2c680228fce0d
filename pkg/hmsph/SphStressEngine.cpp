#include "SphStressEngine.hpp"

#include <hmsph/yade/Scene.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <omp.h>
#include <sstream>
#include <type_traits>

namespace yade {

void SphStressEngine::postLoad() {
    static const char* const fields[] = {"damage",     "none",         "maxPrincipalStress",
                                         "meanStress", "crackOpening", "shrinkage"};
    if (std::find(std::begin(fields), std::end(fields), colorBy) == std::end(fields))
        throw std::invalid_argument(
            "SphStressEngine.colorBy must be 'damage', 'maxPrincipalStress', 'meanStress', "
            "'crackOpening', 'shrinkage' or 'none', got '" +
            colorBy + "'");
    if (!std::isfinite(colorMin) || !std::isfinite(colorMax) || colorMin > colorMax)
        throw std::invalid_argument(
            "SphStressEngine.colorMin and colorMax must be finite with colorMin <= colorMax, got " +
            std::to_string(colorMin) + " and " + std::to_string(colorMax));
    if (wallCuts != "across" && wallCuts != "parting" && wallCuts != "never")
        throw std::invalid_argument("SphStressEngine.wallCuts must be 'across', 'parting' or 'never', got '" +
                                    wallCuts + "'");
    if (!(std::isfinite(maxSpeed) && maxSpeed >= 0))
        throw std::invalid_argument("SphStressEngine.maxSpeed must be >= 0 and finite, got " +
                                    std::to_string(maxSpeed));
}

void SphStressEngine::collectParticles() {
    static const int shapeIndex = SphParticle().getClassIndex();
    static const int stateIndex = FracturingSphState().getClassIndex();
    static const int materialIndex = FracturingSphMat().getClassIndex();
    std::swap(particles_, lastParticles_);
    particles_.clear();
    particleOf_.assign(scene->bodies->body.size(), -1);
    for (const shared_ptr<Body>& b : scene->bodies->body) {
        if (!b || !b->shape || b->shape->getClassIndex() != shapeIndex) continue;
        if (!b->material || b->material->getClassIndex() != materialIndex)
            throw std::runtime_error("SphStressEngine: body #" + std::to_string(b->id) +
                                     " is an SphParticle but its material is " +
                                     (b->material ? b->material->getClassName() : std::string("missing")) +
                                     "; SPH particles need a FracturingSphMat");
        if (!b->state || b->state->getClassIndex() != stateIndex)
            throw std::runtime_error(
                "SphStressEngine: body #" + std::to_string(b->id) + " is an SphParticle but its state is " +
                (b->state ? b->state->getClassName() : std::string("missing")) +
                "; it needs a FracturingSphState (create bodies with hmsph.particle() or material.newAssocState())");
        particleOf_[b->id] = particles_.size();
        particles_.push_back({b.get(), static_cast<SphParticle*>(b->shape.get()),
                              static_cast<FracturingSphState*>(b->state.get()),
                              static_cast<const FracturingSphMat*>(b->material.get())});
    }
    std::swap(smoothing_, lastSmoothing_);
    smoothing_.resize(particles_.size());
    for (size_t k = 0; k < particles_.size(); ++k) smoothing_[k] = particles_[k].shape->smoothingLength;
    particlesChanged_ = particles_.size() != lastParticles_.size() || smoothing_ != lastSmoothing_;
    for (size_t k = 0; !particlesChanged_ && k < particles_.size(); ++k) {
        const Particle &a = particles_[k], &b = lastParticles_[k];
        particlesChanged_ = a.body != b.body || a.shape != b.shape || a.state != b.state || a.material != b.material;
    }
    // A virtual particle mirrors a real SPH particle or none.
    for (const Particle& p : particles_) {
        const long m = p.state->mirror;
        if (!p.state->isBoundary || m < 0) continue;
        const int k = m < long(particleOf_.size()) ? particleOf_[m] : -1;
        if (k < 0 || particles_[k].state->isBoundary)
            throw std::runtime_error("SphStressEngine: virtual particle #" + std::to_string(p.body->id) +
                                     " mirrors body #" + std::to_string(m) +
                                     ", which is not a real SPH particle (FracturingSphState.mirror)");
    }
}

void SphStressEngine::collectPairs(int threads) {
    static const int geomIndex = SphGeom().getClassIndex();
    const auto& intrs = scene->interactions->linIntrs;
    const long n = particles_.size();
    // The pairs of two virtual particles, less those cut by a fracture: counted again when
    // a virtual particle moved or the virtual particles' lists of cut pairs changed.
    const bool moved = virtualParticlesMoved();
    if (moved) findVirtualPairs();
    long virtualSevered = 0;
    for (long k = 0; k < n; ++k) virtualSevered += kinematics_[k].boundary ? severedCount_[k] : 0;
    if (moved || virtualSevered != virtualSevered_ || uncutVirtual_ < 0) {
        uncutVirtual_ =
            std::count_if(virtualPairs_.begin(), virtualPairs_.end(), [&](const Pair& p) { return uncut(p); });
        virtualSevered_ = virtualSevered;
    }
    // The kept list, less the pairs cut since, if the pairs destroyed are those (most steps:
    // none was), and with the pairs made since, if Ig2 made them all (an SphGeom and an
    // SphPhys each) and their rows have room.
    const unsigned long made = SphPairLog::made().load();
    std::vector<const void*> destroyed;
    const bool logged = SphPairLog::destroyedSince(destructions_, destroyed, destructions_);
    std::vector<std::pair<int, int>> added;
    const bool madeLogged = SphPairLog::madeByIg2Since(madeLogged_, added, madeLogged_);
    bool keep = keepPairs && !particlesChanged_ && !moved && !severedChanged_ && !mustCollect_ && !chunks_.empty() &&
                logged && madeLogged && made - pairsMade_ == 2 * added.size() && dropCutPairs(destroyed);
    if (keep && !added.empty()) keep = addPairs(added);
    cutPairs_.clear();
    leaving_.clear();
    mustCollect_ = false;
    pairsMade_ = made;
    if (keep) {
        refreshPairs(threads);
        eraseLeaving();
        return;
    }
    writePairValues(); // the hourglass stretches held, which the collection takes from the SphPhys
    virtualLive_ = uncutVirtual_;
    ++nPairCollections;
    // One pass over the interactions (scattered in memory) copies what the rows need into
    // contiguous lists, one per contiguous chunk of the interaction list and thread; taken
    // in chunk order they are the pairs in the list's order, whatever the number of threads.
    // The geometry of each pair at this step's positions is computed here (Ig2 and Law2
    // left it to this engine where it set it at the last step); pairs out of the support or
    // cut go to leaving_ if InteractionLoop did not remove them.
    const long nIntrs = intrs.size();
    const int chunks = std::max(1, std::min<int>(threads, int(nIntrs / 10000) + 1));
    // The chunks' lists and, last, the virtual pairs' list, refilled below: kept with their
    // capacity (the virtual pairs are some 40 % of a bar's; allocated anew at every
    // collection, their list cost most of its time in page faults).
    if (int(chunks_.size()) != chunks + 1 || virtualChunk_ != chunks) {
        std::vector<Pair> virtualList;
        if (virtualChunk_ >= 0 && virtualChunk_ < int(chunks_.size())) virtualList.swap(chunks_[virtualChunk_]);
        chunks_.resize(chunks + 1); // without the pairs added to the last list
        chunks_[chunks].swap(virtualList);
        virtualChunk_ = chunks;
    }
    std::vector<long> wrongGeom(chunks, -1);
    std::vector<std::vector<std::pair<int, int>>> leaving(chunks);
#pragma omp parallel for schedule(static, 1) num_threads(chunks)
    for (int t = 0; t < chunks; ++t) {
        const long first = nIntrs * t / chunks, last = nIntrs * (t + 1) / chunks;
        auto& out = chunks_[t];
        out.clear();
        hmsph::Kernel kernel(hmsph::KernelType::CubicSpline, 1);
        for (long i = first; i < last; ++i) {
            Interaction& I = *intrs[i];
            if (!I.isReal()) continue;
            IGeom& geom = *I.geom;
            if (geom.getClassIndex() != geomIndex) {
                wrongGeom[t] = i;
                break;
            }
            auto& g = static_cast<SphGeom&>(geom);
            const int k1 = particleOf_[I.id1], k2 = particleOf_[I.id2];
            if (k1 < 0 || k2 < 0) continue;
            if (particles_[k1].state->isBoundary && particles_[k2].state->isBoundary) continue; // virtualPairs_
            const bool left = SphGeom::leftToEngine(I, scene->iter);
            if (g.severed || (!left && g.distance >= g.support)) continue; // Law2 removed it
            auto& ph = static_cast<SphPhys&>(*I.phys);
            Pair p = makePair(k1, k2, I, ph, g);
            const bool cut = g.erasePending || !uncut(p);
            if (cut || !pairGeometry(p, kernel)) {
                if (left) leaving[t].push_back({I.id1, I.id2});
                continue;
            }
            out.push_back(p);
        }
    }
    for (const auto& l : leaving) leaving_.insert(leaving_.end(), l.begin(), l.end());
    eraseLeaving();
    for (long i : wrongGeom) {
        if (i < 0) continue;
        const Interaction& I = *intrs[i];
        mustCollect_ = true; // the list is not whole
        throw std::runtime_error("SphStressEngine: the pair #" + std::to_string(I.id1) + "+#" + std::to_string(I.id2) +
                                 " has a " + I.geom->getClassName() +
                                 " geometry; SPH particles interact through Ig2_SphParticle_SphParticle_SphGeom only");
    }
    // The pairs of two virtual particles as one more chunk.
    chunks_[chunks].clear();
    for (const Pair& p : virtualPairs_) {
        if (uncut(p)) chunks_[chunks].push_back(p);
    }
    const int lists = chunks + 1;
    chunkOffset_.assign(lists + 1, 0); // pair q of chunk t is pair chunkOffset_[t] + q of the list
    std::vector<long>& offset = chunkOffset_;
    for (int t = 0; t < lists; ++t) offset[t + 1] = offset[t] + chunks_[t].size();
    const long nPairs = offset[lists];

    // The same pairs in the same order as at the last step (most steps): the slots of
    // their entries in the sorted rows are known, the rows are filled without sorting.
    bool same = rowsCompact_ && nPairs == long(lastKeys_.size()) && long(rowStart_.size()) == n + 1;
    for (int t = 0; same && t < lists; ++t) {
        const auto* keys = lastKeys_.data() + offset[t];
        for (size_t q = 0; same && q < chunks_[t].size(); ++q)
            same = chunks_[t][q].k1 == keys[q].first && chunks_[t][q].k2 == keys[q].second;
    }
    if (same) {
        fillRows(threads);
        return;
    }
    // each row with room for kRowRoom entries more (addPairs)
    rowStart_.assign(n + 1, 0);
    for (const auto& c : chunks_) {
        for (const Pair& q : c) {
            ++rowStart_[q.k1 + 1];
            ++rowStart_[q.k2 + 1];
        }
    }
    for (long k = 0; k < n; ++k) rowStart_[k + 1] += rowStart_[k] + kRowRoom;
    neighbours_.resize(rowStart_[n]);
    std::vector<long> fill(rowStart_.begin(), rowStart_.end() - 1);
    if (2 * nPairs > std::numeric_limits<int>::max())
        throw std::runtime_error("SphStressEngine: " + std::to_string(nPairs) + " pairs, more than it can index");
    lastKeys_.resize(nPairs);
    for (int t = 0; t < lists; ++t) {
        for (size_t q = 0; q < chunks_[t].size(); ++q) {
            const Pair& p = chunks_[t][q];
            const int i = offset[t] + q;
            lastKeys_[i] = {p.k1, p.k2};
            neighbours_[fill[p.k1]++] = {p.k2, 2 * i, p.gradient};
            neighbours_[fill[p.k2]++] = {p.k1, 2 * i + 1, -p.gradient};
        }
    }
    // Rows in neighbour order: every sum over a particle's neighbours is then done in the
    // same order whatever the interaction list's order (threads, reloads).
    rowEnd_ = fill;
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
    for (long k = 0; k < n; ++k) std::sort(neighbours_.begin() + rowStart_[k], neighbours_.begin() + rowEnd_[k]);
    rowsCompact_ = true;
    slots_.resize(2 * nPairs);
    entryPair_.assign(neighbours_.size(), -1);
    // Each entry carries its pair through the sort: the slots without a search.
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long k = 0; k < n; ++k) {
        for (long e = rowStart_[k]; e < rowEnd_[k]; ++e) {
            const long code = neighbours_[e].pairEntry;
            entryPair_[e] = code;
            slots_[code] = e;
        }
    }
}

// Adds the pairs that Ig2 made since the list was checked (`added`, body ids) to the kept
// list, as a collection would list them (the same filters, the geometry at this step's
// positions), at its end, and their entries to the rows, in neighbour order: every sum
// over a row is then the one a collection gives. False, with nothing changed, if a pair
// is not found as a real interaction with an SphGeom, is listed already, or would not fit
// in its rows' room (kRowRoom): the list is then collected again.
bool SphStressEngine::addPairs(std::vector<std::pair<int, int>>& added) {
    static const int geomIndex = SphGeom().getClassIndex();
    std::sort(added.begin(), added.end());
    added.erase(std::unique(added.begin(), added.end()), added.end());
    hmsph::Kernel kernel(hmsph::KernelType::CubicSpline, 1);
    std::vector<Pair> pairs;
    std::vector<int> rows; // k1 and k2 of each, for the room they need
    const long nBodies = particleOf_.size();
    for (const auto& ids : added) {
        if (ids.first < 0 || ids.second < 0 || ids.first >= nBodies || ids.second >= nBodies) return false;
        const shared_ptr<Interaction>& found = scene->interactions->find(ids.first, ids.second);
        if (!found || !found->isReal() || found->geom->getClassIndex() != geomIndex) return false;
        Interaction& I = *found;
        const int k1 = particleOf_[I.id1], k2 = particleOf_[I.id2];
        if (k1 < 0 || k2 < 0) continue;
        if (particles_[k1].state->isBoundary && particles_[k2].state->isBoundary) continue;
        auto& g = static_cast<SphGeom&>(*I.geom);
        if (g.severed || g.distance >= g.support) continue; // Law2 removed it
        Pair p = makePair(k1, k2, I, static_cast<SphPhys&>(*I.phys), g);
        if (g.erasePending || !uncut(p) || !pairGeometry(p, kernel)) continue;
        if (listedPair(k1, k2) >= 0) return false;
        pairs.push_back(p);
        rows.push_back(k1);
        rows.push_back(k2);
    }
    std::sort(rows.begin(), rows.end());
    for (size_t a = 0; a < rows.size();) {
        size_t b = a;
        while (b < rows.size() && rows[b] == rows[a]) ++b;
        if (rowEnd_[rows[a]] + long(b - a) > rowStart_[rows[a] + 1]) return false;
        a = b;
    }
    if (pairs.empty()) return true;
    if (2 * (chunkOffset_.back() + long(pairs.size())) > std::numeric_limits<int>::max()) return false;
    if (int(chunks_.size()) == virtualChunk_ + 1) {
        chunks_.emplace_back();
        chunkOffset_.push_back(chunkOffset_.back());
    }
    auto& list = chunks_.back();
    for (const Pair& p : pairs) {
        const long i = chunkOffset_.back();
        list.push_back(p);
        ++chunkOffset_.back();
        slots_.resize(2 * (i + 1));
        insertEntry(p.k1, {p.k2, int(2 * i), p.gradient});
        insertEntry(p.k2, {p.k1, int(2 * i + 1), -p.gradient});
    }
    nPairsAdded += pairs.size();
    rowsCompact_ = false; // not the rows that a collection of the same pairs sorted
    return true;
}

SphStressEngine::Pair SphStressEngine::makePair(int k1, int k2, Interaction& I, SphPhys& ph, SphGeom& g) {
    Pair p{k1, k2, Vector3r::Zero(), &ph, &g, &I, ph.smoothingLength, 0, 0, ph.kernel};
    p.soundSpeed = ph.soundSpeed;
    p.kernelAtSpacing = ph.kernelAtSpacing;
    p.alpha = ph.alpha;
    p.beta = ph.beta;
    p.exponent = ph.exponent;
    p.hourglassStiffness = ph.hourglassStiffness;
    p.hourglass = ph.hourglass;
    return p;
}

// Drops the pairs cut since the list was made (cutPairs_) from the list and its rows, if
// every SphGeom and SphPhys destroyed since (`destroyed`, sorted here) is one of theirs:
// the other listed pairs are then alive, and the rows are those a new collection would
// give, in the same order. Returns false, changing only the order of `destroyed`, if not
// (or if the virtual pairs that are not cut are not the listed ones less the dropped).
bool SphStressEngine::dropCutPairs(std::vector<const void*>& destroyed) {
    if (cutPairs_.empty() && destroyed.empty()) return uncutVirtual_ == virtualLive_;
    std::vector<long> drop; // pair indices in the list
    drop.reserve(cutPairs_.size());
    for (const auto& c : cutPairs_) {
        const long i = listedPair(c.first, c.second);
        if (i >= 0) drop.push_back(i); // else not listed: cut from its other end before, or no pair
    }
    std::sort(drop.begin(), drop.end());
    drop.erase(std::unique(drop.begin(), drop.end()), drop.end());
    std::sort(destroyed.begin(), destroyed.end());
    size_t theirs = 0;
    long virtualDropped = 0;
    for (long i : drop) {
        const Pair& p = pairAt(i);
        if (!p.phys) {
            ++virtualDropped;
            continue;
        }
        theirs += std::binary_search(destroyed.begin(), destroyed.end(), static_cast<const void*>(p.geom));
        theirs += std::binary_search(destroyed.begin(), destroyed.end(), static_cast<const void*>(p.phys));
    }
    if (theirs != destroyed.size() || virtualLive_ - virtualDropped != uncutVirtual_) return false;
    for (long i : drop) {
        Pair& p = pairAt(i);
        dropEntry(slots_[2 * i], p.k1);
        dropEntry(slots_[2 * i + 1], p.k2);
        p = {-1, -1, Vector3r::Zero(), nullptr, nullptr};
    }
    virtualLive_ -= virtualDropped;
    rowsCompact_ = false;
    return true;
}

long SphStressEngine::listedPair(int row, int k) const {
    const auto first = neighbours_.begin() + rowStart_[row], last = neighbours_.begin() + rowEnd_[row];
    const auto at = std::lower_bound(first, last, Neighbour{k, 0, Vector3r::Zero()});
    return at == last || at->k != k ? -1 : entryPair_[at - neighbours_.begin()] / 2;
}

SphStressEngine::Pair& SphStressEngine::pairAt(long i) {
    const long t = std::upper_bound(chunkOffset_.begin(), chunkOffset_.end(), i) - chunkOffset_.begin() - 1;
    return chunks_[t][i - chunkOffset_[t]];
}

void SphStressEngine::insertEntry(int row, const Neighbour& entry) {
    const long first = rowStart_[row], last = rowEnd_[row]++;
    const long at =
        std::lower_bound(neighbours_.begin() + first, neighbours_.begin() + last, entry) - neighbours_.begin();
    for (long e = last; e > at; --e) {
        neighbours_[e] = neighbours_[e - 1];
        entryPair_[e] = entryPair_[e - 1];
        slots_[entryPair_[e]] = e;
    }
    neighbours_[at] = entry;
    entryPair_[at] = entry.pairEntry;
    slots_[entry.pairEntry] = at;
}

// Removes entry `entry` from row `row`: the entries after it move up by one.
void SphStressEngine::dropEntry(long entry, int row) {
    const long last = --rowEnd_[row];
    for (long e = entry; e < last; ++e) {
        neighbours_[e] = neighbours_[e + 1];
        entryPair_[e] = entryPair_[e + 1];
        slots_[entryPair_[e]] = e;
    }
}

// The kept list: each pair's geometry at this step's positions (Ig2 and Law2 left it to
// this engine), written into the rows in the same pass through the slots of their
// entries; the pairs that left the support are then dropped from the list and its rows
// (and go to leaving_).
void SphStressEngine::refreshPairs(int threads) {
    const int lists = chunks_.size();
    std::vector<std::vector<long>> left(lists); // pair indices in the list
    std::vector<hmsph::Kernel> kernels(lists, hmsph::Kernel(hmsph::KernelType::CubicSpline, 1));
    // Not the pairs of two virtual particles: they are fixed, their gradients stay, and so
    // do their entries, filled with the rows (dropEntry moves them with the rest of a row).
    const bool withVirtual = false;
    forEachPair(
        threads,
        [&](int t, long i, Pair& p, const long* slots) {
            if (!pairGeometry(p, kernels[t])) {
                left[t].push_back(i);
                return;
            }
            fillEntries(p, slots);
        },
        withVirtual);
    // the pairs that left: out of the list and their rows (the later entries, filled
    // above, move up by one)
    for (int t = 0; t < lists; ++t) {
        for (long i : left[t]) {
            Pair& p = chunks_[t][i - chunkOffset_[t]];
            dropEntry(slots_[2 * i], p.k1);
            dropEntry(slots_[2 * i + 1], p.k2);
            leaving_.push_back({particles_[p.k1].body->id, particles_[p.k2].body->id});
            p = Pair{-1, -1, Vector3r::Zero()};
            rowsCompact_ = false;
        }
    }
}

// The rows of the listed pairs (the same as at the last step, less those dropped), filled
// with this step's kernel gradients through the slots of their entries.
void SphStressEngine::fillRows(int threads) {
    forEachPair(threads, [&](int, long, Pair& p, const long* slots) { fillEntries(p, slots); });
}

bool SphStressEngine::pairGeometry(Pair& p, hmsph::Kernel& kernel) const {
    const Vector3r rij = pairVector(p);
    p.distance = rij.norm();
    if (p.distance >= smoothing_[p.k1] + smoothing_[p.k2]) return false; // the support, as Ig2
    const auto type = static_cast<hmsph::KernelType>(p.kernelType);
    if (kernel.smoothing_length() != p.smoothingLength || kernel.type() != type)
        kernel = hmsph::Kernel(type, p.smoothingLength);
    p.kernelValue = kernel.value(p.distance);
    p.gradient = kernel.gradient(rij, p.distance);
    return true;
}

void SphStressEngine::setGeometry(SphGeom& g, const Pair& p, long iter) const {
    g.rij = pairVector(p);
    g.distance = p.distance;
    g.support = smoothing_[p.k1] + smoothing_[p.k2];
    g.kernelValue = p.kernelValue;
    g.kernelGradient = p.gradient;
    g.engineIter = iter;
}

void SphStressEngine::writeGeometry(const Pair& p) const {
    if (!geometryInEngine) return; // Ig2 and Law2 set the same values, and do so again at the next step
    if (!deferPairValues) setGeometry(*p.geom, p, scene->iter);
    p.interaction->iterLastSeen = SphGeom::engineStamp(scene->iter, p.cutNow); // cutNow: erasePending
}

// The values held (deferPairValues) to the listed pairs' SphGeoms and SphPhys, those of
// them that were not destroyed since they were held: the stretches, and the geometry and
// force while this step's arrays are those of heldIter_. A geometry that Ig2 computed
// after heldIter_ (this engine did not run since) is newer and left as it is. Reads
// nothing but this engine's arrays and the objects the destruction log clears.
void SphStressEngine::writePairValues() {
    if (!valuesHeld_) return;
    const bool geometry = geometryHeld_;
    valuesHeld_ = geometryHeld_ = false;
    std::vector<const void*> destroyed;
    unsigned long now = 0;
    const bool logged = SphPairLog::destroyedSince(heldDestructions_, destroyed, now);
    SphPairLog::unpinDestructions(heldDestructions_);
    if (!logged) {
        // the log no longer says which were destroyed (it cannot, as the position was
        // pinned): none is written
        std::cerr << "SphStressEngine: too many SphGeoms and SphPhys were destroyed since iteration " << heldIter_
                  << " to tell which of its pairs are left; their geometry, force and hourglass stretch of that "
                     "iteration are not written to them\n";
        return;
    }
    std::sort(destroyed.begin(), destroyed.end());
    const auto alive = [&](const void* object) {
        return !std::binary_search(destroyed.begin(), destroyed.end(), object);
    };
    const bool withGeometry = geometry && geometryInEngine;
    const bool withVirtual = false; // no SphGeom, no SphPhys
    forEachPair(
        1,
        [&](int, long, Pair& p, const long* slots) {
            if (!p.phys) return;
            if (alive(p.phys)) {
                p.phys->hourglass = p.hourglass;
                if (geometry) p.phys->force = pairForces_[slots[0]];
            }
            if (withGeometry && alive(p.geom) && p.geom->computedIter <= heldIter_) setGeometry(*p.geom, p, heldIter_);
        },
        withVirtual);
}

// The stretches set from Python (or loaded) since they were last taken: every listed
// pair's, from its SphPhys (all written before the first was set: SphPairValues).
void SphStressEngine::takeHourglass() {
    pythonWrites_ = SphPairValues::pythonWrites().load();
    const bool withVirtual = false;
    forEachPair(
        1,
        [&](int, long, Pair& p, const long*) {
            if (p.phys) p.hourglass = p.phys->hourglass;
        },
        withVirtual);
}

SphStressEngine::~SphStressEngine() {
    const std::lock_guard<std::recursive_mutex> lock(SphPairValues::mutex());
    writePairValues();
    SphPairValues::release(this);
}

// Resets the interactions of leaving_ (as InteractionContainer::requestErase does), and
// takes their SphGeoms and SphPhys out of the pair log's account: if the log holds other
// destructions, the list is collected again at the next step.
void SphStressEngine::eraseLeaving() {
    if (leaving_.empty()) return;
    for (const auto& ids : leaving_) scene->interactions->requestErase(ids.first, ids.second);
    std::vector<const void*> destroyed;
    if (!SphPairLog::destroyedSince(destructions_, destroyed, destructions_) || destroyed.size() != 2 * leaving_.size())
        mustCollect_ = true;
    leaving_.clear();
}

// The listed pairs cut in this step (cutPairs_) carry no force in it (Pair.cutNow); those
// that are interactions Law2 removes at the next step (SphGeom.erasePending), without Ig2
// reading the states' severed lists. The other listed pairs are not cut: the list holds
// none that was cut before this step.
void SphStressEngine::markCutPairs() {
    for (const auto& c : cutPairs_) {
        const long i = listedPair(c.first, c.second);
        if (i < 0) continue;
        Pair& p = pairAt(i);
        p.cutNow = true;
        if (p.geom) p.geom->erasePending = true;
    }
}

bool SphStressEngine::virtualParticlesMoved() const {
    size_t v = 0;
    for (const Particle& p : particles_) {
        if (!p.state->isBoundary) continue;
        if (v == virtualParticles_.size()) return true;
        const VirtualParticle& w = virtualParticles_[v++];
        if (w.body != p.body || w.pos != p.state->pos || w.smoothingLength != p.shape->smoothingLength) return true;
    }
    return v != virtualParticles_.size();
}

// All pairs of two virtual particles within the support, found through a grid of cells of
// the largest support: (k1, k2) with the lower body id first, and the kernel gradient that
// Law2_SphGeom_SphPhys_FracturingSph would give their interaction (the kernel of the lower
// id's material, the mean smoothing length, r = x1 - x2).
void SphStressEngine::findVirtualPairs() {
    virtualParticles_.clear();
    std::vector<int> index;
    Real cell = 0;
    for (long k = 0; k < long(particles_.size()); ++k) {
        const Particle& p = particles_[k];
        if (!p.state->isBoundary) continue;
        virtualParticles_.push_back({p.body, p.state->pos, p.shape->smoothingLength});
        index.push_back(k);
        cell = std::max(cell, 2 * p.shape->smoothingLength);
    }
    virtualPairs_.clear();
    if (index.empty()) return;
    using Cell = std::array<long, 3>;
    auto cellOf = [&](const Vector3r& x) {
        return Cell{long(std::floor(x[0] / cell)), long(std::floor(x[1] / cell)), long(std::floor(x[2] / cell))};
    };
    std::vector<std::pair<Cell, int>> sorted; // (cell, k), in cell order
    sorted.reserve(index.size());
    for (int k : index) sorted.push_back({cellOf(particles_[k].state->pos), k});
    std::sort(sorted.begin(), sorted.end());
    for (int k : index) {
        const Particle& a = particles_[k];
        const Cell c = cellOf(a.state->pos);
        for (long dx = -1; dx <= 1; ++dx) {
            for (long dy = -1; dy <= 1; ++dy) {
                for (long dz = -1; dz <= 1; ++dz) {
                    const Cell key{c[0] + dx, c[1] + dy, c[2] + dz};
                    auto it = std::lower_bound(sorted.begin(), sorted.end(), std::make_pair(key, -1));
                    for (; it != sorted.end() && it->first == key; ++it) {
                        const Particle& b = particles_[it->second];
                        if (b.body->id <= a.body->id) continue; // each pair once, from its lower id
                        const Vector3r rij = a.state->pos - b.state->pos;
                        const Real support = a.shape->smoothingLength + b.shape->smoothingLength;
                        if (rij.norm() >= support) continue;
                        const hmsph::Kernel kernel =
                            SphPhys::pairKernel(*a.material, a.shape->smoothingLength, b.shape->smoothingLength);
                        virtualPairs_.push_back({k, it->second, Vector3r(kernel.gradient(rij)), nullptr, nullptr});
                    }
                }
            }
        }
    }
}

void SphStressEngine::buildModels() {
    // Built anew every step: material attributes may have been changed from Python.
    models_.clear();
    for (const Particle& p : particles_) {
        if (models_.count(p.material)) continue;
        try {
            models_[p.material] = std::make_shared<const hmsph::FracturingModel>(p.material->parameters());
        } catch (const std::invalid_argument& e) {
            throw std::runtime_error("SphStressEngine: material of body #" + std::to_string(p.body->id) + " ('" +
                                     p.material->label + "') is invalid: " + e.what());
        }
    }
    // Each particle's model: its material's, or with waterDependence that of the step of
    // water content it is at (made once per step and material, serially, before the
    // parallel update reads them).
    wetModels_.clear();
    modelOf_.resize(particles_.size());
    for (size_t k = 0; k < particles_.size(); ++k) {
        const Particle& p = particles_[k];
        const long step = p.material->waterDependence ? p.material->waterStep(p.state->waterContent) : 0;
        if (step == 0) {
            modelOf_[k] = models_[p.material].get();
            continue;
        }
        auto& model = wetModels_[{p.material, step}];
        if (!model) {
            try {
                model = std::make_shared<const hmsph::FracturingModel>(p.material->parametersAtStep(step));
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error(
                    "SphStressEngine: body #" + std::to_string(p.body->id) + " at FracturingSphState.waterContent " +
                    std::to_string(p.state->waterContent) + " has invalid properties: " + e.what());
            }
        }
        modelOf_[k] = model.get();
    }
}

namespace {
const Vector3r baseColor(0.6, 0.6, 0.6); // virtual particles, whatever the field
// The colour scale of the 3D view: blue at 0, red at 1 (clamped).
Vector3r scaleColor(Real fraction) {
    const Real d = std::min<Real>(1, std::max<Real>(0, fraction));
    return Vector3r(d, 0.25 * (1 - d), 1 - d);
}
// Blue (intact) to red (damage 1); black once fully fractured; grey for the base.
Vector3r damageColor(const FracturingSphState& s) {
    if (s.isBoundary) return baseColor;
    if (s.fullFractures > 0 && !s.crackActive) return Vector3r(0.05, 0.05, 0.05);
    return scaleColor(s.crackActive ? std::max<Real>(s.damage, 0.05) : 0);
}
bool finite(const Matrix3r& m) {
    return m.allFinite();
}
// Inserts id into the sorted list if it is not there yet; true if inserted.
bool insertSorted(std::vector<int>& list, int id) {
    auto at = std::lower_bound(list.begin(), list.end(), id);
    if (at != list.end() && *at == id) return false;
    list.insert(at, id);
    return true;
}
bool finite(const Vector3r& v) {
    return v.allFinite();
}
// The value of a colorBy field for a particle.
Real fieldValue(const std::string& field, const FracturingSphState& s) {
    if (field == "maxPrincipalStress") {
        const Eigen::SelfAdjointEigenSolver<Matrix3r> eig(s.stress, Eigen::EigenvaluesOnly);
        return eig.eigenvalues().maxCoeff();
    }
    if (field == "meanStress") return s.stress.trace() / 3;
    if (field == "crackOpening") return s.crackOpening();
    return s.shrinkage; // "shrinkage"
}

} // namespace

void SphStressEngine::action() {
    if (scene->isPeriodic) throw std::runtime_error("SphStressEngine: periodic cells are not supported by hmsph");
    // The whole step, so that SphPairValues::write() (from Python while a run goes on)
    // waits for it to end; the geometry and force held are of the arrays about to change.
    const std::lock_guard<std::recursive_mutex> lock(SphPairValues::mutex());
    geometryHeld_ = false;
    collectParticles();
    buildModels();
    nParticles = particles_.size();
    if (particles_.empty()) return;
    const int threads = ompThreads > 0 ? std::min(ompThreads, omp_get_max_threads()) : omp_get_max_threads();
    copyKinematics(threads);
    if (severedChanged_) rearmUncutCandidates();
    collectPairs(threads);
    if (SphPairValues::pythonWrites().load() != pythonWrites_) takeHourglass();
    velocityGradients(threads);
    StepCounts counts = updateParticles(threads);
    counts.severed += fractureParticles();
    markCutPairs();
    pairForces(threads);
    if (colorBy != "damage" && colorBy != "none") colourByField(threads);
    nCracked = counts.cracked;
    nActiveCracks = counts.active;
    nFullyFractured = counts.fully;
    nInitiations += counts.initiations;
    nFullFractures += counts.fractures;
    nSevered += counts.severed;
    nSolverFailures += counts.failures;
    maxDamage = counts.maxDamage;
    // the values of an earlier step still held are superseded by this step's
    if (valuesHeld_) SphPairLog::unpinDestructions(heldDestructions_);
    if (deferPairValues) {
        valuesHeld_ = geometryHeld_ = true;
        heldIter_ = scene->iter;
        heldDestructions_ = SphPairLog::pinDestructions(); // kept until written, however many
        SphPairValues::hold(this, [this] { writePairValues(); });
    } else {
        valuesHeld_ = false; // written in pairForces
        SphPairValues::release(this);
    }
    checkStability(threads);
}

void SphStressEngine::copyKinematics(int threads) {
    const long n = particles_.size();
    kinematics_.resize(n);
    severedCount_.resize(n);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long k = 0; k < n; ++k) {
        const FracturingSphState& s = *particles_[k].state;
        severedCount_[k] = s.severed.size();
        kinematics_[k] = {s.pos, s.vel, s.mass / (s.rho > 0 ? s.rho : particles_[k].material->density), s.maxDamage > 0,
                          s.isBoundary};
        // A virtual particle of a rigid, rough wall moves in the sums as the image of the
        // real particle it mirrors: 2 v_wall - v_mirror, so that the velocity field is
        // v_wall on the wall itself (no slip, no penetration) instead of at the virtual
        // particle's centre, half a spacing to a few spacings inside the wall.
        // A smooth wall (a plane of symmetry, mirrorReflection R set) reflects it instead:
        // v_wall + R (v_mirror - v_wall), so that only the normal velocity is zero there.
        if (s.isBoundary && s.mirror >= 0) {
            const Vector3r& vm = particles_[particleOf_[s.mirror]].state->vel;
            kinematics_[k].vel =
                s.smoothMirror() ? Vector3r(s.vel + s.mirrorReflection * (vm - s.vel)) : Vector3r(2 * s.vel - vm);
        }
    }
    severedChanged_ = severedCount_ != severedLeft_;
}

// Ig2 marks a candidate cut for good so that InteractionLoop passes it by until the
// collider drops it. A severed list shortened from Python may free such a candidate:
// the particle's candidates are marked again, and the next InteractionLoop looks at them
// (those still cut are marked anew). After the particles changed, all are.
void SphStressEngine::rearmUncutCandidates() {
    const long n = particles_.size();
    const bool all = particlesChanged_ || long(severedLeft_.size()) != n;
    for (long k = 0; k < n; ++k) {
        if (!all && severedCount_[k] >= severedLeft_[k]) continue;
        for (const auto& entry : particles_[k].body->intrs)
            if (!entry.second->isReal()) entry.second->functorCache.geomExists = true;
    }
}

// Velocity gradient and kernel correction of every particle. Reads the neighbours'
// kinematics, writes only the particle's own velGrad and correction (and its slot of
// quadratic_ and rows_): no race.
void SphStressEngine::velocityGradients(int threads) {
    const long n = particles_.size();
    quadratic_.assign(n, 0);
    rows_.resize(n);
    // Small dynamic chunks in the loops over particles: a virtual particle costs little, and
    // the samples number the real particles first, so that a guided schedule (first chunk
    // half the loop) gave nearly all the work to one thread. Each particle is computed on
    // its own, so the schedule does not change the bits.
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
    for (long k = 0; k < n; ++k) {
        const Particle& p = particles_[k];
        FracturingSphState& si = *p.state;
        const Kinematics& ki = kinematics_[k];
        const long first = rowStart_[k], last = rowEnd_[k];
        // A virtual particle with no real neighbour is in no pair that carries a force: its
        // velocity gradient and correction are used nowhere (0 and the identity).
        if (ki.boundary) {
            bool real = false;
            for (long e = first; e < last && !real; ++e) real = !kinematics_[neighbours_[e].k].boundary;
            if (!real) {
                si.velGrad = Matrix3r::Zero();
                si.correction = Matrix3r::Identity();
                continue;
            }
        }
        // A virtual particle's velocity gradient enters nothing (its stress is its mirror's,
        // and the hourglass control acts between real particles): only its correction is summed.
        Matrix3r moment = Matrix3r::Zero(), sum = Matrix3r::Zero();
        Vector3r zeroth = Vector3r::Zero();
        bool damagedNearby = ki.damaged;
        auto sums = [&](auto withVelocity) {
            for (long e = first; e < last; ++e) {
                const Neighbour& nb = neighbours_[e];
                const Kinematics& kj = kinematics_[nb.k];
                moment += hmsph::gradient_moment_term(kj.volume, kj.pos - ki.pos, nb.gradient);
                if constexpr (decltype(withVelocity)::value)
                    sum += hmsph::velocity_gradient_term(kj.volume, kj.vel - ki.vel, nb.gradient);
                zeroth += kj.volume * nb.gradient;
                damagedNearby = damagedNearby || kj.damaged;
            }
        };
        if (ki.boundary)
            sums(std::false_type());
        else
            sums(std::true_type());
        const bool correct = p.material->kernelCorrection;
        si.correction = correct ? Matrix3r(hmsph::bounded_correction_matrix(moment, p.material->correctionFloor))
                                : Matrix3r(Matrix3r::Identity());
        // A cut support (free surface, edge): h |sum_j V_j grad W_ij| is 0 in a full, regular
        // neighbourhood and about 0.5 at a free surface. Not where cracking has begun (the
        // particle or a neighbour damaged): a crack face's neighbourhood changes abruptly
        // and can be nearly degenerate, and there the second-order weights made the
        // cracking bar unstable (a particle of a broken piece reached 91 m/s).
        const Real h = p.shape->smoothingLength;
        if (correct && p.material->secondOrderCorrection && !damagedNearby && h * zeroth.norm() > kCutSupport) {
            hmsph::Matrix9 a = hmsph::Matrix9::Zero();
            for (long e = first; e < last; ++e) {
                const Neighbour& nb = neighbours_[e];
                const Kinematics& kj = kinematics_[nb.k];
                hmsph::add_quadratic_moment_term(a, kj.volume, nb.gradient, kj.pos - ki.pos);
            }
            quadratic_[k] = hmsph::quadratic_correction_rows(a, h, rows_[k]);
        }
        if (ki.boundary) {
            si.velGrad = Matrix3r::Zero();
            continue;
        }
        if (!quadratic_[k]) {
            // L = sum_j V_j v_ji (x) (B g_j) = (sum_j V_j v_ji (x) g_j) B^T
            si.velGrad = sum * si.correction.transpose();
            continue;
        }
        Matrix3r l = Matrix3r::Zero();
        for (long e = first; e < last; ++e) {
            const Neighbour& nb = neighbours_[e];
            const Kinematics& kj = kinematics_[nb.k];
            l += hmsph::velocity_gradient_term(kj.volume, kj.vel - ki.vel,
                                               hmsph::quadratic_gradient(rows_[k], nb.gradient, kj.pos - ki.pos));
        }
        si.velGrad = l;
    }
}

namespace {
// The crack's energy per unit crack area: work of the traction on the jump (trapezoidal
// rule), less what the crack still stores, 1/2 t.(u - u_p). t0, u0: traction and jump
// at the start of the step.
void accountCrackEnergy(FracturingSphState& s, const hmsph::UpdateResult& r, const Vector3r& t0, const Vector3r& u0) {
    if (r.fully_fractured) {
        s.crackWork += 0.5 * t0.dot(r.fracture_jump - u0); // traction 0 at D = 1
        s.fractureEnergy += s.crackWork;
        s.crackWork = 0;
    } else if (s.crackActive) {
        s.crackWork += 0.5 * (t0 + s.crackTraction()).dot(s.jump - u0);
    }
    s.dissipation = s.fractureEnergy +
                    (s.crackActive ? s.crackWork - 0.5 * s.crackTraction().dot(s.jump - s.plasticJump) : Real(0));
}
} // namespace

// A virtual particle is part of a rigid, rough wall: it does not deform, so it integrates
// no strain of its own. Its stress is that of the real particle it mirrors across the
// wall (FracturingSphState.mirror), so that the stress field extends evenly into the wall
// and the particles next to it see a full neighbourhood; without a mirror its stress stays
// as set (zero: a traction-free wall). Its density stays as set.
void SphStressEngine::updateBoundaryParticle(const Particle& p) const {
    FracturingSphState& s = *p.state;
    if (s.mirror < 0) return;
    const int k = s.mirror < long(particleOf_.size()) ? particleOf_[s.mirror] : -1;
    if (k < 0) return; // checked in collectParticles
    const Matrix3r& sm = particles_[k].state->stress;
    s.stress = s.smoothMirror() ? Matrix3r(s.mirrorReflection * sm * s.mirrorReflection) : sm;
}

// A real particle: shrinkage, stress and crack through the physics core, crack energy,
// counters. Returns the core's result.
hmsph::UpdateResult SphStressEngine::updateRealParticle(const Particle& p, const hmsph::FracturingModel& model,
                                                        const Matrix3r& rateDt, const Matrix3r& spinDt) const {
    FracturingSphState& s = *p.state;
    const Real dShrink = s.shrinkageTarget - s.shrinkage;
    s.shrinkage = s.shrinkageTarget;
    const Vector3r t0 = s.crackTraction(), u0 = s.crackActive ? Vector3r(s.jump) : Vector3r(Vector3r::Zero());
    hmsph::ParticleState ps = s.particleState();
    const hmsph::UpdateResult r = model.update(s.effectiveSize, hmsph::mechanical_strain_increment(rateDt, dShrink),
                                               spinDt, ps, s.strengthFactor);
    s.setParticleState(ps);
    accountCrackEnergy(s, r, t0, u0);
    if (!r.converged) ++s.solverFailures;
    if (r.crack_initiated) ++s.crackInitiations;
    s.maxDamage = std::max(s.maxDamage, s.damage);
    if (r.fully_fractured) s.maxDamage = 1;
    return r;
}

// Density, stress, crack and artificial stress of every particle. Writes only the
// particle's own state; the full fractures found are handled after, in particle order
// (fractureParticles), since they change the neighbours' states too.
SphStressEngine::StepCounts SphStressEngine::updateParticles(int threads) {
    const Real dt = scene->dt;
    const long n = particles_.size();
    long cracked = 0, active = 0, fully = 0, initiations = 0, fractures = 0, failures = 0;
    Real dmax = 0;
    const bool colour = colorBy == "damage";
    fractured_.assign(n, 0);
    fractureNormals_.resize(n);
    sides_.resize(n);
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads) \
    reduction(+ : cracked, active, fully, initiations, fractures, failures) reduction(max : dmax)
    for (long k = 0; k < n; ++k) {
        const Particle& p = particles_[k];
        FracturingSphState& s = *p.state;
        if (!(s.rho > 0)) s.rho = p.material->density;
        s.effectiveSize = p.material->effectiveSizeRatio * p.shape->smoothingLength;
        if (s.isBoundary) continue; // after the real particles, whose stress they mirror
        const Matrix3r rate = hmsph::sym(s.velGrad);
        const Matrix3r spin = hmsph::skw(s.velGrad);
        s.rho *= std::exp(-rate.trace() * dt); // continuity, exact for a constant rate
        {
            const hmsph::UpdateResult r = updateRealParticle(p, *modelOf_[k], rate * dt, spin * dt);
            if (!r.converged) ++failures;
            if (r.crack_initiated) ++initiations;
            if (r.fully_fractured) {
                ++fractures;
                fractured_[k] = 1;
                fractureNormals_[k] = r.fracture_normal;
            }
            if (s.maxDamage > 0) ++cracked;
            if (s.crackActive) ++active;
            if (s.fullFractures > 0) ++fully;
            dmax = std::max(dmax, s.damage);
        }
        updateArtificialStress(p);
        sides_[k] = forceSide(s); // final for this step: the full fractures below change none of it
        if (colour) p.shape->color = damageColor(s);
    }
    // The virtual particles come after the real ones: static halves would give one thread
    // nearly all of them.
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
    for (long k = 0; k < n; ++k) {
        const Particle& p = particles_[k];
        if (!p.state->isBoundary) continue;
        updateBoundaryParticle(p);
        updateArtificialStress(p);
        sides_[k] = forceSide(*p.state);
        if (colour) p.shape->color = damageColor(*p.state);
    }
    StepCounts c;
    c.cracked = cracked;
    c.active = active;
    c.fully = fully;
    c.initiations = initiations;
    c.fractures = fractures;
    c.failures = failures;
    c.maxDamage = dmax;
    return c;
}

// The full fractures of this step, in particle order: each particle joins a side and its
// pairs across the crack are cut, as are its neighbours' pairs that cross the crack plane
// near it. Returns the number of pairs cut.
long SphStressEngine::fractureParticles() {
    long severedNow = 0;
    const long n = particles_.size();
    severedLeft_ = severedCount_; // counted up with each cut below
    for (long k = 0; k < n; ++k) {
        if (fractured_[k]) severedNow += fractureParticle(k);
    }
    return severedNow;
}

long SphStressEngine::fractureParticle(long k) {
    const Particle& p = particles_[k];
    FracturingSphState& s = *p.state;
    const Vector3r normal = fractureNormals_[k];
    s.lastFractureNormal = normal;
    const long first = rowStart_[k], last = rowEnd_[k];
    long severedNow = 0;
    // The particle joins the side it moves towards (relative to its neighbourhood);
    // pairs strictly on the other side are cut for good.
    Vector3r meanVel = Vector3r::Zero();
    for (long e = first; e < last; ++e) meanVel += kinematics_[neighbours_[e].k].vel;
    if (last > first) meanVel /= Real(last - first);
    const int side = hmsph::fracture_side(s.vel - meanVel, normal);
    s.joinedSide = side;
    const Vector3r joined = side * normal;
    // Its pairs with a wall's virtual particles: cut like the others ('across'), never, or
    // ('parting') only if every virtual neighbour lies beyond the plane.
    bool cutWall = wallCuts == "across";
    if (wallCuts == "parting") {
        bool anyVirtual = false;
        cutWall = true;
        for (long e = first; e < last && cutWall; ++e) {
            const Particle& q = particles_[neighbours_[e].k];
            if (!q.state->isBoundary) continue;
            anyVirtual = true;
            cutWall = hmsph::severs_interaction(q.state->pos - s.pos, normal, side);
        }
        cutWall = cutWall && anyVirtual;
    }
    for (long e = first; e < last; ++e) {
        const Particle& q = particles_[neighbours_[e].k];
        if (q.state->isBoundary && !cutWall) continue;
        // a neighbour on the far side; or one that broke along the same crack and joined
        // the other side (else the two halves stay tied in the crack plane)
        const bool farSide = hmsph::severs_interaction(q.state->pos - s.pos, normal, side);
        const bool otherHalf =
            q.state->joinedSide != 0 && q.state->joinedSide * q.state->lastFractureNormal.dot(joined) < -0.5;
        if ((farSide || otherHalf) && insertSorted(s.severed, q.body->id)) {
            ++severedNow;
            ++severedLeft_[k];
            cutPairs_.push_back({int(k), neighbours_[e].k});
        }
    }
    return severedNow + cutPairsAcrossPlane(k, normal, cutWall);
}

// The crack plane of particle k also cuts the pairs of its neighbours on its two sides
// whose segment crosses the plane within crackCutRadius x spacing of it: the macro-crack
// then separates the two sides, instead of being bridged by pairs that span it. Pairs of a
// real and a virtual particle only where k's own pairs with the wall are cut (cutWall).
long SphStressEngine::cutPairsAcrossPlane(long k, const Vector3r& normal, bool cutWall) {
    const Particle& p = particles_[k];
    const Vector3r& x = p.state->pos;
    const Real reach = p.material->crackCutRadius * p.shape->spacing;
    const long first = rowStart_[k], last = rowEnd_[k];
    long severedNow = 0;
    for (long a = first; a < last; ++a) {
        const Particle& qa = particles_[neighbours_[a].k];
        const Vector3r xa = qa.state->pos - x;
        const int sideA = hmsph::neighbour_side(xa, normal);
        if (sideA == 0) continue;
        for (long b = a + 1; b < last; ++b) {
            const Particle& qb = particles_[neighbours_[b].k];
            if (!cutWall && qa.state->isBoundary != qb.state->isBoundary) continue; // a real and a virtual
            const Vector3r xb = qb.state->pos - x;
            if (hmsph::neighbour_side(xb, normal) != -sideA) continue;
            if ((xb - xa).norm() >= qa.shape->smoothingLength + qb.shape->smoothingLength) continue; // not a pair
            const Real da = xa.dot(normal), db = xb.dot(normal);
            const Vector3r crossing = xa + (da / (da - db)) * (xb - xa); // on the plane
            if (crossing.norm() < reach && insertSorted(qa.state->severed, qb.body->id)) {
                ++severedNow;
                ++severedLeft_[neighbours_[a].k];
                cutPairs_.push_back({neighbours_[a].k, neighbours_[b].k});
            }
        }
    }
    return severedNow;
}

void SphStressEngine::updateArtificialStress(const Particle& p) const {
    FracturingSphState& s = *p.state;
    const Real eps = p.material->artificialStressEpsilon;
    s.artificialStress =
        eps > 0 ? Matrix3r(hmsph::artificial_stress(s.stress, s.rho, eps)) : Matrix3r(Matrix3r::Zero());
}

// The pair forces from this step's stresses (Law2_SphGeom_SphPhys_FracturingSph::pairForce),
// stored in each pair's SphPhys.force and applied: each particle's are summed along its
// row, in neighbour order, and added to Scene::forces once, so that the result does not
// depend on the number of threads. Pairs cut in this step carry no force.
void SphStressEngine::pairForces(int threads) {
    const Real dt = scene->dt;
    pairForces_.resize(neighbours_.size()); // one per row entry
    const long n = particles_.size();
    // sides_ holds what the forces read of the particles (written by updateParticles, while
    // each particle's state was at hand), severedLeft_ the lengths of their severed lists
    // (counted by fractureParticles).
    // The pairs of two virtual particles carry no force: not visited below, and their
    // entries not summed in the rows.
    const bool withVirtual = false;
    const bool defer = deferPairValues;
    forEachPair(
        threads,
        [&](int, long, Pair& p, const long* slots) {
            const ForceSide& s1 = sides_[p.k1];
            const ForceSide& s2 = sides_[p.k2];
            Vector3r f = Vector3r::Zero();
            if (!p.cutNow) {
                const Vector3r d = kinematics_[p.k2].pos - kinematics_[p.k1].pos;
                const PairGeometry g{pairVector(p), p.distance, p.kernelValue, p.gradient};
                f = Law2_SphGeom_SphPhys_FracturingSph::pairForce(
                    g, p, s1, s2, kinematics_[p.k1].vel - kinematics_[p.k2].vel, gradientWeight(p.k1, p.gradient, d),
                    gradientWeight(p.k2, -p.gradient, -d), dt);
            }
            if (!defer) {
                p.phys->hourglass = p.hourglass;
                p.phys->force = f;
            }
            writeGeometry(p); // in the same pass as its SphPhys
            pairForces_[slots[0]] = f;
            pairForces_[slots[1]] = -f;
        },
        withVirtual);
    particleForces_.resize(n);
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
    for (long k = 0; k < n; ++k) {
        Vector3r force = Vector3r::Zero();
        if (!kinematics_[k].boundary) {
            for (long e = rowStart_[k]; e < rowEnd_[k]; ++e) force += pairForces_[e];
        } else {
            for (long e = rowStart_[k]; e < rowEnd_[k]; ++e)
                if (!kinematics_[neighbours_[e].k].boundary) force += pairForces_[e];
        }
        particleForces_[k] = force;
    }
    // Added from one thread: ForceContainer::addForce writes per-thread bookkeeping that
    // the threads share cache lines of, so that calls from both threads slowed each other.
    for (long k = 0; k < n; ++k) scene->forces.addForce(particles_[k].body->id, particleForces_[k]);
}

// Stops the run, naming the body (the lowest id) and the iteration, if a particle's
// stress, density, velocity or position is not finite or its speed exceeds maxSpeed.
void SphStressEngine::checkStability(int threads) const {
    Real speedLimit = maxSpeed;
    if (speedLimit <= 0) {
        for (const auto& m : models_) speedLimit = std::max(speedLimit, 10 * m.first->pWaveSpeed());
    }
    const long n = particles_.size();
    long bad = std::numeric_limits<long>::max();
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : bad)
    for (long k = 0; k < n; ++k) {
        const FracturingSphState& s = *particles_[k].state;
        if (!finite(s.stress) || !finite(s.vel) || !finite(s.pos) || !std::isfinite(s.rho) || s.vel.norm() > speedLimit)
            bad = std::min(bad, long(particles_[k].body->id));
    }
    if (bad == std::numeric_limits<long>::max()) return;
    const Body& b = *scene->bodies->body[bad];
    const auto& s = static_cast<const FracturingSphState&>(*b.state);
    std::ostringstream m;
    m << "SphStressEngine: the run is unstable at iteration " << scene->iter << ", body #" << b.id << ": ";
    if (!finite(s.stress) || !std::isfinite(s.rho))
        m << "its stress or density is not finite";
    else if (!finite(s.vel) || !finite(s.pos))
        m << "its velocity or position is not finite";
    else
        m << "its speed " << s.vel.norm() << " m/s exceeds maxSpeed " << speedLimit << " m/s";
    m << " (time step " << scene->dt << " s too large? use SphTimeStepper). The simulation was stopped.";
    throw std::runtime_error(m.str());
}

void SphStressEngine::colourByField(int threads) {
    const long n = particles_.size();
    std::vector<Real> value(n, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long k = 0; k < n; ++k) {
        if (!particles_[k].state->isBoundary) value[k] = fieldValue(colorBy, *particles_[k].state);
    }
    Real lo = colorMin, hi = colorMax;
    if (!(hi > lo)) { // automatic range: that of the real particles now
        lo = std::numeric_limits<Real>::max();
        hi = std::numeric_limits<Real>::lowest();
        for (long k = 0; k < n; ++k) {
            if (particles_[k].state->isBoundary || !std::isfinite(value[k])) continue;
            lo = std::min(lo, value[k]);
            hi = std::max(hi, value[k]);
        }
    }
    for (long k = 0; k < n; ++k) {
        const Particle& p = particles_[k];
        p.shape->color =
            p.state->isBoundary ? baseColor : scaleColor(hi > lo ? (value[k] - lo) / (hi - lo) : Real(0.5));
    }
}

} // namespace yade

HMSPH_REGISTER(SphStressEngine)
