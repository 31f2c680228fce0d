#include "SphMoistureEngine.hpp"
#include "SphShrinkageEngine.hpp"

#include <hmsph/yade/Scene.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace yade {

namespace {
[[noreturn]] void invalid(const std::string& attr, const std::string& rule, double value) {
    std::ostringstream s;
    s.precision(10);
    s << "SphMoistureEngine." << attr << " must be " << rule << ", got " << value;
    throw std::invalid_argument(s.str());
}
} // namespace

void SphMoistureEngine::postLoad() {
    if (!(std::isfinite(timeScale) && timeScale > 0)) invalid("timeScale", "positive and finite", timeScale);
    if (surfaceLaw != "flux" && surfaceLaw != "exchange" && surfaceLaw != "sealed")
        throw std::invalid_argument("SphMoistureEngine.surfaceLaw must be 'flux', 'exchange' or 'sealed', got '" +
                                    surfaceLaw + "'");
    if (!(std::isfinite(evaporationFlux) && evaporationFlux >= 0))
        invalid("evaporationFlux", "non-negative and finite", evaporationFlux);
    if (!(std::isfinite(transferCoefficient) && transferCoefficient >= 0))
        invalid("transferCoefficient", "non-negative and finite", transferCoefficient);
    if (!(std::isfinite(airWaterContent) && airWaterContent >= 0))
        invalid("airWaterContent", "non-negative and finite", airWaterContent);
    if (!(std::isfinite(crackDrying) && crackDrying >= 0 && crackDrying <= 1))
        invalid("crackDrying", "in [0, 1]", crackDrying);
    if (!(std::isfinite(stability) && stability > 0 && stability <= 1)) invalid("stability", "in (0, 1]", stability);
}

void SphMoistureEngine::collect() {
    static const int shapeIndex = SphParticle().getClassIndex();
    static const int stateIndex = FracturingSphState().getClassIndex();
    static const int materialIndex = FracturingSphMat().getClassIndex();
    const auto& bodies = scene->bodies->body;
    real_.clear();
    valueOf_.assign(bodies.size(), -1);
    imageOf_.assign(bodies.size(), 0);
    std::map<const FracturingSphMat*, int> lawIndex;
    laws_.clear();
    lawOf_.clear();
    for (const shared_ptr<Body>& b : bodies) {
        if (!b || !b->shape || b->shape->getClassIndex() != shapeIndex) continue;
        if (!b->material || b->material->getClassIndex() != materialIndex || !b->state ||
            b->state->getClassIndex() != stateIndex)
            throw std::runtime_error("SphMoistureEngine: body #" + std::to_string(b->id) +
                                     " is an SphParticle without a FracturingSphMat and a FracturingSphState");
        auto* s = static_cast<FracturingSphState*>(b->state.get());
        if (s->isBoundary) continue;
        const auto* m = static_cast<const FracturingSphMat*>(b->material.get());
        const auto* shape = static_cast<const SphParticle*>(b->shape.get());
        auto [it, added] = lawIndex.emplace(m, int(laws_.size()));
        if (added) laws_.push_back(m->diffusivityModel());
        lawOf_.push_back(it->second);
        valueOf_[b->id] = real_.size();
        real_.push_back({b.get(), s, m, shape->spacing, shape->smoothingLength});
    }
    // virtual particles with a mirror: images of it across a sealed wall
    for (const shared_ptr<Body>& b : bodies) {
        if (!b || !b->shape || b->shape->getClassIndex() != shapeIndex) continue;
        const auto* s = static_cast<const FracturingSphState*>(b->state.get());
        if (!s->isBoundary || s->mirror < 0) continue;
        const int k = s->mirror < long(valueOf_.size()) ? valueOf_[s->mirror] : -1;
        if (k < 0)
            throw std::runtime_error("SphMoistureEngine: virtual particle #" + std::to_string(b->id) +
                                     " mirrors body #" + std::to_string(s->mirror) +
                                     ", which is not a real SPH particle (FracturingSphState.mirror)");
        valueOf_[b->id] = k;
        imageOf_[b->id] = 1;
    }
    const long n = real_.size();
    volume_.resize(n);
    dryDensity_.resize(n);
    solidMass_.resize(n);
    for (long i = 0; i < n; ++i) {
        volume_[i] = std::pow(real_[i].spacing, 3);
        dryDensity_[i] = real_[i].material->dryDensity;
        solidMass_[i] = dryDensity_[i] * volume_[i];
    }
}

void SphMoistureEngine::collectPairs() {
    static const int geomIndex = SphGeom().getClassIndex();
    SphPairValues::write(); // the distances of the last step (SphStressEngine holds them)
    const auto& bodies = scene->bodies->body;
    entries_.clear();
    selfShepard_.assign(real_.size(), 0.0);
    for (size_t i = 0; i < real_.size(); ++i) {
        const Particle& p = real_[i];
        selfShepard_[i] = volume_[i] * SphPhys::pairKernel(*p.material, p.smoothingLength, p.smoothingLength).value(0);
    }
    for (const shared_ptr<Interaction>& I : scene->interactions->linIntrs) {
        if (!I || !I->isReal() || I->geom->getClassIndex() != geomIndex) continue;
        const auto& g = static_cast<const SphGeom&>(*I->geom);
        if (g.severed || g.distance >= g.support) continue;
        int a = I->id1, b = I->id2;
        if (a >= long(valueOf_.size()) || b >= long(valueOf_.size())) continue;
        if (valueOf_[a] < 0 || valueOf_[b] < 0) continue; // a virtual particle without mirror: a sealed wall
        if (imageOf_[a] && imageOf_[b]) continue;
        if (imageOf_[a]) std::swap(a, b); // a is real
        const bool oneSided = imageOf_[b];
        const Body& ba = *bodies[a];
        const Body& bb = *bodies[b];
        const Real h = static_cast<const SphPhys&>(*I->phys).smoothingLength;
        const hmsph::Kernel kernel = static_cast<const SphPhys&>(*I->phys).makeKernel();
        const Vector3r r = ba.state->refPos - bb.state->refPos;
        const Real f = hmsph::diffusion_pair_factor(r, kernel.gradient(r), h);
        if (!(f > 0)) continue;
        const Real va = std::pow(static_cast<const SphParticle&>(*ba.shape).spacing, 3);
        const Real vb = std::pow(static_cast<const SphParticle&>(*bb.shape).spacing, 3);
        const Real wab = kernel.value(r.norm());
        int i = valueOf_[a], j = valueOf_[b];
        int id1 = a, id2 = b;
        if (!oneSided && id2 < id1) std::swap(id1, id2), std::swap(i, j);
        // A pair of a and the image of m across the wall, in the mirror method, has a
        // twin: m and the image of a, of the same geometry at the reference positions, and
        // the two make the flow a <- m and m <- a. They are taken as one pair (a, m) of
        // half the weight each: exactly conservative even when the current positions keep
        // one twin within the support and not the other.
        const Real share = oneSided ? 0.5 : 1.0;
        entries_.push_back({id1,
                            id2,
                            {i, j, share * va * vb * f, false},
                            share * va * vb * f * r.squaredNorm() / 6,
                            &g,
                            valueOf_[a],
                            oneSided ? -1 : valueOf_[b],
                            vb * wab,
                            va * wab});
    }
    // the order of the interaction container is not the same from run to run: sort
    std::sort(entries_.begin(), entries_.end());
    finishPairs();
}

// Drops the entries whose SphGeom is among the `destroyed` addresses (sorted here).
// Returns whether one was.
bool SphMoistureEngine::dropPairs(std::vector<const void*>& destroyed) {
    std::sort(destroyed.begin(), destroyed.end());
    const auto gone = [&](const Entry& e) { return std::binary_search(destroyed.begin(), destroyed.end(), e.geom); };
    const auto end = std::remove_if(entries_.begin(), entries_.end(), gone);
    if (end == entries_.end()) return false;
    entries_.erase(end, entries_.end());
    finishPairs();
    return true;
}

// The pairs, their normalisation and the kernel sums, in the entries' order (the sums
// then do not depend on the interactions' order).
void SphMoistureEngine::finishPairs() {
    shepard_ = selfShepard_;
    pairs_.resize(entries_.size());
    std::vector<Real> moment(entries_.size());
    for (size_t p = 0; p < entries_.size(); ++p) {
        const Entry& e = entries_[p];
        pairs_[p] = e.pair;
        moment[p] = e.moment;
        shepard_[e.s1] += e.w1;
        if (e.s2 >= 0) shepard_[e.s2] += e.w2;
    }
    norm_ = hmsph::diffusion_normalisation(pairs_, moment, volume_);
}

void SphMoistureEngine::crackFaces() {
    const auto& bodies = scene->bodies->body;
    long count = 0;
    for (const Particle& p : real_) count += p.state->severed.size();
    if (count == severedCount_) return;
    severedCount_ = count;
    // every cut pair once, from either side's list
    std::vector<std::pair<int, int>> cut;
    for (const Particle& p : real_)
        for (int other : p.state->severed) {
            if (other < 0 || other >= long(bodies.size()) || !bodies[other]) continue;
            cut.emplace_back(std::min(p.body->id, other), std::max(p.body->id, other));
        }
    std::sort(cut.begin(), cut.end());
    cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
    // The cut neighbours' kernel-gradient sum of particle i is the gradient of the part of
    // its kernel sum the crack took away; across a plane through a full lattice it sums,
    // over the particles of one side, to half the plane's area. Divided by the particle's
    // whole kernel sum (its pairs and its cut pairs), it also holds where the support is
    // cut by a free face (the crack's edges at the sample's surfaces).
    std::vector<Vector3r> sum(real_.size(), Vector3r::Zero());
    std::vector<Real> shepard = shepard_;
    for (auto [a, b] : cut) {
        if (a >= long(valueOf_.size()) || b >= long(valueOf_.size())) continue;
        if (valueOf_[a] < 0 || valueOf_[b] < 0 || (imageOf_[a] && imageOf_[b])) continue; // a sealed wall
        if (imageOf_[a]) std::swap(a, b); // a is real; b real, or a mirror image (the body continued)
        const int i = valueOf_[a], j = imageOf_[b] ? -1 : valueOf_[b];
        const Body& bb = *bodies[b];
        const Real vb = std::pow(static_cast<const SphParticle&>(*bb.shape).spacing, 3);
        const Particle& pi = real_[i];
        const Real hb = static_cast<const SphParticle&>(*bb.shape).smoothingLength;
        const hmsph::Kernel kernel = SphPhys::pairKernel(*pi.material, pi.smoothingLength, hb);
        const Vector3r r = pi.body->state->refPos - bb.state->refPos;
        const Vector3r g = kernel.gradient(r);
        const Real wab = kernel.value(r.norm());
        sum[i] += vb * g;
        shepard[i] += vb * wab;
        if (j >= 0) {
            sum[j] -= volume_[i] * g;
            shepard[j] += volume_[i] * wab;
        }
    }
    for (size_t i = 0; i < real_.size(); ++i)
        real_[i].state->crackFaceArea = shepard[i] > 0 ? 2 * volume_[i] * sum[i].norm() / shepard[i] : 0;
}

void SphMoistureEngine::check() const {
    bool anySurface = false;
    for (size_t i = 0; i < real_.size(); ++i) {
        const Particle& p = real_[i];
        const Real w = p.state->waterContent;
        const hmsph::DiffusivityLaw& law = laws_[lawOf_[i]];
        if (!(std::isfinite(w) && w >= 0))
            throw std::runtime_error("SphMoistureEngine: body #" + std::to_string(p.body->id) +
                                     " has FracturingSphState.waterContent " + std::to_string(w) +
                                     "; it must be non-negative and finite");
        if (w < law.lowest() || w > law.highest())
            throw std::runtime_error("SphMoistureEngine: body #" + std::to_string(p.body->id) +
                                     " has FracturingSphState.waterContent " + std::to_string(w) +
                                     ", outside its material's FracturingSphMat.diffusivityTableWater [" +
                                     std::to_string(law.lowest()) + ", " + std::to_string(law.highest()) + "]");
        if (p.material->residualWaterContent < law.lowest())
            throw std::runtime_error(
                "SphMoistureEngine: body #" + std::to_string(p.body->id) + ": FracturingSphMat.residualWaterContent " +
                std::to_string(p.material->residualWaterContent) + " is below the diffusivity table, which starts at " +
                std::to_string(law.lowest()) + " (the surface may dry down to it)");
        if (p.state->dryingArea > 0) anySurface = true;
    }
    const bool evaporating =
        (surfaceLaw == "flux" && evaporationFlux > 0) || (surfaceLaw == "exchange" && transferCoefficient > 0);
    if (evaporating && !anySurface && !real_.empty())
        throw std::runtime_error("SphMoistureEngine.surfaceLaw is '" + surfaceLaw +
                                 "' but no particle has a drying surface (FracturingSphState.dryingArea > 0): give "
                                 "the sample one (hmsph.scene.add_sample(..., drying_surface='top')) or set "
                                 "surfaceLaw='sealed'");
    if (shrinkage)
        for (const shared_ptr<Engine>& e : scene->engines)
            if (e && dynamic_cast<const SphShrinkageEngine*>(e.get()))
                throw std::runtime_error(
                    "SphMoistureEngine.shrinkage is True and the engine list also has a SphShrinkageEngine: both "
                    "would set the shrinkage; remove one (or set shrinkage=False)");
}

void SphMoistureEngine::action() {
    collect();
    check();
    std::vector<const Body*> bodies(real_.size());
    for (size_t i = 0; i < real_.size(); ++i) bodies[i] = real_[i].body;
    // The pair list: kept while the real particles are the same and no SPH pair was made,
    // less the pairs whose interaction was erased since; else collected again.
    const unsigned long made = SphPairLog::made().load();
    std::vector<const void*> destroyed;
    const bool logged = SphPairLog::destroyedSince(destructions_, destroyed, destructions_);
    const bool same = collected_ && scene->bodies->body.size() == bodyCount_ && bodies == lastBodies_;
    if (keepPairs && same && made == pairsMade_ && logged) {
        if (!destroyed.empty() && dropPairs(destroyed)) severedCount_ = -1;
    } else {
        collectPairs();
        collected_ = true;
        pairsMade_ = made;
        ++nPairCollections;
        bodyCount_ = scene->bodies->body.size();
        lastBodies_ = bodies;
        severedCount_ = -1;
    }
    crackFaces();

    const long n = real_.size();
    std::vector<Real> w(n), d(n), area(n), extra(n, 0.0), rate;
    surfaceArea = crackArea = 0;
    for (long i = 0; i < n; ++i) {
        w[i] = real_[i].state->waterContent;
        area[i] = real_[i].state->dryingArea + crackDrying * real_[i].state->crackFaceArea;
        surfaceArea += real_[i].state->dryingArea;
        crackArea += real_[i].state->crackFaceArea;
    }
    const bool flux = surfaceLaw == "flux", exchange = surfaceLaw == "exchange";
    if (exchange)
        for (long i = 0; i < n; ++i) extra[i] = transferCoefficient * dryDensity_[i] * area[i];
    const Real total = timeScale * scene->dt;
    Real done = 0;
    substeps = 0;
    while (done < total && n > 0) {
        for (long i = 0; i < n; ++i) d[i] = laws_[lawOf_[i]].at(w[i]);
        const Real stable = hmsph::diffusion_stable_step(pairs_, d, dryDensity_, norm_, solidMass_, extra, stability);
        // equal substeps: the last is not a sliver
        const long left = std::max<long>(1, long(std::ceil((total - done) / stable * (1 - 1e-12))));
        const Real step = (total - done) / left;
        hmsph::diffusion_rates(pairs_, w, d, dryDensity_, norm_, rate);
        for (long i = 0; i < n; ++i) {
            Real dw = step * rate[i] / solidMass_[i];
            if (area[i] > 0) {
                const Real floor = real_[i].material->residualWaterContent;
                Real q = 0; // evaporated water mass per area and time [kg/(m^2 s)]
                if (flux && w[i] > floor) q = evaporationFlux;
                if (exchange && w[i] > airWaterContent)
                    q = transferCoefficient * dryDensity_[i] * (w[i] - airWaterContent);
                Real loss = step * q * area[i] / solidMass_[i];
                loss = std::min(loss, std::max<Real>(0, w[i] + dw - floor)); // not below the residual content
                dw -= loss;
                evaporated += loss * solidMass_[i];
            }
            w[i] += dw;
        }
        done += step;
        ++substeps;
        if (left == 1) break;
    }
    water = 0;
    Real solids = 0;
    for (long i = 0; i < n; ++i) {
        FracturingSphState& s = *real_[i].state;
        s.waterContent = w[i];
        water += solidMass_[i] * w[i];
        solids += solidMass_[i];
        if (shrinkage) s.shrinkageTarget = real_[i].material->shrinkageModel().strain(w[i]);
    }
    meanWaterContent = solids > 0 ? water / solids : 0;
    dryingTime += total;
    // virtual images show their mirror's water content
    for (const shared_ptr<Body>& b : scene->bodies->body) {
        if (!b || b->id >= long(imageOf_.size()) || !imageOf_[b->id]) continue;
        static_cast<FracturingSphState&>(*b->state).waterContent = w[valueOf_[b->id]];
    }
}

} // namespace yade

HMSPH_REGISTER(SphMoistureEngine)
