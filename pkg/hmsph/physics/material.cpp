#include "hmsph/physics/material.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hmsph {

namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const char* name, double value, const char* unit, const char* rule) {
    std::ostringstream msg;
    msg << "MaterialParameters." << name << " = " << value << unit << ": " << rule;
    throw std::invalid_argument(msg.str());
}

void positive(const char* name, double value, const char* unit) {
    if (!(value > 0.0) || !std::isfinite(value)) fail(name, value, unit, "must be positive");
}

} // namespace

double degrees_to_radians(double degrees) {
    return degrees * kPi / 180.0;
}
double radians_to_degrees(double radians) {
    return radians * 180.0 / kPi;
}

void MaterialParameters::validate() const {
    positive("young_modulus", young_modulus, " Pa");
    if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
        fail("poisson_ratio", poisson_ratio, "", "must lie in (-1, 0.5)");
    positive("tensile_strength", tensile_strength, " Pa");
    positive("cohesion", cohesion, " Pa");
    const double phi_deg = radians_to_degrees(friction_angle_rad);
    if (!(phi_deg >= 0.0 && phi_deg < 90.0)) {
        std::ostringstream msg;
        msg << "MaterialParameters.friction_angle_rad = " << friction_angle_rad << " rad (" << phi_deg
            << " deg): must lie in [0, 90) degrees";
        throw std::invalid_argument(msg.str());
    }
    positive("fracture_energy_I", fracture_energy_I, " N/m");
    positive("fracture_energy_II", fracture_energy_II, " N/m");
    positive("crack_penalty", crack_penalty, "");
    positive("solver_tolerance", solver_tolerance, "");
    if (solver_max_iterations < 1) fail("solver_max_iterations", solver_max_iterations, "", "must be at least 1");
}

MaterialParameters werribee_clay(double gwc) {
    if (!std::isfinite(gwc) || gwc < 0.0) {
        std::ostringstream msg;
        msg << "werribee_clay: gravimetric water content gwc = " << gwc << " % must be non-negative";
        throw std::invalid_argument(msg.str());
    }
    MaterialParameters p;
    p.young_modulus = 1256e6 * std::exp(-0.1029 * gwc);
    p.poisson_ratio = 0.3;
    p.tensile_strength = 5331.9e3 * std::exp(-0.111 * gwc);
    p.cohesion = p.tensile_strength;
    p.friction_angle_rad = degrees_to_radians(30.0);
    p.fracture_energy_I = 3063.0 * std::exp(-0.1469 * gwc);
    p.fracture_energy_II = p.fracture_energy_I;
    return p;
}

MaterialParameters rodriguez_disc_material() {
    MaterialParameters p;
    p.young_modulus = 4e6;
    p.poisson_ratio = 0.2;
    p.tensile_strength = 4e3;
    p.cohesion = p.tensile_strength;
    p.friction_angle_rad = degrees_to_radians(30.0);
    p.fracture_energy_I = 0.4;
    p.fracture_energy_II = p.fracture_energy_I;
    return p;
}

double slurry_density(double gwc, double gs) {
    if (!std::isfinite(gwc) || gwc < 0.0 || !std::isfinite(gs) || !(gs > 0.0)) {
        std::ostringstream msg;
        msg << "slurry_density: gwc = " << gwc << " % must be non-negative and gs = " << gs << " positive";
        throw std::invalid_argument(msg.str());
    }
    const double w = gwc / 100.0;
    return kWaterDensity * (1 + w) / (w + 1 / gs);
}

} // namespace hmsph
