// SphVtkRecorder: the SPH particles' fields as a VTK time series for ParaView.
#pragma once
#include "FracturingSph.hpp"
#include <hmsph/yade/Engine.hpp>

namespace yade {

class SphVtkRecorder : public GlobalEngine {
public:
    std::string fileName = "hmsph-"; // prefix of the files: <fileName><iter>.vtu and <fileName>series.pvd
    int iterPeriod = 100;            // write every iterPeriod iterations (0: never by iteration)
    Real virtPeriod = 0;             // write every virtPeriod of simulated time [s] (0: never by time)
    bool boundary = false;           // include the virtual boundary particles
    long nDone = 0;                  // files written (read-only)
    std::vector<long> iters;         // iterations written, for the .pvd index
    std::vector<Real> times;         // their times [s]
    Real lastTime = -1;              // time of the last file [s]

    HMSPH_CLASS(
        SphVtkRecorder, GlobalEngine,
        "Writes the SPH particles (points, VTK's XML unstructured-grid format, through Debian's VTK library) every "
        "iterPeriod iterations or virtPeriod of time, and keeps <fileName>series.pvd, a time series ParaView opens "
        "directly. Point data: id, boundary, damage, maxDamage, cracked, crackActive, fullFractures, crackNormal, "
        "lastFractureNormal, crackOpening [m], jump [m], stress [Pa] (tensor), vonMises [Pa], pressure [Pa], "
        "velocity [m/s], displacement [m], shrinkage, rho [kg/m^3], waterContent [-], radius [m]. Call write() to write now.")
    template <class V>
    static void attributes(V& v) {
        v(&SphVtkRecorder::fileName, "fileName",
          "Prefix of the output files (may include a directory, created if needed).");
        v(&SphVtkRecorder::iterPeriod, "iterPeriod", "Write every iterPeriod iterations; 0 to not write by iteration.");
        v(&SphVtkRecorder::virtPeriod, "virtPeriod",
          "Write every virtPeriod of simulated time [s]; 0 to not write by time.");
        v(&SphVtkRecorder::boundary, "boundary", "Whether to include the virtual boundary particles.");
        v(&SphVtkRecorder::nDone, "nDone", "Number of files written.", hmsph::reg::ReadOnly);
        v(&SphVtkRecorder::iters, "iters", "Iterations of the files written.", hmsph::reg::ReadOnly);
        v(&SphVtkRecorder::times, "times", "Simulated times of the files written [s].", hmsph::reg::ReadOnly);
        v(&SphVtkRecorder::lastTime, "lastTime", "Simulated time of the last file [s].", hmsph::reg::ReadOnly);
    }
    void postLoad();
    void action() override;
    // Writes the current state now; returns the file name.
    std::string write();
    template <class C>
    static void pyExtras(C& cls) {
        cls.def(
            "write",
            +[](SphVtkRecorder& r) {
                r.scene = Omega::instance().getScene().get();
                return r.write();
            },
            "Write the current state now; returns the file's name.");
    }

private:
    void writeIndex() const;
};

} // namespace yade
