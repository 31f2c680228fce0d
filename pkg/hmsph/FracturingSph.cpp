#include "FracturingSph.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <set>
#include <sstream>

namespace yade {

namespace {
[[noreturn]] void invalid(const std::string& cls, const std::string& attr, const std::string& rule, double value) {
    std::ostringstream s;
    s.precision(10);
    s << cls << "." << attr << " must be " << rule << ", got " << value;
    throw std::invalid_argument(s.str());
}
void requirePositive(const char* cls, const char* attr, double v) {
    if (!(std::isfinite(v) && v > 0)) invalid(cls, attr, "positive and finite", v);
}
void requireNonNegative(const char* cls, const char* attr, double v) {
    if (!(std::isfinite(v) && v >= 0)) invalid(cls, attr, "non-negative and finite", v);
}
} // namespace

// ---------------------------------------------------------------- SphParticle
void SphParticle::postLoad() {
    requirePositive("SphParticle", "spacing", spacing);
    requirePositive("SphParticle", "smoothingLength", smoothingLength);
    radius = spacing / 2; // the Sphere YADE draws and exports: always half the spacing
}

void Bo1_SphParticle_Aabb::postLoad() {
    if (!(std::isfinite(aabbEnlargeFactor) && aabbEnlargeFactor >= 1))
        invalid("Bo1_SphParticle_Aabb", "aabbEnlargeFactor", ">= 1 and finite", aabbEnlargeFactor);
}

void Bo1_SphParticle_Aabb::go(const shared_ptr<Shape>& shape, shared_ptr<Bound>& bound, const Se3r& se3, const Body*) {
    if (!bound) bound = shared_ptr<Bound>(new Aabb);
    const Real half = aabbEnlargeFactor * static_cast<const SphParticle&>(*shape).smoothingLength;
    bound->min = se3.position - Vector3r::Constant(half);
    bound->max = se3.position + Vector3r::Constant(half);
}

// ---------------------------------------------------------------- FracturingSphMat
FracturingSphMat::FracturingSphMat() {
    createIndex();
    // FrictMat's and Material's attributes: the default clay, with a saturated slurry's
    // density at its water content.
    const hmsph::MaterialParameters& clay = defaultClay();
    young = clay.young_modulus;
    poisson = clay.poisson_ratio;
    frictionAngle = clay.friction_angle_rad;
    density = hmsph::slurry_density(hmsph::kWerribeeSampleGwc, hmsph::kWerribeeSolidsGravity);
    dryDensity = density / (1 + referenceWaterContent);
    shrinkageCoefficient = dryDensity / 1000;
}

void FracturingSphMat::postLoad() {
    const char* c = "FracturingSphMat";
    requirePositive(c, "young", young);
    if (!(std::isfinite(poisson) && poisson > -1 && poisson < 0.5)) invalid(c, "poisson", "in (-1, 0.5)", poisson);
    requirePositive(c, "density", density);
    requirePositive(c, "tensileStrength", tensileStrength);
    requirePositive(c, "cohesion", cohesion);
    requirePositive(c, "fractureEnergyI", fractureEnergyI);
    requirePositive(c, "fractureEnergyII", fractureEnergyII);
    if (!(std::isfinite(frictionAngle) && frictionAngle >= 0 && frictionAngle < M_PI / 2))
        invalid(c, "frictionAngle", "in [0, pi/2) radians, i.e. [0, 90) degrees", frictionAngle);
    requirePositive(c, "crackPenalty", crackPenalty);
    requirePositive(c, "effectiveSizeRatio", effectiveSizeRatio);
    if (!(std::isfinite(smoothingRatio) && smoothingRatio >= 1 && smoothingRatio <= 2))
        invalid(c, "smoothingRatio", "in [1, 2]", smoothingRatio);
    if (!(std::isfinite(correctionFloor) && correctionFloor > 0 && correctionFloor <= 1))
        invalid(c, "correctionFloor", "in (0, 1]", correctionFloor);
    requireNonNegative(c, "crackCutRadius", crackCutRadius);
    requireNonNegative(c, "viscosityAlpha", viscosityAlpha);
    requireNonNegative(c, "viscosityBeta", viscosityBeta);
    requireNonNegative(c, "artificialStressEpsilon", artificialStressEpsilon);
    requireNonNegative(c, "hourglassControl", hourglassControl);
    requirePositive(c, "artificialStressExponent", artificialStressExponent);
    if (kernel != "CubicSpline" && kernel != "WendlandC2")
        throw std::invalid_argument("FracturingSphMat.kernel must be 'CubicSpline' or 'WendlandC2', got '" + kernel +
                                    "'");
    parameters().validate(); // the physics core's own check, as a last guard
    requirePositive(c, "dryDensity", dryDensity);
    for (auto [name, value] : {std::pair<const char*, Real>{"referenceWaterContent", referenceWaterContent},
                               {"residualWaterContent", residualWaterContent},
                               {"shrinkageLimit", shrinkageLimit}})
        requireNonNegative(c, name, value);
    requireNonNegative(c, "shrinkageCoefficient", shrinkageCoefficient);
    for (auto [name, value] : {std::pair<const char*, Real>{"youngWaterExponent", youngWaterExponent},
                               {"strengthWaterExponent", strengthWaterExponent},
                               {"fractureEnergyWaterExponent", fractureEnergyWaterExponent}})
        if (!std::isfinite(value) || std::abs(value) > 100) invalid(c, name, "finite, of magnitude <= 100", value);
    try {
        diffusivityModel().validate();
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        const std::string attr =
            what.find("table") != std::string::npos
                ? "diffusivityTableWater / diffusivityTableValue"
                : (what.find("exponent") != std::string::npos ? "diffusivityExponent" : "diffusivity");
        throw std::invalid_argument("FracturingSphMat." + attr + ": " + what);
    }
}

hmsph::DiffusivityLaw FracturingSphMat::diffusivityModel() const {
    hmsph::DiffusivityLaw law;
    try {
        law.form = hmsph::DiffusivityLaw::parse(diffusivityLaw);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("FracturingSphMat.diffusivityLaw: ") + e.what());
    }
    law.value = diffusivity;
    law.exponent = diffusivityExponent;
    law.reference = referenceWaterContent;
    law.water.assign(diffusivityTableWater.begin(), diffusivityTableWater.end());
    law.table.assign(diffusivityTableValue.begin(), diffusivityTableValue.end());
    return law;
}

hmsph::MaterialParameters FracturingSphMat::parametersAtStep(long step) const {
    hmsph::MaterialParameters p = parameters();
    if (step == 0) return p;
    const Real dw = step * kWaterContentStep;
    const Real fs = std::exp(strengthWaterExponent * dw), fg = std::exp(fractureEnergyWaterExponent * dw);
    p.young_modulus *= std::exp(youngWaterExponent * dw);
    p.tensile_strength *= fs;
    p.cohesion *= fs;
    p.fracture_energy_I *= fg;
    p.fracture_energy_II *= fg;
    return p;
}

Real FracturingSphMat::youngAt(Real w) const {
    if (!waterDependence) return young;
    const long step = waterStep(w);
    return step == 0 ? young : young * std::exp(youngWaterExponent * step * kWaterContentStep);
}

hmsph::ShrinkageLaw FracturingSphMat::shrinkageModel() const {
    return {shrinkageCoefficient, shrinkageLimit, referenceWaterContent};
}

hmsph::MaterialParameters FracturingSphMat::parameters() const {
    hmsph::MaterialParameters p;
    p.young_modulus = young;
    p.poisson_ratio = poisson;
    p.tensile_strength = tensileStrength;
    p.cohesion = cohesion;
    p.friction_angle_rad = frictionAngle;
    p.fracture_energy_I = fractureEnergyI;
    p.fracture_energy_II = fractureEnergyII;
    p.crack_penalty = crackPenalty;
    return p;
}

hmsph::KernelType FracturingSphMat::kernelType() const {
    return kernel == "WendlandC2" ? hmsph::KernelType::WendlandC2 : hmsph::KernelType::CubicSpline;
}

Real FracturingSphMat::pWaveSpeed() const {
    return hmsph::p_wave_speed(young, poisson, density);
}

shared_ptr<State> FracturingSphMat::newAssocState() const {
    shared_ptr<FracturingSphState> s(new FracturingSphState);
    s->rho = density;
    return s;
}

bool FracturingSphMat::stateTypeOk(State* s) const {
    return dynamic_cast<FracturingSphState*>(s) != nullptr;
}

// ---------------------------------------------------------------- FracturingSphState
void FracturingSphState::postLoad() {
    requirePositive("FracturingSphState", "strengthFactor", strengthFactor);
    requireNonNegative("FracturingSphState", "waterContent", waterContent);
    requireNonNegative("FracturingSphState", "dryingArea", dryingArea);
    if (smoothMirror()) {
        const Matrix3r r = mirrorReflection;
        if (!r.allFinite() || (r - r.transpose()).norm() > 1e-9 || (r * r - Matrix3r::Identity()).norm() > 1e-9)
            throw std::invalid_argument(
                "FracturingSphState.mirrorReflection must be zero (a rough wall) or a reflection, symmetric with R R = I "
                "(a smooth wall)");
    }
}

Vector3r FracturingSphState::crackTraction() const {
    if (!crackActive) return Vector3r::Zero();
    const Vector3r t = stress * crackNormal;
    return Vector3r(crackNormal.dot(t), crackTangent1.dot(t), crackTangent2.dot(t));
}

hmsph::ParticleState FracturingSphState::particleState() const {
    hmsph::ParticleState p;
    p.stress = stress;
    p.crack.active = crackActive;
    p.crack.normal = crackNormal;
    p.crack.tangent1 = crackTangent1;
    p.crack.tangent2 = crackTangent2;
    p.crack.jump = jump;
    p.crack.plastic_jump = plasticJump;
    p.crack.accumulated_plastic_jump = accumulatedPlasticJump;
    p.crack.damage = damage;
    p.crack.full_fractures = fullFractures;
    return p;
}

void FracturingSphState::setParticleState(const hmsph::ParticleState& p) {
    stress = p.stress;
    crackActive = p.crack.active;
    crackNormal = p.crack.normal;
    crackTangent1 = p.crack.tangent1;
    crackTangent2 = p.crack.tangent2;
    jump = p.crack.jump;
    plasticJump = p.crack.plastic_jump;
    accumulatedPlasticJump = p.crack.accumulated_plastic_jump;
    damage = p.crack.damage;
    fullFractures = p.crack.full_fractures;
}

namespace {
// The particle's FracturingSphState, or null if it has another State: the stress
// engine reports that as an error; functors (inside YADE's OpenMP loop) must not throw.
inline const FracturingSphState* sphState(const State& s) {
    static const int index = FracturingSphState().getClassIndex();
    return s.getClassIndex() == index ? static_cast<const FracturingSphState*>(&s) : nullptr;
}
} // namespace

// ---------------------------------------------------------------- SphPairLog
namespace {
// Entries first, first + 1, ...: about the last million of them, and every one from the
// lowest pinned position on, however many (a reader that pinned its position loses none).
template <class Entry>
struct EventLog {
    std::mutex mutex;
    std::deque<Entry> entries;
    unsigned long first = 0;
    std::multiset<unsigned long> pins;
    static constexpr size_t kCapacity = 1 << 20;
    void add(const Entry& e) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (entries.size() >= kCapacity) {
            const unsigned long end = first + entries.size();
            const unsigned long keepFrom = pins.empty() ? end : std::min(*pins.begin(), end);
            if (keepFrom > first) {
                entries.erase(entries.begin(), entries.begin() + (keepFrom - first));
                first = keepFrom;
            }
        }
        entries.push_back(e);
    }
    bool since(unsigned long from, std::vector<Entry>& out, unsigned long& now) {
        const std::lock_guard<std::mutex> lock(mutex);
        now = first + entries.size();
        if (from < first || from > now) return false;
        out.insert(out.end(), entries.begin() + (from - first), entries.end());
        return true;
    }
    unsigned long pin() {
        const std::lock_guard<std::mutex> lock(mutex);
        const unsigned long now = first + entries.size();
        pins.insert(now);
        return now;
    }
    void unpin(unsigned long position) {
        const std::lock_guard<std::mutex> lock(mutex);
        const auto at = pins.find(position);
        if (at != pins.end()) pins.erase(at);
    }
};
// Never destroyed: SphGeoms and SphPhys may outlive every other static object at exit.
EventLog<const void*>& destructionLog() {
    static auto* log = new EventLog<const void*>;
    return *log;
}
EventLog<std::pair<int, int>>& madeLog() {
    static auto* log = new EventLog<std::pair<int, int>>;
    return *log;
}
} // namespace

std::atomic<unsigned long>& SphPairLog::made() {
    static std::atomic<unsigned long> count{0};
    return count;
}

void SphPairLog::destroyed(const void* object) {
    destructionLog().add(object);
}

bool SphPairLog::destroyedSince(unsigned long since, std::vector<const void*>& out, unsigned long& now) {
    return destructionLog().since(since, out, now);
}

void SphPairLog::madeByIg2(int id1, int id2) {
    madeLog().add({id1, id2});
}

bool SphPairLog::madeByIg2Since(unsigned long since, std::vector<std::pair<int, int>>& out, unsigned long& now) {
    return madeLog().since(since, out, now);
}

unsigned long SphPairLog::pinDestructions() {
    return destructionLog().pin();
}

void SphPairLog::unpinDestructions(unsigned long position) {
    destructionLog().unpin(position);
}

unsigned long SphPairLog::destructions() {
    EventLog<const void*>& log = destructionLog();
    const std::lock_guard<std::mutex> lock(log.mutex);
    return log.first + log.entries.size();
}

// ---------------------------------------------------------------- SphPairValues
namespace {
// Never destroyed, as the log above: engines may release at exit after other statics.
std::vector<std::pair<const void*, std::function<void()>>>& heldValues() {
    static auto* held = new std::vector<std::pair<const void*, std::function<void()>>>;
    return *held;
}
} // namespace

std::recursive_mutex& SphPairValues::mutex() {
    static auto* m = new std::recursive_mutex;
    return *m;
}

std::atomic<unsigned long>& SphPairValues::pythonWrites() {
    static std::atomic<unsigned long> count{0};
    return count;
}

void SphPairValues::write() {
    const std::lock_guard<std::recursive_mutex> lock(mutex());
    auto& held = heldValues();
    if (held.empty()) return;
    std::vector<std::pair<const void*, std::function<void()>>> writers;
    writers.swap(held); // a writer may hold again (it does not: it has written)
    for (auto& w : writers) w.second();
}

void SphPairValues::hold(const void* engine, std::function<void()> writer) {
    const std::lock_guard<std::recursive_mutex> lock(mutex());
    for (auto& w : heldValues()) {
        if (w.first != engine) continue;
        w.second = std::move(writer);
        return;
    }
    heldValues().push_back({engine, std::move(writer)});
}

void SphPairValues::release(const void* engine) {
    const std::lock_guard<std::recursive_mutex> lock(mutex());
    auto& held = heldValues();
    held.erase(std::remove_if(held.begin(), held.end(), [&](const auto& w) { return w.first == engine; }), held.end());
}

// ---------------------------------------------------------------- Ig2
bool Ig2_SphParticle_SphParticle_SphGeom::go(const shared_ptr<Shape>& s1, const shared_ptr<Shape>& s2, const State& st1,
                                             const State& st2, const Vector3r& shift2, const bool& force,
                                             const shared_ptr<Interaction>& I) {
    // SphStressEngine set this pair's geometry at the last step and sets it again at this
    // one, from this step's positions (removing the pair if it left the support).
    if (!force && I->isReal() && SphGeom::leftToEngine(*I, scene->iter)) return true;
    const auto& p1 = static_cast<const SphParticle&>(*s1);
    const auto& p2 = static_cast<const SphParticle&>(*s2);
    const Vector3r rij = st1.pos - (st2.pos + shift2);
    const Real distance = rij.norm();
    const Real support = p1.smoothingLength + p2.smoothingLength; // 2 x the pair's mean h
    // a candidate beyond the support (in the bars over a third of the collider's): nothing more to read
    if (!I->isReal() && !force && distance >= support) return false;
    const FracturingSphState* f1 = sphState(st1);
    const FracturingSphState* f2 = sphState(st2);
    // Two virtual particles: SphStressEngine keeps their pairs itself (they do not move).
    if (!I->isReal() && !force && f1 && f2 && f1->isBoundary && f2->isBoundary) return false;
    const bool severed = (f1 && f1->isSevered(I->id2)) || (f2 && f2->isSevered(I->id1));
    if (!I->isReal() && !force && severed) {
        // Cut for good: InteractionLoop passes this candidate by without calling Ig2 again
        // until the collider drops it (a new candidate of the two starts with the flag set)
        // or SphStressEngine marks it again (a severed list shortened from Python).
        I->functorCache.geomExists = false;
        return false;
    }
    if (force) I->functorCache.geomExists = true; // made real on request, even if cut before
    if (!I->geom) {
        I->geom = shared_ptr<IGeom>(new SphGeom);
        SphPairLog::madeByIg2(I->id1, I->id2);
    }
    // No engine stamp, so that Law2 computes the kernel in this step: YADE's Interaction(id1,
    // id2) leaves iterLastSeen as the memory was.
    I->iterLastSeen = -1;
    auto& g = static_cast<SphGeom&>(*I->geom);
    g.computedIter = scene->iter; // newer than what SphStressEngine holds of an earlier step
    g.rij = rij;
    g.distance = distance;
    g.support = support;
    g.severed = severed;
    return true;
}

bool Ig2_SphParticle_SphParticle_SphGeom::goReverse(const shared_ptr<Shape>& s1, const shared_ptr<Shape>& s2,
                                                    const State& st1, const State& st2, const Vector3r& shift2,
                                                    const bool& force, const shared_ptr<Interaction>& I) {
    return go(s2, s1, st2, st1, -shift2, force, I);
}

// ---------------------------------------------------------------- Ip2
void Ip2_FracturingSphMat_FracturingSphMat_SphPhys::go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2,
                                                       const shared_ptr<Interaction>& I) {
    if (I->phys) return;
    const auto& a = static_cast<const FracturingSphMat&>(*m1);
    const auto& b = static_cast<const FracturingSphMat&>(*m2);
    const auto& bodies = scene->bodies->body;
    const auto* p1 = static_cast<const SphParticle*>(bodies[I->id1]->shape.get());
    const auto* p2 = static_cast<const SphParticle*>(bodies[I->id2]->shape.get());
    shared_ptr<SphPhys> ph(new SphPhys);
    const hmsph::Kernel kernel = SphPhys::pairKernel(a, p1->smoothingLength, p2->smoothingLength);
    ph->smoothingLength = kernel.smoothing_length();
    ph->kernel = static_cast<int>(kernel.type());
    ph->soundSpeed = 0.5 * (a.pWaveSpeed() + b.pWaveSpeed());
    ph->kernelAtSpacing = ph->makeKernel().value(0.5 * (p1->spacing + p2->spacing));
    ph->alpha = 0.5 * (a.viscosityAlpha + b.viscosityAlpha);
    ph->beta = 0.5 * (a.viscosityBeta + b.viscosityBeta);
    ph->exponent = 0.5 * (a.artificialStressExponent + b.artificialStressExponent);
    ph->hourglassStiffness = 0.5 * (a.hourglassControl * a.young + b.hourglassControl * b.young);
    I->phys = ph;
}

// ---------------------------------------------------------------- Law2
bool Law2_SphGeom_SphPhys_FracturingSph::go(shared_ptr<IGeom>& geom, shared_ptr<IPhys>& phys, Interaction* I) {
    if (SphGeom::leftToEngine(*I, scene->iter)) return !SphGeom::erasePendingOn(*I); // left to SphStressEngine (Ig2)
    auto& g = static_cast<SphGeom&>(*geom);
    const auto& ph = static_cast<const SphPhys&>(*phys);
    if (g.severed || g.distance >= g.support) return false; // out of the kernel support, or cut: remove the pair
    const hmsph::Kernel kernel = ph.makeKernel();
    g.kernelValue = kernel.value(g.distance);
    g.kernelGradient = kernel.gradient(g.rij, g.distance); // distance = |rij| (Ig2)
    return true;
}

} // namespace yade

HMSPH_REGISTER(SphParticle)
HMSPH_REGISTER(Bo1_SphParticle_Aabb)
HMSPH_REGISTER(FracturingSphMat)
HMSPH_REGISTER(FracturingSphState)
HMSPH_REGISTER(SphGeom)
HMSPH_REGISTER(SphPhys)
HMSPH_REGISTER(Ig2_SphParticle_SphParticle_SphGeom)
HMSPH_REGISTER(Ip2_FracturingSphMat_FracturingSphMat_SphPhys)
HMSPH_REGISTER(Law2_SphGeom_SphPhys_FracturingSph)
