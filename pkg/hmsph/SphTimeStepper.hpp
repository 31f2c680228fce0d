// SphTimeStepper: the CFL time step of the SPH particles.
#pragma once
#include "FracturingSph.hpp"
#include <hmsph/yade/Engine.hpp>

namespace yade {

class SphTimeStepper : public GlobalEngine {
public:
    Real courant = 0.3;  // CFL number [-]
    int period = 10;     // iterations between updates
    Real dtMax = 0;      // upper bound on dt, 0 = none [s]
    Real computedDt = 0; // last value set (read-only) [s]

    HMSPH_CLASS(SphTimeStepper, GlobalEngine,
                "Sets O.dt = courant x min_i h_i / (c_p,i + |v|max) over the SPH particles every `period` iterations "
                "(c_p the p-wave speed of the particle's material at its current density, h its smoothing length). "
                "Works with NewtonIntegrator's local damping for quasi-static runs.")
    template <class V>
    static void attributes(V& v) {
        v(&SphTimeStepper::courant, "courant", "CFL number C in dt = C h / (c_p + |v|max) [-], in (0, 1].");
        v(&SphTimeStepper::period, "period", "Iterations between two updates of the time step (>= 1).");
        v(&SphTimeStepper::dtMax, "dtMax", "Largest time step allowed [s]; 0 for no bound.");
        v(&SphTimeStepper::computedDt, "computedDt", "Time step set at the last update [s].", hmsph::reg::ReadOnly);
    }
    void postLoad();
    void action() override;
    // The CFL time step of the scene's SPH particles now (0 if there are none).
    Real stableDt() const;
    template <class C>
    static void pyExtras(C& cls) {
        cls.def(
            "stableDt",
            +[](SphTimeStepper& t) {
                t.scene = Omega::instance().getScene().get();
                return t.stableDt();
            },
            "The CFL time step of the current scene's SPH particles [s].");
    }
};

} // namespace yade
