// Bound and Aabb, as laid out in libyade.so.
#pragma once
#include "Declare.hpp"
#include <limits>

namespace yade {

class Bound : public Serializable, public Indexable {
public:
    int lastUpdateIter = 0;                                                       // 32
    Vector3r refPos = Vector3r::Constant(std::numeric_limits<Real>::quiet_NaN()); // 40
    Real sweepLength = 0;                                                         // 64
    Vector3r color{1, 1, 1};                                                      // 72
    Vector3r min = Vector3r::Constant(std::numeric_limits<Real>::quiet_NaN());    // 96
    Vector3r max = Vector3r::Constant(std::numeric_limits<Real>::quiet_NaN());    // 120

    Bound() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(Bound)
    HMSPH_ABI_INDEX_COUNTER_SLOTS
};

// Axis-aligned box; the collider reads Bound::min and Bound::max.
class Aabb : public Bound {
public:
    Aabb(); // libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(Aabb)
    HMSPH_ABI_CLASS_INDEX_SLOTS
};

} // namespace yade
