// Shape and Sphere, as laid out in libyade.so (abi-facts/layouts.txt).
#pragma once
#include "Declare.hpp"

namespace yade {

class BoundFunctor;
class InternalForceFunctor;

class Shape : public Serializable, public Indexable {
public:
    shared_ptr<BoundFunctor> boundFunctor;                 // 32: cached Bo1 functor of this shape
    shared_ptr<InternalForceFunctor> internalforcefunctor; // 48
    Vector3r color{1, 1, 1};                               // 64
    bool wire = false;                                     // 88
    bool highlight = false;                                // 89

    Shape() = default; // not exported by libyade: YADE's defaults are the initialisers above
    HMSPH_ABI_SERIALIZABLE_SLOTS(Shape)
    HMSPH_ABI_INDEX_COUNTER_SLOTS
};

class Sphere : public Shape {
public:
    Real radius; // 96 [m]

    Sphere(); // libyade: radius NaN, registers Sphere's class index
    HMSPH_ABI_SERIALIZABLE_SLOTS(Sphere)
    HMSPH_ABI_CLASS_INDEX_SLOTS
};

} // namespace yade
