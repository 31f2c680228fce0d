// Body and its containers (BodyContainer, InteractionContainer), as laid out in libyade.so.
#pragma once
#include "Declare.hpp"
#include "State.hpp"

namespace yade {

class Material;
class Shape;
class Bound;
class Interaction;

class Body : public Serializable {
public:
    using id_t = int;
    using MapId2IntrT = std::map<id_t, shared_ptr<Interaction>>;
    enum { FLAG_BOUNDED = 1, FLAG_ASPHERICAL = 2, FLAG_SUBDOMAIN = 4, FLAG_FLUIDDOMAINBBOX = 8 };

    id_t id;                       // 24
    int groupMask;                 // 28
    int flags;                     // 32
    int subdomain;                 // 36
    shared_ptr<Material> material; // 40
    shared_ptr<State> state;       // 56
    shared_ptr<Shape> shape;       // 72
    shared_ptr<Bound> bound;       // 88
    MapId2IntrT intrs;             // 104: this body's interactions, keyed by the other body's id
    id_t clumpId;                  // 152
    long iterBorn;                 // 160
    Real timeBorn;                 // 168

    Body(); // libyade
    bool isBounded() const { return flags & FLAG_BOUNDED; }
    bool isDynamic() const { return state->blockedDOFs != State::DOF_ALL; }
    bool isClump() const { return clumpId >= 0 && id == clumpId; }
    HMSPH_ABI_SERIALIZABLE_SLOTS(Body)
    virtual void userForcedDisplacementRedrawHook(); // slot 14
};

class BodyContainer : public Serializable {
public:
    std::vector<shared_ptr<Body>> body; // 24: indexed by id; erased bodies leave null pointers
    bool dirty;                         // 48
    bool checkedByCollider;             // 49
    std::vector<int> insertedBodies;    // 56
    std::vector<int> erasedBodies;      // 80
    std::vector<int> realBodies;        // 104
    bool useRedirection;                // 128
    bool enableRedirection;             // 129
    std::vector<int> subdomainBodies;   // 136
    std::mutex drawloopmutex;           // 160

    std::size_t size() const; // libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(BodyContainer)
};

class InteractionContainer : public Serializable {
public:
    std::vector<shared_ptr<Interaction>> linIntrs;    // 24: all interactions, in no order
    std::vector<shared_ptr<Interaction>> sortedIntrs; // 48
    const std::vector<shared_ptr<Body>>* bodies;      // 72
    std::size_t currSize;                             // 80
    shared_ptr<Interaction> empty;                    // 88
    std::vector<shared_ptr<Interaction>> interaction; // 104
    bool dirty;                                       // 128
    std::mutex drawloopmutex;                         // 136
    bool serializeSorted;                             // 176
    long iterColliderLastRun;                         // 184

    // The interaction of the pair, or an empty pointer (libyade).
    const shared_ptr<Interaction>& find(int id1, int id2);
    // Asks the collider to remove the pair once it no longer overlaps (libyade; thread-safe).
    void requestErase(Interaction* I);
    void requestErase(int id1, int id2);
    // Removes the pair now; not to be called while InteractionLoop runs (libyade).
    bool erase(int id1, int id2, int linPos);

    ~InteractionContainer() override;
    std::string getBaseClassName(unsigned int = 0) const override;
    int getBaseClassNumber() const override;
    std::string getClassName() const override;
    void pySetAttr(const std::string& key, const boost::python::object& value) override;
    boost::python::dict pyDict() const override;
    void callPostLoad() override;
};

} // namespace yade
