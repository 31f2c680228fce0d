// Engine and GlobalEngine, as laid out in libyade.so.
#pragma once
#include "Declare.hpp"

namespace yade {

class Scene;
class TimingDeltas;

struct TimingInfo {
    long nExec = 0;
    unsigned long long nsec = 0;
};

class Engine : public Serializable {
public:
    Scene* scene;                          // 24: set by the scene before every action()
    TimingInfo timingInfo;                 // 32
    shared_ptr<TimingDeltas> timingDeltas; // 48
    bool dead;                             // 64: skipped by the engine loop when true
    int ompThreads;                        // 68: threads for this engine, -1 = all
    std::string label;                     // 72

    Engine(); // libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(Engine)
    virtual bool isActivated(); // slot 14
    virtual void action();      // slot 15
};

class GlobalEngine : public Engine {
public:
    GlobalEngine() = default; // not exported by libyade
    HMSPH_ABI_SERIALIZABLE_SLOTS(GlobalEngine)
};

} // namespace yade
