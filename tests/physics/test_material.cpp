// Material parameters: validation messages and the presets.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "hmsph/physics/material.hpp"

using namespace hmsph;

namespace {

void expect_invalid(const MaterialParameters& p, const std::string& name, const std::string& value) {
    try {
        p.validate();
        ADD_FAILURE() << "no exception for " << name << " = " << value;
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(name), std::string::npos) << what;
        EXPECT_NE(what.find(value), std::string::npos) << what;
    }
}

} // namespace

TEST(Material, WerribeePresetAtEightyPercent) {
    const MaterialParameters p = werribee_clay(80.0);
    EXPECT_NO_THROW(p.validate());
    EXPECT_NEAR(p.young_modulus, 0.334e6, 0.005e6);   // about 0.33 MPa at 80 %
    EXPECT_NEAR(p.fracture_energy_I, 0.0241, 0.0005); // about 0.024 N/m
    EXPECT_NEAR(p.tensile_strength, 742.0, 2.0);      // about 0.74 kPa
    EXPECT_EQ(p.cohesion, p.tensile_strength);
    EXPECT_EQ(p.fracture_energy_II, p.fracture_energy_I);
    EXPECT_NEAR(p.friction_angle_rad, M_PI / 6, 1e-15);
    EXPECT_EQ(p.poisson_ratio, 0.3);
    // Characteristic length E G_I / sigma_t^2 about 15 mm.
    EXPECT_NEAR(p.young_modulus * p.fracture_energy_I / (p.tensile_strength * p.tensile_strength), 0.0146, 0.0005);
}

TEST(Material, DiscPreset) {
    const MaterialParameters p = rodriguez_disc_material();
    EXPECT_NO_THROW(p.validate());
    EXPECT_EQ(p.young_modulus, 4e6);
    EXPECT_EQ(p.tensile_strength, 4e3);
    EXPECT_EQ(p.fracture_energy_I, 0.4);
    EXPECT_EQ(p.poisson_ratio, 0.2);
}

TEST(Material, EveryBadParameterIsNamedWithItsValue) {
    const MaterialParameters good = werribee_clay(80.0);
    struct Case {
        std::function<void(MaterialParameters&)> spoil;
        std::string name, value;
    };
    const Case cases[] = {
        {[](auto& p) { p.young_modulus = 0.0; }, "young_modulus", "= 0"},
        {[](auto& p) { p.young_modulus = -5.0; }, "young_modulus", "-5"},
        {[](auto& p) { p.poisson_ratio = 0.5; }, "poisson_ratio", "0.5"},
        {[](auto& p) { p.poisson_ratio = -1.0; }, "poisson_ratio", "-1"},
        {[](auto& p) { p.poisson_ratio = 0.61; }, "poisson_ratio", "0.61"},
        {[](auto& p) { p.tensile_strength = 0.0; }, "tensile_strength", "= 0"},
        {[](auto& p) { p.tensile_strength = -740.0; }, "tensile_strength", "-740"},
        {[](auto& p) { p.cohesion = -1.5; }, "cohesion", "-1.5"},
        {[](auto& p) { p.fracture_energy_I = 0.0; }, "fracture_energy_I", "= 0"},
        {[](auto& p) { p.fracture_energy_II = -0.024; }, "fracture_energy_II", "-0.024"},
        {[](auto& p) { p.friction_angle_rad = degrees_to_radians(90.0); }, "friction_angle_rad", "90 deg"},
        {[](auto& p) { p.friction_angle_rad = degrees_to_radians(-5.0); }, "friction_angle_rad", "-5 deg"},
        {[](auto& p) { p.friction_angle_rad = 2.0; }, "friction_angle_rad", "114.59"},
        {[](auto& p) { p.crack_penalty = 0.0; }, "crack_penalty", "= 0"},
        {[](auto& p) { p.solver_tolerance = -1e-10; }, "solver_tolerance", "-1e-10"},
        {[](auto& p) { p.solver_max_iterations = 0; }, "solver_max_iterations", "= 0"},
        {[](auto& p) { p.young_modulus = std::nan(""); }, "young_modulus", "nan"},
    };
    for (const auto& c : cases) {
        MaterialParameters p = good;
        c.spoil(p);
        expect_invalid(p, c.name, c.value);
    }
    // The edges that are allowed.
    MaterialParameters p = good;
    p.friction_angle_rad = 0.0;
    EXPECT_NO_THROW(p.validate());
    p.friction_angle_rad = degrees_to_radians(89.9);
    EXPECT_NO_THROW(p.validate());
    p.poisson_ratio = -0.99;
    EXPECT_NO_THROW(p.validate());
    EXPECT_THROW(werribee_clay(-1.0), std::invalid_argument);
}

TEST(Material, SlurryDensityOfASaturatedMix) {
    // rho_w (1 + w) / (w + 1/Gs): at w = 0.8, Gs = 2.7, 1800 / (0.8 + 0.37037) = 1537.97 kg/m^3.
    EXPECT_NEAR(slurry_density(80.0), 1537.97, 0.01);
    EXPECT_NEAR(slurry_density(80.0, 2.7), 1800.0 / (0.8 + 1.0 / 2.7), 1e-9);
    EXPECT_DOUBLE_EQ(slurry_density(0.0, 2.65), 2650.0); // dry solids
    // Water only in the limit: tends to 1000 kg/m^3 as w grows.
    EXPECT_NEAR(slurry_density(1e9), 1000.0, 0.01);
    EXPECT_THROW(slurry_density(-1.0), std::invalid_argument);
    EXPECT_THROW(slurry_density(80.0, 0.0), std::invalid_argument);
    EXPECT_THROW(slurry_density(NAN), std::invalid_argument);
}
