// Moisture transport in SPH particles (doc/physics.md, section 5): the water content w
// (gravimetric: mass of water over mass of solids, 0.8 = 80 % GWC) diffuses as
//     dw/dt = div(D(w) grad w),
// discretised with the SPH second-derivative form of Brookshaw (1985) and Cleary &
// Monaghan (1999), written pair by pair so that it conserves water exactly:
//     Q_ij = - K_ij (w_i - w_j),   K_ij = rho_d V_i V_j (D_i + D_j)/2 F_ij / (n_i + n_j)/2,
//     F_ij = 2 |r_ij . grad_i W_ij| / (r_ij^2 + 0.01 h^2)              [1/m^5],
// Q_ij the water mass flowing into particle i from j per unit time [kg/s] (Q_ji = -Q_ij),
// rho_d the dry density, V the particle volumes, D the diffusivity [m^2/s]. The
// normalisation n_i = 1/3 sum_j V_j F_ij |r_ij|^2 / 2 is 1 for the continuous kernel; on
// a particle lattice it is not (0.985 for the cubic spline at h = 1.3 dx), and dividing by
// it makes the operator exact for quadratic fields in a full support, so that the error
// falls as dx^2 at a fixed h/dx. The water content of particle i then changes at
//     dw_i/dt = sum_j Q_ij / m_s,i,   m_s,i = rho_d,i V_i (its mass of solids).
// Plain C++17; no YADE type. Units: SI, water contents as fractions.
#pragma once
#include "hmsph/physics/types.hpp"

#include <string>
#include <vector>

namespace hmsph {

/// A diffusivity law D(w) [m^2/s].
struct DiffusivityLaw {
    enum class Form {
        Constant,    ///< D = value
        Exponential, ///< D = value exp(exponent (w - reference))
        Table,       ///< D linear between the points (water[k], table[k]); water increasing
    };
    Form form = Form::Constant;
    double value = 1e-8;    ///< D at the reference water content [m^2/s]
    double exponent = 0;    ///< exponential form: d ln D / dw [-]
    double reference = 0.8; ///< exponential form: the water content where D = value [-]
    std::vector<double> water, table;

    /// Throws std::invalid_argument naming the field: value not positive and finite, a
    /// table with fewer than two points, water contents not increasing, a D not positive.
    void validate() const;
    /// D(w) [m^2/s]. The table form refuses w outside its range (std::out_of_range).
    double at(double w) const;
    /// The range of w the law is defined on: the table's, or (-inf, inf).
    double lowest() const;
    double highest() const;
    /// "constant", "exponential" or "table"; the inverse throws std::invalid_argument.
    static Form parse(const std::string& name);
};

/// F_ij of the pair [1/m^5]: 2 |r_ij . grad_i W_ij| / (r^2 + 0.01 h^2); zero at r = 0.
double diffusion_pair_factor(const Vector3& r_ij, const Vector3& grad_i_W, double h);

/// A pair of the diffusion operator. Two-sided: water flows between particles i and j.
/// One-sided (image): j is the value source of a mirror image of a real particle across a
/// sealed wall (its water content and normalisation are j's); only i changes.
struct DiffusionPair {
    int i = 0, j = 0;
    double weight = 0; ///< V_i V_j F_ij [m] (the image's volume for a one-sided pair)
    bool oneSided = false;
};

/// The normalisation n_i of every particle from its pairs: n_i = sum_j V_j F_ij r_ij^2 / 6,
/// given, per pair, V_i V_j F_ij r_ij^2 / 6 in `moment` (the caller knows r). Particles
/// without pairs get 1.
std::vector<double> diffusion_normalisation(const std::vector<DiffusionPair>& pairs, const std::vector<double>& moment,
                                            const std::vector<double>& volume);

/// The water-mass rates [kg/s] of every particle from the pairs: rate_i = sum_j Q_ij.
/// w, diffusivity (D(w_i)), dryDensity and norm (n_i) are per particle; `rate` is
/// overwritten (resized to w.size()). Pairs are summed in their order: the result does not
/// depend on anything else.
void diffusion_rates(const std::vector<DiffusionPair>& pairs, const std::vector<double>& w,
                     const std::vector<double>& diffusivity, const std::vector<double>& dryDensity,
                     const std::vector<double>& norm, std::vector<double>& rate);

/// The largest explicit step [s] for which every particle's new water content is a convex
/// combination of the old ones (no new extremum, so w stays within the laws' range),
/// times `fraction` (<= 1): fraction x min_i m_s,i / (sum_j K_ij + extra_i), extra_i a
/// further conductance of particle i [kg/s] (an exchange law at its surface). Infinite
/// without pairs or conductances.
double diffusion_stable_step(const std::vector<DiffusionPair>& pairs, const std::vector<double>& diffusivity,
                             const std::vector<double>& dryDensity, const std::vector<double>& norm,
                             const std::vector<double>& solidMass, const std::vector<double>& extra, double fraction);

/// Volumetric shrinkage strain (negative = shrinkage) of a clay at water content w:
/// coefficient x (max(w, limit) - reference). Above the shrinkage limit a saturated clay
/// loses the volume of the water it loses, coefficient = rho_d / rho_w; below it the
/// volume stays (air enters the pores).
struct ShrinkageLaw {
    double coefficient = 0; ///< volumetric strain per unit water content [-]
    double limit = 0;       ///< shrinkage limit w_SL [-]
    double reference = 0.8; ///< water content of zero strain [-]
    double strain(double w) const;
};

/// A property's factor at water content w: exp(exponent (w - reference)).
double water_content_factor(double exponent, double w, double reference);

} // namespace hmsph
