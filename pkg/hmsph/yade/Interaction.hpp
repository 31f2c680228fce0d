// IGeom, IPhys and Interaction, as laid out in libyade.so.
#pragma once
#include "Declare.hpp"

namespace yade {

class IGeomFunctor;
class IPhysFunctor;
class LawFunctor;
class Scene;

class IGeom : public Serializable, public Indexable {
public:
    IGeom() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(IGeom)
    HMSPH_ABI_INDEX_COUNTER_SLOTS
};

class IPhys : public Serializable, public Indexable {
public:
    IPhys() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(IPhys)
    HMSPH_ABI_INDEX_COUNTER_SLOTS
};

class Interaction : public Serializable {
public:
    bool isActive; // 24
    struct {       // 32: functors found for this pair, cached by InteractionLoop
        bool geomExists;
        shared_ptr<IGeomFunctor> geom;
        shared_ptr<IPhysFunctor> phys;
        shared_ptr<LawFunctor> constLaw;
    } functorCache;
    int id1;                // 88
    int id2;                // 92
    long iterMadeReal;      // 96
    long iterLastSeen;      // 104
    shared_ptr<IGeom> geom; // 112
    shared_ptr<IPhys> phys; // 128
    Vector3i cellDist;      // 144
    int linIx;              // 156
    long iterBorn;          // 160

    Interaction();                 // libyade
    Interaction(int id1, int id2); // libyade
    bool isReal() const { return geom && phys; }
    ~Interaction() override;
    std::string getBaseClassName(unsigned int = 0) const override;
    int getBaseClassNumber() const override;
    std::string getClassName() const override;
    void pySetAttr(const std::string& key, const boost::python::object& value) override;
    boost::python::dict pyDict() const override;
    boost::python::dict pyDictCustom() const override;
    void callPostLoad() override;
    void pyRegisterClass(boost::python::object scope) override;
};

} // namespace yade
