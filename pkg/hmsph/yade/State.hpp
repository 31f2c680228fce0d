// State, as laid out in libyade.so.
#pragma once
#include "Declare.hpp"

namespace yade {

class State : public Serializable, public Indexable {
public:
    // Blocked degrees of freedom, bits of State::blockedDOFs.
    enum : unsigned { DOF_NONE = 0, DOF_X = 1, DOF_Y = 2, DOF_Z = 4, DOF_RX = 8, DOF_RY = 16, DOF_RZ = 32 };
    static constexpr unsigned DOF_ALL = 63;
    static constexpr unsigned DOF_XYZ = 7;

    Vector3r& pos;          // 32: refers to se3.position
    Quaternionr& ori;       // 40: refers to se3.orientation
    std::mutex updateMutex; // 48
    Se3r se3;               // 88
    Vector3r vel;           // 144 [m/s]
    Real mass;              // 168 [kg]
    Vector3r angVel;        // 176 [rad/s]
    Vector3r angMom;        // 200
    Vector3r inertia;       // 224 [kg m^2]
    Vector3r refPos;        // 248 [m]
    Quaternionr refOri;     // 272
    unsigned blockedDOFs;   // 304
    bool isDamped;          // 308
    Real densityScaling;    // 312

    State(); // libyade: everything zero, identity orientation, isDamped true
    HMSPH_ABI_SERIALIZABLE_SLOTS(State)
    HMSPH_ABI_INDEX_COUNTER_SLOTS
};

} // namespace yade
