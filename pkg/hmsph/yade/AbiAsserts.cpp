// Compile-time checks of the declarations against abi-facts/layouts.txt: the size
// and alignment of every declared YADE class and the offset of every member.
// (tests/abi/check_layouts.py compares the full layouts and vtables with clang.)
#include "Body.hpp"
#include "Bound.hpp"
#include "Engine.hpp"
#include "Functor.hpp"
#include "Interaction.hpp"
#include "Material.hpp"
#include "Omega.hpp"
#include "Scene.hpp"
#include "Shape.hpp"
#include "State.hpp"
#include <cstddef>

#pragma GCC diagnostic ignored "-Winvalid-offsetof" // offsetof on YADE's non-standard-layout classes is what we check

namespace yade {

static_assert(sizeof(Factorable) == 24 && alignof(Factorable) == 8,
              "Factorable: size or alignment differs from libyade");

static_assert(sizeof(Serializable) == 24 && alignof(Serializable) == 8,
              "Serializable: size or alignment differs from libyade");

static_assert(sizeof(Indexable) == 8 && alignof(Indexable) == 8, "Indexable: size or alignment differs from libyade");

static_assert(sizeof(Shape) == 96 && alignof(Shape) == 8, "Shape: size or alignment differs from libyade");
static_assert(offsetof(Shape, boundFunctor) == 32, "Shape::boundFunctor is not at libyade's offset 32");
static_assert(offsetof(Shape, internalforcefunctor) == 48, "Shape::internalforcefunctor is not at libyade's offset 48");
static_assert(offsetof(Shape, color) == 64, "Shape::color is not at libyade's offset 64");
static_assert(offsetof(Shape, wire) == 88, "Shape::wire is not at libyade's offset 88");
static_assert(offsetof(Shape, highlight) == 89, "Shape::highlight is not at libyade's offset 89");

static_assert(sizeof(Sphere) == 104 && alignof(Sphere) == 8, "Sphere: size or alignment differs from libyade");
static_assert(offsetof(Sphere, radius) == 96, "Sphere::radius is not at libyade's offset 96");

static_assert(sizeof(Material) == 80 && alignof(Material) == 8, "Material: size or alignment differs from libyade");
static_assert(offsetof(Material, id) == 32, "Material::id is not at libyade's offset 32");
static_assert(offsetof(Material, label) == 40, "Material::label is not at libyade's offset 40");
static_assert(offsetof(Material, density) == 72, "Material::density is not at libyade's offset 72");

static_assert(sizeof(ElastMat) == 96 && alignof(ElastMat) == 8, "ElastMat: size or alignment differs from libyade");
static_assert(offsetof(ElastMat, young) == 80, "ElastMat::young is not at libyade's offset 80");
static_assert(offsetof(ElastMat, poisson) == 88, "ElastMat::poisson is not at libyade's offset 88");

static_assert(sizeof(FrictMat) == 104 && alignof(FrictMat) == 8, "FrictMat: size or alignment differs from libyade");
static_assert(offsetof(FrictMat, frictionAngle) == 96, "FrictMat::frictionAngle is not at libyade's offset 96");

static_assert(sizeof(State) == 320 && alignof(State) == 8, "State: size or alignment differs from libyade");
static_assert(offsetof(State, pos) == 32, "State::pos is not at libyade's offset 32");
static_assert(offsetof(State, ori) == 40, "State::ori is not at libyade's offset 40");
static_assert(offsetof(State, updateMutex) == 48, "State::updateMutex is not at libyade's offset 48");
static_assert(offsetof(State, se3) == 88, "State::se3 is not at libyade's offset 88");
static_assert(offsetof(State, vel) == 144, "State::vel is not at libyade's offset 144");
static_assert(offsetof(State, mass) == 168, "State::mass is not at libyade's offset 168");
static_assert(offsetof(State, angVel) == 176, "State::angVel is not at libyade's offset 176");
static_assert(offsetof(State, angMom) == 200, "State::angMom is not at libyade's offset 200");
static_assert(offsetof(State, inertia) == 224, "State::inertia is not at libyade's offset 224");
static_assert(offsetof(State, refPos) == 248, "State::refPos is not at libyade's offset 248");
static_assert(offsetof(State, refOri) == 272, "State::refOri is not at libyade's offset 272");
static_assert(offsetof(State, blockedDOFs) == 304, "State::blockedDOFs is not at libyade's offset 304");
static_assert(offsetof(State, isDamped) == 308, "State::isDamped is not at libyade's offset 308");
static_assert(offsetof(State, densityScaling) == 312, "State::densityScaling is not at libyade's offset 312");

static_assert(sizeof(Bound) == 144 && alignof(Bound) == 8, "Bound: size or alignment differs from libyade");
static_assert(offsetof(Bound, lastUpdateIter) == 32, "Bound::lastUpdateIter is not at libyade's offset 32");
static_assert(offsetof(Bound, refPos) == 40, "Bound::refPos is not at libyade's offset 40");
static_assert(offsetof(Bound, sweepLength) == 64, "Bound::sweepLength is not at libyade's offset 64");
static_assert(offsetof(Bound, color) == 72, "Bound::color is not at libyade's offset 72");
static_assert(offsetof(Bound, min) == 96, "Bound::min is not at libyade's offset 96");
static_assert(offsetof(Bound, max) == 120, "Bound::max is not at libyade's offset 120");

static_assert(sizeof(Aabb) == 144 && alignof(Aabb) == 8, "Aabb: size or alignment differs from libyade");

static_assert(sizeof(IGeom) == 32 && alignof(IGeom) == 8, "IGeom: size or alignment differs from libyade");

static_assert(sizeof(IPhys) == 32 && alignof(IPhys) == 8, "IPhys: size or alignment differs from libyade");

static_assert(sizeof(Interaction) == 168 && alignof(Interaction) == 8,
              "Interaction: size or alignment differs from libyade");
static_assert(offsetof(Interaction, isActive) == 24, "Interaction::isActive is not at libyade's offset 24");
static_assert(offsetof(Interaction, functorCache) == 32, "Interaction::functorCache is not at libyade's offset 32");
static_assert(offsetof(Interaction, id1) == 88, "Interaction::id1 is not at libyade's offset 88");
static_assert(offsetof(Interaction, id2) == 92, "Interaction::id2 is not at libyade's offset 92");
static_assert(offsetof(Interaction, iterMadeReal) == 96, "Interaction::iterMadeReal is not at libyade's offset 96");
static_assert(offsetof(Interaction, iterLastSeen) == 104, "Interaction::iterLastSeen is not at libyade's offset 104");
static_assert(offsetof(Interaction, geom) == 112, "Interaction::geom is not at libyade's offset 112");
static_assert(offsetof(Interaction, phys) == 128, "Interaction::phys is not at libyade's offset 128");
static_assert(offsetof(Interaction, cellDist) == 144, "Interaction::cellDist is not at libyade's offset 144");
static_assert(offsetof(Interaction, linIx) == 156, "Interaction::linIx is not at libyade's offset 156");
static_assert(offsetof(Interaction, iterBorn) == 160, "Interaction::iterBorn is not at libyade's offset 160");

static_assert(sizeof(Body) == 176 && alignof(Body) == 8, "Body: size or alignment differs from libyade");
static_assert(offsetof(Body, id) == 24, "Body::id is not at libyade's offset 24");
static_assert(offsetof(Body, groupMask) == 28, "Body::groupMask is not at libyade's offset 28");
static_assert(offsetof(Body, flags) == 32, "Body::flags is not at libyade's offset 32");
static_assert(offsetof(Body, subdomain) == 36, "Body::subdomain is not at libyade's offset 36");
static_assert(offsetof(Body, material) == 40, "Body::material is not at libyade's offset 40");
static_assert(offsetof(Body, state) == 56, "Body::state is not at libyade's offset 56");
static_assert(offsetof(Body, shape) == 72, "Body::shape is not at libyade's offset 72");
static_assert(offsetof(Body, bound) == 88, "Body::bound is not at libyade's offset 88");
static_assert(offsetof(Body, intrs) == 104, "Body::intrs is not at libyade's offset 104");
static_assert(offsetof(Body, clumpId) == 152, "Body::clumpId is not at libyade's offset 152");
static_assert(offsetof(Body, iterBorn) == 160, "Body::iterBorn is not at libyade's offset 160");
static_assert(offsetof(Body, timeBorn) == 168, "Body::timeBorn is not at libyade's offset 168");

static_assert(sizeof(BodyContainer) == 200 && alignof(BodyContainer) == 8,
              "BodyContainer: size or alignment differs from libyade");
static_assert(offsetof(BodyContainer, body) == 24, "BodyContainer::body is not at libyade's offset 24");
static_assert(offsetof(BodyContainer, dirty) == 48, "BodyContainer::dirty is not at libyade's offset 48");
static_assert(offsetof(BodyContainer, checkedByCollider) == 49,
              "BodyContainer::checkedByCollider is not at libyade's offset 49");
static_assert(offsetof(BodyContainer, insertedBodies) == 56,
              "BodyContainer::insertedBodies is not at libyade's offset 56");
static_assert(offsetof(BodyContainer, erasedBodies) == 80, "BodyContainer::erasedBodies is not at libyade's offset 80");
static_assert(offsetof(BodyContainer, realBodies) == 104, "BodyContainer::realBodies is not at libyade's offset 104");
static_assert(offsetof(BodyContainer, useRedirection) == 128,
              "BodyContainer::useRedirection is not at libyade's offset 128");
static_assert(offsetof(BodyContainer, enableRedirection) == 129,
              "BodyContainer::enableRedirection is not at libyade's offset 129");
static_assert(offsetof(BodyContainer, subdomainBodies) == 136,
              "BodyContainer::subdomainBodies is not at libyade's offset 136");
static_assert(offsetof(BodyContainer, drawloopmutex) == 160,
              "BodyContainer::drawloopmutex is not at libyade's offset 160");

static_assert(sizeof(InteractionContainer) == 192 && alignof(InteractionContainer) == 8,
              "InteractionContainer: size or alignment differs from libyade");
static_assert(offsetof(InteractionContainer, linIntrs) == 24,
              "InteractionContainer::linIntrs is not at libyade's offset 24");
static_assert(offsetof(InteractionContainer, sortedIntrs) == 48,
              "InteractionContainer::sortedIntrs is not at libyade's offset 48");
static_assert(offsetof(InteractionContainer, bodies) == 72,
              "InteractionContainer::bodies is not at libyade's offset 72");
static_assert(offsetof(InteractionContainer, currSize) == 80,
              "InteractionContainer::currSize is not at libyade's offset 80");
static_assert(offsetof(InteractionContainer, empty) == 88, "InteractionContainer::empty is not at libyade's offset 88");
static_assert(offsetof(InteractionContainer, interaction) == 104,
              "InteractionContainer::interaction is not at libyade's offset 104");
static_assert(offsetof(InteractionContainer, dirty) == 128,
              "InteractionContainer::dirty is not at libyade's offset 128");
static_assert(offsetof(InteractionContainer, drawloopmutex) == 136,
              "InteractionContainer::drawloopmutex is not at libyade's offset 136");
static_assert(offsetof(InteractionContainer, serializeSorted) == 176,
              "InteractionContainer::serializeSorted is not at libyade's offset 176");
static_assert(offsetof(InteractionContainer, iterColliderLastRun) == 184,
              "InteractionContainer::iterColliderLastRun is not at libyade's offset 184");

static_assert(sizeof(Scene) == 752 && alignof(Scene) == 8, "Scene: size or alignment differs from libyade");
static_assert(offsetof(Scene, hostNameMax) == 24, "Scene::hostNameMax is not at libyade's offset 24");
static_assert(offsetof(Scene, forces) == 32, "Scene::forces is not at libyade's offset 32");
static_assert(offsetof(Scene, SpeedElements) == 336, "Scene::SpeedElements is not at libyade's offset 336");
static_assert(offsetof(Scene, renderer) == 416, "Scene::renderer is not at libyade's offset 416");
static_assert(offsetof(Scene, prevTime) == 432, "Scene::prevTime is not at libyade's offset 432");
static_assert(offsetof(Scene, dt) == 440, "Scene::dt is not at libyade's offset 440");
static_assert(offsetof(Scene, iter) == 448, "Scene::iter is not at libyade's offset 448");
static_assert(offsetof(Scene, subStepping) == 456, "Scene::subStepping is not at libyade's offset 456");
static_assert(offsetof(Scene, subStep) == 460, "Scene::subStep is not at libyade's offset 460");
static_assert(offsetof(Scene, time) == 464, "Scene::time is not at libyade's offset 464");
static_assert(offsetof(Scene, speed) == 472, "Scene::speed is not at libyade's offset 472");
static_assert(offsetof(Scene, stopAtIter) == 480, "Scene::stopAtIter is not at libyade's offset 480");
static_assert(offsetof(Scene, stopAtTime) == 488, "Scene::stopAtTime is not at libyade's offset 488");
static_assert(offsetof(Scene, isPeriodic) == 496, "Scene::isPeriodic is not at libyade's offset 496");
static_assert(offsetof(Scene, trackEnergy) == 497, "Scene::trackEnergy is not at libyade's offset 497");
static_assert(offsetof(Scene, doSort) == 498, "Scene::doSort is not at libyade's offset 498");
static_assert(offsetof(Scene, runInternalConsistencyChecks) == 499,
              "Scene::runInternalConsistencyChecks is not at libyade's offset 499");
static_assert(offsetof(Scene, selectedBody) == 500, "Scene::selectedBody is not at libyade's offset 500");
static_assert(offsetof(Scene, subdomain) == 504, "Scene::subdomain is not at libyade's offset 504");
static_assert(offsetof(Scene, subD) == 512, "Scene::subD is not at libyade's offset 512");
static_assert(offsetof(Scene, tags) == 528, "Scene::tags is not at libyade's offset 528");
static_assert(offsetof(Scene, engines) == 552, "Scene::engines is not at libyade's offset 552");
static_assert(offsetof(Scene, _nextEngines) == 576, "Scene::_nextEngines is not at libyade's offset 576");
static_assert(offsetof(Scene, bodies) == 600, "Scene::bodies is not at libyade's offset 600");
static_assert(offsetof(Scene, interactions) == 616, "Scene::interactions is not at libyade's offset 616");
static_assert(offsetof(Scene, energy) == 632, "Scene::energy is not at libyade's offset 632");
static_assert(offsetof(Scene, materials) == 648, "Scene::materials is not at libyade's offset 648");
static_assert(offsetof(Scene, bound) == 672, "Scene::bound is not at libyade's offset 672");
static_assert(offsetof(Scene, cell) == 688, "Scene::cell is not at libyade's offset 688");
static_assert(offsetof(Scene, miscParams) == 704, "Scene::miscParams is not at libyade's offset 704");
static_assert(offsetof(Scene, dispParams) == 728, "Scene::dispParams is not at libyade's offset 728");

static_assert(sizeof(Engine) == 104 && alignof(Engine) == 8, "Engine: size or alignment differs from libyade");
static_assert(offsetof(Engine, scene) == 24, "Engine::scene is not at libyade's offset 24");
static_assert(offsetof(Engine, timingInfo) == 32, "Engine::timingInfo is not at libyade's offset 32");
static_assert(offsetof(Engine, timingDeltas) == 48, "Engine::timingDeltas is not at libyade's offset 48");
static_assert(offsetof(Engine, dead) == 64, "Engine::dead is not at libyade's offset 64");
static_assert(offsetof(Engine, ompThreads) == 68, "Engine::ompThreads is not at libyade's offset 68");
static_assert(offsetof(Engine, label) == 72, "Engine::label is not at libyade's offset 72");

static_assert(sizeof(GlobalEngine) == 104 && alignof(GlobalEngine) == 8,
              "GlobalEngine: size or alignment differs from libyade");

static_assert(sizeof(Functor) == 80 && alignof(Functor) == 8, "Functor: size or alignment differs from libyade");
static_assert(offsetof(Functor, timingDeltas) == 24, "Functor::timingDeltas is not at libyade's offset 24");
static_assert(offsetof(Functor, scene) == 40, "Functor::scene is not at libyade's offset 40");
static_assert(offsetof(Functor, label) == 48, "Functor::label is not at libyade's offset 48");

static_assert(sizeof(BoundFunctor) == 88 && alignof(BoundFunctor) == 8,
              "BoundFunctor: size or alignment differs from libyade");

static_assert(sizeof(IGeomFunctor) == 88 && alignof(IGeomFunctor) == 8,
              "IGeomFunctor: size or alignment differs from libyade");

static_assert(sizeof(IPhysFunctor) == 88 && alignof(IPhysFunctor) == 8,
              "IPhysFunctor: size or alignment differs from libyade");

static_assert(sizeof(LawFunctor) == 88 && alignof(LawFunctor) == 8,
              "LawFunctor: size or alignment differs from libyade");

static_assert(sizeof(ClassFactory) == 168 && alignof(ClassFactory) == 8,
              "ClassFactory: size or alignment differs from libyade");
static_assert(offsetof(ClassFactory, dlm) == 8, "ClassFactory::dlm is not at libyade's offset 8");
static_assert(offsetof(ClassFactory, map) == 96, "ClassFactory::map is not at libyade's offset 96");
static_assert(offsetof(ClassFactory, pluginClasses) == 144,
              "ClassFactory::pluginClasses is not at libyade's offset 144");

static_assert(sizeof(ForceContainer) == 304 && alignof(ForceContainer) == 8,
              "ForceContainer: size or alignment differs from libyade");
static_assert(offsetof(ForceContainer, _forceData) == 0, "ForceContainer::_forceData is not at libyade's offset 0");
static_assert(offsetof(ForceContainer, _torqueData) == 24, "ForceContainer::_torqueData is not at libyade's offset 24");
static_assert(offsetof(ForceContainer, _maxId) == 48, "ForceContainer::_maxId is not at libyade's offset 48");
static_assert(offsetof(ForceContainer, sizeOfThreads) == 72,
              "ForceContainer::sizeOfThreads is not at libyade's offset 72");
static_assert(offsetof(ForceContainer, _force) == 96, "ForceContainer::_force is not at libyade's offset 96");
static_assert(offsetof(ForceContainer, _torque) == 120, "ForceContainer::_torque is not at libyade's offset 120");
static_assert(offsetof(ForceContainer, _permForce) == 144, "ForceContainer::_permForce is not at libyade's offset 144");
static_assert(offsetof(ForceContainer, _permTorque) == 168,
              "ForceContainer::_permTorque is not at libyade's offset 168");
static_assert(offsetof(ForceContainer, size) == 192, "ForceContainer::size is not at libyade's offset 192");
static_assert(offsetof(ForceContainer, syncedSizes) == 200,
              "ForceContainer::syncedSizes is not at libyade's offset 200");
static_assert(offsetof(ForceContainer, nThreads) == 204, "ForceContainer::nThreads is not at libyade's offset 204");
static_assert(offsetof(ForceContainer, permForceUsed) == 208,
              "ForceContainer::permForceUsed is not at libyade's offset 208");
static_assert(offsetof(ForceContainer, permForceSynced) == 209,
              "ForceContainer::permForceSynced is not at libyade's offset 209");
static_assert(offsetof(ForceContainer, globalMutex) == 216,
              "ForceContainer::globalMutex is not at libyade's offset 216");
static_assert(offsetof(ForceContainer, _zero) == 256, "ForceContainer::_zero is not at libyade's offset 256");
static_assert(offsetof(ForceContainer, synced) == 280, "ForceContainer::synced is not at libyade's offset 280");
static_assert(offsetof(ForceContainer, syncCount) == 288, "ForceContainer::syncCount is not at libyade's offset 288");
static_assert(offsetof(ForceContainer, lastReset) == 296, "ForceContainer::lastReset is not at libyade's offset 296");

static_assert(sizeof(Omega) == 416 && alignof(Omega) == 8, "Omega: size or alignment differs from libyade");
static_assert(offsetof(Omega, simulationLoop) == 0, "Omega::simulationLoop is not at libyade's offset 0");
static_assert(offsetof(Omega, simulationFlow_) == 16, "Omega::simulationFlow_ is not at libyade's offset 16");
static_assert(offsetof(Omega, dynlibs) == 32, "Omega::dynlibs is not at libyade's offset 32");
static_assert(offsetof(Omega, scenes) == 80, "Omega::scenes is not at libyade's offset 80");
static_assert(offsetof(Omega, currentSceneNb) == 104, "Omega::currentSceneNb is not at libyade's offset 104");
static_assert(offsetof(Omega, sceneAnother) == 112, "Omega::sceneAnother is not at libyade's offset 112");
static_assert(offsetof(Omega, startupLocalTime) == 128, "Omega::startupLocalTime is not at libyade's offset 128");
static_assert(offsetof(Omega, memSavedSimulations) == 136, "Omega::memSavedSimulations is not at libyade's offset 136");
static_assert(offsetof(Omega, tmpFileCounterMutex) == 184, "Omega::tmpFileCounterMutex is not at libyade's offset 184");
static_assert(offsetof(Omega, tmpFileCounter) == 224, "Omega::tmpFileCounter is not at libyade's offset 224");
static_assert(offsetof(Omega, tmpFileDir) == 232, "Omega::tmpFileDir is not at libyade's offset 232");
static_assert(offsetof(Omega, gdbCrashBatch) == 264, "Omega::gdbCrashBatch is not at libyade's offset 264");
static_assert(offsetof(Omega, origArgv) == 296, "Omega::origArgv is not at libyade's offset 296");
static_assert(offsetof(Omega, origArgc) == 304, "Omega::origArgc is not at libyade's offset 304");
static_assert(offsetof(Omega, renderMutex) == 312, "Omega::renderMutex is not at libyade's offset 312");
static_assert(offsetof(Omega, sceneFile) == 352, "Omega::sceneFile is not at libyade's offset 352");
static_assert(offsetof(Omega, confDir) == 384, "Omega::confDir is not at libyade's offset 384");

} // namespace yade
