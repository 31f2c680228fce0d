// Functor, the dispatch wrapper and the four functor bases (BoundFunctor,
// IGeomFunctor, IPhysFunctor, LawFunctor), as laid out in libyade.so.
//
// A functor base derives from Functor (primary, 80 bytes) and from a FunctorWrapper
// at offset 80 whose vtable holds the go()/goReverse() calls the dispatchers make.
// libyade exports the vtables of the four bases but not those of the templates
// in between, so the templates' virtual functions get bodies here.
#pragma once
#include "Declare.hpp"
#include <boost/mpl/at.hpp>
#include <boost/mpl/vector.hpp>
#include <stdexcept>

namespace yade {

class Scene;
class TimingDeltas;
class Shape;
class Bound;
class State;
class Material;
class Interaction;
class IGeom;
class IPhys;
class Body;

class Functor : public Serializable {
public:
    shared_ptr<TimingDeltas> timingDeltas; // 24
    Scene* scene = nullptr;                // 40: set by the dispatcher before each loop
    std::string label;                     // 48

    Functor() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(Functor)
    virtual std::vector<std::string> getFunctorTypes() const; // slot 14
};

// The multimethod call interface: one go() and one goReverse() for each arity 1..7;
// a dispatcher calls the one matching the length of ArgumentTypeList.
template <class ResultType, class ArgumentTypeList>
class FunctorWrapper {
public:
    using Parm1 = typename boost::mpl::at_c<ArgumentTypeList, 0>::type;
    using Parm2 = typename boost::mpl::at_c<ArgumentTypeList, 1>::type;
    using Parm3 = typename boost::mpl::at_c<ArgumentTypeList, 2>::type;
    using Parm4 = typename boost::mpl::at_c<ArgumentTypeList, 3>::type;
    using Parm5 = typename boost::mpl::at_c<ArgumentTypeList, 4>::type;
    using Parm6 = typename boost::mpl::at_c<ArgumentTypeList, 5>::type;
    using Parm7 = typename boost::mpl::at_c<ArgumentTypeList, 6>::type;

    FunctorWrapper() = default;
    virtual ~FunctorWrapper() = default;
    virtual std::string checkOrder() const { return ""; }
    virtual ResultType go(Parm1) { return wrongArity(1); }
    virtual ResultType go(Parm1, Parm2) { return wrongArity(2); }
    virtual ResultType go(Parm1, Parm2, Parm3) { return wrongArity(3); }
    virtual ResultType go(Parm1, Parm2, Parm3, Parm4) { return wrongArity(4); }
    virtual ResultType go(Parm1, Parm2, Parm3, Parm4, Parm5) { return wrongArity(5); }
    virtual ResultType go(Parm1, Parm2, Parm3, Parm4, Parm5, Parm6) { return wrongArity(6); }
    virtual ResultType go(Parm1, Parm2, Parm3, Parm4, Parm5, Parm6, Parm7) { return wrongArity(7); }
    virtual ResultType goReverse(Parm1) { return wrongArity(1); }
    virtual ResultType goReverse(Parm1, Parm2) { return wrongArity(2); }
    virtual ResultType goReverse(Parm1, Parm2, Parm3) { return wrongArity(3); }
    virtual ResultType goReverse(Parm1, Parm2, Parm3, Parm4) { return wrongArity(4); }
    virtual ResultType goReverse(Parm1, Parm2, Parm3, Parm4, Parm5) { return wrongArity(5); }
    virtual ResultType goReverse(Parm1, Parm2, Parm3, Parm4, Parm5, Parm6) { return wrongArity(6); }
    virtual ResultType goReverse(Parm1, Parm2, Parm3, Parm4, Parm5, Parm6, Parm7) { return wrongArity(7); }

private:
    [[noreturn]] static ResultType wrongArity(int n) {
        throw std::logic_error("hmsph: a functor was called with " + std::to_string(n) +
                               " arguments, but does not override go() for that arity");
    }
};

template <class DispatchType1, class ReturnType_, class ArgumentTypes_>
class Functor1D : public Functor, public FunctorWrapper<ReturnType_, ArgumentTypes_> {
public:
    using ReturnType = ReturnType_;
    using ArgumentTypes = ArgumentTypes_;
    std::vector<std::string> getFunctorTypes() const override { return {get1DFunctorType1()}; }
    // The name of the class this functor dispatches on (slot 15).
    virtual std::string get1DFunctorType1() const {
        throw std::logic_error("hmsph: functor " + getClassName() + " does not name its dispatch type");
    }
};

template <class DispatchType1, class DispatchType2, class ReturnType_, class ArgumentTypes_>
class Functor2D : public Functor, public FunctorWrapper<ReturnType_, ArgumentTypes_> {
public:
    using ReturnType = ReturnType_;
    using ArgumentTypes = ArgumentTypes_;
    std::vector<std::string> getFunctorTypes() const override { return {get2DFunctorType1(), get2DFunctorType2()}; }
    // The names of the two classes this functor dispatches on (slots 15, 16).
    virtual std::string get2DFunctorType1() const {
        throw std::logic_error("hmsph: functor " + getClassName() + " does not name its first dispatch type");
    }
    virtual std::string get2DFunctorType2() const {
        throw std::logic_error("hmsph: functor " + getClassName() + " does not name its second dispatch type");
    }
};

// Bo1: builds or updates Body::bound from the shape, at the body's position.
class BoundFunctor
    : public Functor1D<Shape, void,
                       boost::mpl::vector<const shared_ptr<Shape>&, shared_ptr<Bound>&, const Se3r&, const Body*>> {
public:
    BoundFunctor() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(BoundFunctor)
};

// Ig2: creates or updates Interaction::geom; returns false when the pair does not interact.
class IGeomFunctor
    : public Functor2D<Shape, Shape, bool,
                       boost::mpl::vector<const shared_ptr<Shape>&, const shared_ptr<Shape>&, const State&,
                                          const State&, const Vector3r&, const bool&, const shared_ptr<Interaction>&>> {
public:
    IGeomFunctor() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(IGeomFunctor)
    virtual void preStep(); // slot 17
};

// Ip2: creates Interaction::phys from the two materials.
class IPhysFunctor : public Functor2D<Material, Material, void,
                                      boost::mpl::vector<const shared_ptr<Material>&, const shared_ptr<Material>&,
                                                         const shared_ptr<Interaction>&>> {
public:
    IPhysFunctor() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(IPhysFunctor)
};

// Law2: applies the constitutive law of a real interaction; returning false erases it.
class LawFunctor
    : public Functor2D<IGeom, IPhys, bool, boost::mpl::vector<shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*>> {
public:
    LawFunctor() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(LawFunctor)
};

} // namespace yade
