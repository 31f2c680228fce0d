// Test-only plugin (libhmsph_abiprobe.so, never installed): reads and writes, from
// C++, every YADE member hmsph's declarations expose, so that a Python test can set
// a field from Python, read it in C++, change it in C++ and read it back in Python.
// A single wrong offset in pkg/hmsph/yade/ makes one of those round trips fail.
#include <hmsph/yade/Bound.hpp>
#include <hmsph/yade/Engine.hpp>
#include <hmsph/yade/Interaction.hpp>
#include <hmsph/yade/Material.hpp>
#include <hmsph/yade/Registration.hpp>
#include <hmsph/yade/Scene.hpp>
#include <hmsph/yade/Shape.hpp>
#include <hmsph/yade/State.hpp>

namespace yade {

namespace bp = boost::python;

// Every attribute type the registration helper supports, for the helper's own tests.
class HmsphProbeEngine : public GlobalEngine {
public:
    Real realValue = 1.5;
    int intValue = -3;
    long longValue = 1L << 40;
    unsigned unsignedValue = 7;
    bool boolValue = true;
    std::string stringValue = "probe";
    Vector3r vectorValue{1, 2, 3};
    Matrix3r matrixValue = Matrix3r::Identity();
    std::vector<int> idList{4, 5};
    std::vector<Real> realList{0.25};
    Real readOnlyValue = 42;
    Real noSaveValue = 9;
    Real positiveValue = 1; // postLoad refuses non-positive values
    long actions = 0;       // how many times action() ran

    HMSPH_CLASS(HmsphProbeEngine, GlobalEngine,
                "Test engine of hmsph's ABI probe: every attribute type, and C++ access to YADE's members.")
    template <class V>
    static void attributes(V& v) {
        v(&HmsphProbeEngine::realValue, "realValue", "A float [-].");
        v(&HmsphProbeEngine::intValue, "intValue", "An int.");
        v(&HmsphProbeEngine::longValue, "longValue", "A long.");
        v(&HmsphProbeEngine::unsignedValue, "unsignedValue", "An unsigned int.");
        v(&HmsphProbeEngine::boolValue, "boolValue", "A bool.");
        v(&HmsphProbeEngine::stringValue, "stringValue", "A string.");
        v(&HmsphProbeEngine::vectorValue, "vectorValue", "A Vector3.");
        v(&HmsphProbeEngine::matrixValue, "matrixValue", "A Matrix3.");
        v(&HmsphProbeEngine::idList, "idList", "A list of ints.");
        v(&HmsphProbeEngine::realList, "realList", "A list of floats.");
        v(&HmsphProbeEngine::readOnlyValue, "readOnlyValue", "Read-only from Python.", hmsph::reg::ReadOnly);
        v(&HmsphProbeEngine::noSaveValue, "noSaveValue", "Not saved by O.save.", hmsph::reg::NoSave);
        v(&HmsphProbeEngine::positiveValue, "positiveValue", "Must be > 0 [-].");
        v(&HmsphProbeEngine::actions, "actions", "Number of times action() ran.");
    }
    void postLoad() {
        if (!(positiveValue > 0))
            throw std::invalid_argument("HmsphProbeEngine.positiveValue must be > 0, got " +
                                        std::to_string(positiveValue));
    }
    void action() override { ++actions; }

    // ---- C++ views of YADE objects, at the declared offsets ----
    static Scene& currentScene() {
        const shared_ptr<Scene>& s = Omega::instance().getScene();
        if (!s) throw std::runtime_error("no scene");
        return *s;
    }
    static const shared_ptr<Body>& bodyById(int id) {
        Scene& s = currentScene();
        if (id < 0 || std::size_t(id) >= s.bodies->body.size() || !s.bodies->body[id])
            throw std::out_of_range("no body #" + std::to_string(id));
        return s.bodies->body[id];
    }
    static bp::dict readScene() {
        Scene& s = currentScene();
        bp::dict d;
        d["dt"] = s.dt;
        d["iter"] = s.iter;
        d["time"] = s.time;
        d["stopAtIter"] = s.stopAtIter;
        d["isPeriodic"] = s.isPeriodic;
        d["trackEnergy"] = s.trackEnergy;
        d["selectedBody"] = s.selectedBody;
        d["nBodies"] = s.bodies->body.size();
        d["bodiesSize"] = s.bodies->size();
        d["nInteractions"] = s.interactions->currSize;
        d["nLinIntrs"] = s.interactions->linIntrs.size();
        d["nEngines"] = s.engines.size();
        d["nMaterials"] = s.materials.size();
        d["tags"] = bp::list();
        for (const auto& t : s.tags) bp::extract<bp::list>(d["tags"])().append(t);
        bp::list engineLabels;
        for (const auto& e : s.engines) engineLabels.append(e ? e->label : std::string());
        d["engineLabels"] = engineLabels;
        return d;
    }
    static void writeScene(Real dt, long stopAtIter, bool trackEnergy) {
        Scene& s = currentScene();
        s.dt = dt;
        s.stopAtIter = stopAtIter;
        s.trackEnergy = trackEnergy;
    }
    static bp::dict readBody(int id) {
        const shared_ptr<Body>& b = bodyById(id);
        bp::dict d;
        d["id"] = b->id;
        d["groupMask"] = b->groupMask;
        d["isBounded"] = b->isBounded();
        d["isDynamic"] = b->isDynamic();
        d["clumpId"] = b->clumpId;
        d["iterBorn"] = b->iterBorn;
        d["timeBorn"] = b->timeBorn;
        d["nIntrs"] = b->intrs.size();
        bp::list partners;
        for (const auto& kv : b->intrs) partners.append(kv.first);
        d["partners"] = partners;
        const State& st = *b->state;
        d["pos"] = Vector3r(st.pos);
        d["se3pos"] = st.se3.position;
        d["ori"] = Vector3r(st.ori.x(), st.ori.y(), st.ori.z());
        d["oriW"] = st.ori.w();
        d["vel"] = st.vel;
        d["mass"] = st.mass;
        d["angVel"] = st.angVel;
        d["angMom"] = st.angMom;
        d["inertia"] = st.inertia;
        d["refPos"] = st.refPos;
        d["blockedDOFs"] = st.blockedDOFs;
        d["isDamped"] = st.isDamped;
        d["densityScaling"] = st.densityScaling;
        d["stateClass"] = st.getClassName();
        d["stateIndex"] = st.getClassIndex();
        if (b->shape) {
            d["shapeClass"] = b->shape->getClassName();
            d["color"] = b->shape->color;
            d["wire"] = b->shape->wire;
            d["highlight"] = b->shape->highlight;
            d["hasBoundFunctor"] = bool(b->shape->boundFunctor);
            if (auto* sph = dynamic_cast<Sphere*>(b->shape.get())) d["radius"] = sph->radius;
        }
        if (b->material) {
            d["materialClass"] = b->material->getClassName();
            d["materialId"] = b->material->id;
            d["materialLabel"] = b->material->label;
            d["density"] = b->material->density;
            if (auto* em = dynamic_cast<ElastMat*>(b->material.get())) {
                d["young"] = em->young;
                d["poisson"] = em->poisson;
            }
            if (auto* fm = dynamic_cast<FrictMat*>(b->material.get())) d["frictionAngle"] = fm->frictionAngle;
        }
        if (b->bound) {
            d["boundMin"] = b->bound->min;
            d["boundMax"] = b->bound->max;
            d["boundColor"] = b->bound->color;
            d["boundClass"] = b->bound->getClassName();
        }
        return d;
    }
    static void writeBody(int id, const Vector3r& pos, const Vector3r& vel, Real mass, unsigned blockedDOFs,
                          Real radius, Real young, Real frictionAngle, const Vector3r& color) {
        const shared_ptr<Body>& b = bodyById(id);
        State& st = *b->state;
        st.pos = pos; // through the reference, so se3.position changes too
        st.vel = vel;
        st.angVel = 2 * vel;
        st.mass = mass;
        st.inertia = Vector3r(mass, 2 * mass, 3 * mass);
        st.refPos = pos / 2;
        st.blockedDOFs = blockedDOFs;
        st.isDamped = !st.isDamped;
        st.ori = Quaternionr(Eigen::AngleAxisd(0.5, Vector3r::UnitZ()));
        b->groupMask = 5;
        if (auto* sph = dynamic_cast<Sphere*>(b->shape.get())) sph->radius = radius;
        if (b->shape) {
            b->shape->color = color;
            b->shape->wire = true;
            b->shape->highlight = true;
        }
        if (auto* fm = dynamic_cast<FrictMat*>(b->material.get())) {
            fm->young = young;
            fm->poisson = young / 1e9;
            fm->frictionAngle = frictionAngle;
            fm->density = 2 * young;
            fm->label = "written-in-c++";
        }
    }
    static bp::dict readInteraction(int id1, int id2) {
        const shared_ptr<Interaction>& I = currentScene().interactions->find(id1, id2);
        bp::dict d;
        if (!I) return d;
        d["id1"] = I->id1;
        d["id2"] = I->id2;
        d["isReal"] = I->isReal();
        d["isActive"] = I->isActive;
        d["iterMadeReal"] = I->iterMadeReal;
        d["iterLastSeen"] = I->iterLastSeen;
        d["iterBorn"] = I->iterBorn;
        d["cellDist"] = I->cellDist;
        d["geomExists"] = I->functorCache.geomExists;
        d["hasGeomFunctor"] = bool(I->functorCache.geom);
        d["geomClass"] = I->geom ? I->geom->getClassName() : std::string();
        d["physClass"] = I->phys ? I->phys->getClassName() : std::string();
        return d;
    }
    static bool setGeomExists(int id1, int id2, bool exists) {
        const shared_ptr<Interaction>& I = currentScene().interactions->find(id1, id2);
        if (!I) return false;
        I->functorCache.geomExists = exists;
        return true;
    }
    static bool setIterLastSeen(int id1, int id2, long iter) {
        const shared_ptr<Interaction>& I = currentScene().interactions->find(id1, id2);
        if (!I) return false;
        I->iterLastSeen = iter;
        return true;
    }
    static void addForce(int id, const Vector3r& f, const Vector3r& t) {
        Scene& s = currentScene();
        s.forces.addForce(id, f);
        s.forces.addTorque(id, t);
    }
    static Vector3r getForce(int id) {
        Scene& s = currentScene();
        s.forces.sync();
        return s.forces.getForce(id);
    }
    static bp::dict readEngine(const shared_ptr<Engine>& e) {
        bp::dict d;
        d["label"] = e->label;
        d["dead"] = e->dead;
        d["ompThreads"] = e->ompThreads;
        d["nExec"] = e->timingInfo.nExec;
        d["className"] = e->getClassName();
        d["hasScene"] = e->scene == Omega::instance().getScene().get();
        return d;
    }
    static void writeEngine(const shared_ptr<Engine>& e, const std::string& label, bool dead, int ompThreads) {
        e->label = label;
        e->dead = dead;
        e->ompThreads = ompThreads;
    }
    static bp::list pluginClasses() {
        bp::list l;
        for (const auto& c : ClassFactory::instance().pluginClasses) l.append(c);
        return l;
    }
    template <class C>
    static void pyExtras(C& cls) {
        cls.def("readScene", &readScene).staticmethod("readScene");
        cls.def("writeScene", &writeScene).staticmethod("writeScene");
        cls.def("readBody", &readBody).staticmethod("readBody");
        cls.def("writeBody", &writeBody).staticmethod("writeBody");
        cls.def("readInteraction", &readInteraction).staticmethod("readInteraction");
        cls.def("setGeomExists", &setGeomExists).staticmethod("setGeomExists");
        cls.def("setIterLastSeen", &setIterLastSeen).staticmethod("setIterLastSeen");
        cls.def("addForce", &addForce).staticmethod("addForce");
        cls.def("getForce", &getForce).staticmethod("getForce");
        cls.def("readEngine", &readEngine).staticmethod("readEngine");
        cls.def("writeEngine", &writeEngine).staticmethod("writeEngine");
        cls.def("pluginClasses", &pluginClasses).staticmethod("pluginClasses");
    }
};

// A Shape below Sphere, with its own class index, to probe the Indexable machinery.
class HmsphProbeShape : public Sphere {
public:
    Real extra = 0.5;
    HmsphProbeShape() { createIndex(); }
    HMSPH_CLASS(HmsphProbeShape, Sphere, "Test shape of hmsph's ABI probe.")
    HMSPH_INDEXABLE(HmsphProbeShape, Sphere)
    template <class V>
    static void attributes(V& v) {
        v(&HmsphProbeShape::extra, "extra", "An extra float [m].");
    }
    template <class C>
    static void pyExtras(C& cls) {
        cls.def(
            "classIndices", +[](const HmsphProbeShape& s) {
                bp::list l;
                l.append(s.getClassIndex());
                l.append(s.getBaseClassIndex(1));
                l.append(s.getBaseClassIndex(2));
                return l;
            });
    }
};

} // namespace yade

HMSPH_REGISTER(HmsphProbeEngine)
HMSPH_REGISTER(HmsphProbeShape)
