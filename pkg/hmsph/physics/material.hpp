// Material parameters of a fracturing SPH particle (doc/physics.md sections 2, 3 and 6).
// SI units: Pa, m, N/m; the friction angle is stored in RADIANS.
#pragma once

namespace hmsph {

struct MaterialParameters {
    double young_modulus = 0.0;      ///< E [Pa]
    double poisson_ratio = 0.0;      ///< nu [-], in (-1, 0.5)
    double tensile_strength = 0.0;   ///< sigma_t^0 [Pa] (eq. 10)
    double cohesion = 0.0;           ///< C^0 [Pa] (eq. 10)
    double friction_angle_rad = 0.0; ///< phi [rad], in [0, pi/2) (eq. 10-11)
    double fracture_energy_I = 0.0;  ///< G_I [N/m]: u_nc = 2 G_I / sigma_t^0
    double fracture_energy_II = 0.0; ///< G_II [N/m]: u_sc = 2 G_II / C^0
    double crack_penalty = 1e3;      ///< kappa [-]: k_n0 = k_s0 = kappa E / H (eq. 9)
    double solver_tolerance = 1e-10; ///< traction continuity (eq. 5): |sigma n - t| /
                                     ///< max(|sigma_tr n|, |t|, sigma_t^0)
    int solver_max_iterations = 25;  ///< Newton iteration cap per particle update

    /// Throws std::invalid_argument naming the parameter and its value if any is out of
    /// range: E, sigma_t, C, G_I, G_II, kappa, tolerance not positive (and finite);
    /// nu outside (-1, 0.5); phi outside [0, 90) degrees; max iterations < 1.
    void validate() const;
};

double degrees_to_radians(double degrees);
double radians_to_degrees(double radians);

/// Werribee clay at gravimetric water content gwc [%] (the paper's eqs. 10a-c):
/// E = 1256 exp(-0.1029 gwc) MPa, G_I = 3063 exp(-0.1469 gwc) N/m,
/// sigma_t = 5331.9 exp(-0.111 gwc) kPa; C = sigma_t, G_II = G_I, phi = 30 deg, nu = 0.3.
MaterialParameters werribee_clay(double gwc_percent);

/// The disc material of Rodriguez et al. (2007): E = 4 MPa, nu = 0.2, sigma_t = 4 kPa,
/// G_I = 0.4 N/m; and, as the paper gives nothing more, C = sigma_t, G_II = G_I,
/// phi = 30 deg (doc/physics.md section 6.2).
MaterialParameters rodriguez_disc_material();

/// Water content of the Werribee samples as prepared [%] (a slurry), and the specific
/// gravity of their solids [-]: the default clay of FracturingSphMat.
constexpr double kWerribeeSampleGwc = 80.0;
constexpr double kWerribeeSolidsGravity = 2.7;
constexpr double kWaterDensity = 1000.0; ///< [kg/m^3]

/// Density of a saturated slurry of gravimetric water content gwc [%] whose solids have
/// specific gravity gs [kg/m^3]: rho_w (1 + w) / (w + 1/gs), w = gwc / 100. Throws
/// std::invalid_argument for gwc < 0 or gs <= 0 (non-finite included).
double slurry_density(double gwc_percent, double solids_gravity = kWerribeeSolidsGravity);

} // namespace hmsph
