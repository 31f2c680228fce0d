// The cohesive-frictional crack law of the paper, eqs. 9-13 (doc/physics.md section 3), in the crack frame
// (one normal and two shear components), with its stress-return algorithm.
// See doc/physics.md for the derivation of every choice made here.
//
// Crack frame: jump u = (u_n, u_s1, u_s2), traction t = (t_n, t_s1, t_s2); t_s = |(t_s1,
// t_s2)|. Tension and opening are positive.
#pragma once

#include "hmsph/physics/material.hpp"
#include "hmsph/physics/types.hpp"

namespace hmsph {

/// Relative floor applied to the current strengths so that eq. 10 never degenerates:
/// s_t, c >= kStrengthFloor * max(s_t, c).
constexpr double kStrengthFloor = 1e-6;

/// Strengths entering eq. 10 after regularisation, and their rates with respect to the
/// accumulated plastic jump (used by the consistent tangent).
struct YieldStrengths {
    double tensile = 0.0;                                      ///< s_t = sigma_t^0 F_n (or its reduced form) [Pa]
    double cohesion = 0.0;                                     ///< c = C^0 F_s [Pa]
    double tan_phi = 0.0;                                      ///< tan(phi) actually used: min(tan phi, c / s_t) [-]
    double d_tensile = 0.0, d_cohesion = 0.0, d_tan_phi = 0.0; ///< d/du^p [Pa/m], [1/m]
};

/// Regularisation of eq. 10 (doc/physics.md, "Degenerate cases of eq. 10"):
/// 1. floor: s_t, c >= kStrengthFloor max(s_t, c);
/// 2. alpha^2 >= 0: the hyperbola of eq. 10 passes through (s_t, 0) and (0, c) only
///    while a = s_t tan(phi) <= c; beyond that (alpha^2 < 0 when a > 2c) it has no
///    branch through both points. We use tan_phi_eff = min(tan phi, c / s_t), which keeps
///    both intercepts (so G_I and G_II stay exact) and lowers the friction instead.
/// The rates (d_*) are carried through the same rules.
YieldStrengths regularise_strengths(double tensile, double cohesion, double tan_phi, double d_tensile = 0.0,
                                    double d_cohesion = 0.0);

/// The yield surface of eqs. 10-11 for given current strengths.
/// Internally it uses the polynomial Y = y / tan(phi), which is eq. 10 with the common
/// factor tan(phi) removed (so phi = 0 is not degenerate):
///   Y = P t_s^2 - c^2 (s_t - t_n)(2c - tan(phi) (t_n + s_t)),  P = s_t (2c - s_t tan phi),
///   alpha^2 = tan(phi) P.
class YieldSurface {
public:
    /// Applies regularise_strengths.
    YieldSurface(double tensile, double cohesion, double tan_phi);
    explicit YieldSurface(const YieldStrengths& s);

    double tensile() const { return st_; }
    double cohesion() const { return c_; }
    double tan_phi() const { return tp_; }
    /// alpha^2 of eq. 11 with the regularised strengths (>= 0).
    double alpha_squared() const { return tp_ * p_; }

    /// y of eq. 10 as written in the paper [Pa^4].
    double eq10(double t_n, double t_s) const;
    /// Y = y / tan(phi) [Pa^3].
    double polynomial(double t_n, double t_s) const;
    /// y / alpha^2 = t_s^2 - S(t_n)^2 [Pa^2]: <= 0 inside (for t_n <= s_t).
    double normalised(double t_n, double t_s) const;
    /// Shear strength S(t_n): the t_s >= 0 on the surface at normal traction t_n <= s_t;
    /// 0 for t_n >= s_t.
    double shear_strength(double t_n) const;
    /// Distance from the origin to the surface along the unit direction (d_n, d_s) of the
    /// traction plane, d_n >= 0 (tension half), d_s >= 0. Closed-form root of Y = 0.
    double ray_radius(double d_n, double d_s) const;
    /// Inside or on the surface (tension: |t| <= ray radius; compression: t_s <= S(t_n)).
    bool admissible(double t_n, double t_s) const;

    /// dY/dt in the crack frame, for a traction vector (t_n, t_s1, t_s2).
    Vector3 gradient(const Vector3& t) const;
    /// dY/d(s_t, c, tan_phi) . (rates), i.e. the rate of Y with u^p at fixed traction.
    double strength_rate(const Vector3& t, const YieldStrengths& s) const;

private:
    double st_, c_, tp_, p_;
};

/// What one evaluation of the crack law returns.
struct CrackLawResult {
    Vector3 traction = Vector3::Zero();     ///< t (eq. 9) [Pa]
    Matrix3 tangent = Matrix3::Zero();      ///< consistent tangent dt/du [Pa/m]
    Vector3 plastic_jump = Vector3::Zero(); ///< u^p after the step [m]
    double accumulated_plastic_jump = 0.0;  ///< u^p scalar of eqs. 12-13 [m]
    double damage = 0.0;                    ///< D [-]
    bool plastic = false;                   ///< the return mapping was active
    bool fully_damaged = false;             ///< D reached 1 (t = 0)
};

/// Eqs. 9-13 for a particle of effective size H.
///   t = (1 - D) K0 (u - u^p), K0 = k0 I, k0 = kappa E / H               (eq. 9)
///   F_n = 1 - u^p/u_nc, F_s = 1 - u^p/u_sc (clamped at 0)               (eq. 12)
///   du^p = |du^p_vec|                                                   (eq. 13)
///   u_nc = 2 G_I / sigma_t, u_sc = 2 G_II / C, u_c = max(u_nc, u_sc)
///   D = u^p / u_c (linear damage)
/// Plastic flow (non-associated): du^p_vec = du^p m with m = t / |t| when t_n > 0
/// (opening: along the traction) and m = (0, t_s / |t_s|) when t_n <= 0 (pure slip, no
/// dilatancy). The return is backward Euler; the traction ends exactly on eq. 10.
class CohesiveLaw {
public:
    /// Validates the parameters and H > 0 (std::invalid_argument).
    CohesiveLaw(const MaterialParameters& material, double effective_size);

    /// The same law for another effective size (only k0 changes); throws for H <= 0.
    CohesiveLaw resized(double effective_size) const;

    /// The same law with strengths and fracture energies times `factor` (a particle's
    /// scatter of strength): sigma_t^0, C^0, G_I, G_II scale together, so the critical
    /// jumps u_nc, u_sc and k0 stay. Throws std::invalid_argument unless factor > 0.
    CohesiveLaw strengthened(double factor) const;

    double effective_size() const { return h_; }         ///< H [m]
    double stiffness() const { return k0_; }             ///< k0 = kappa E / H [Pa/m]
    double tensile_strength() const { return st0_; }     ///< sigma_t^0 [Pa]
    double cohesion() const { return c0_; }              ///< C^0 [Pa]
    double tan_phi() const { return tan_phi_; }          ///< tan(phi) [-]
    double critical_jump_normal() const { return unc_; } ///< u_nc = 2 G_I / sigma_t [m]
    double critical_jump_shear() const { return usc_; }  ///< u_sc = 2 G_II / C [m]
    double critical_jump() const { return uc_; }         ///< u_c = max(u_nc, u_sc) [m]

    double damage(double up) const;           ///< D(u^p) = min(1, u^p / u_c)
    double softening_normal(double up) const; ///< F_n of eq. 12, >= 0
    double softening_shear(double up) const;  ///< F_s of eq. 12, >= 0

    /// Eq. 10 with the current strengths sigma_t^0 F_n, C^0 F_s (actual tractions).
    YieldSurface surface(double up) const;
    /// The same surface divided by (1 - D): strengths sigma_t^0 F_n/(1-D), C^0 F_s/(1-D),
    /// finite up to D = 1. The return mapping works on it with t / (1 - D) = k0 (u - u^p).
    YieldStrengths reduced_strengths(double up) const;

    /// Traction for a total jump u, given the plastic state at the start of the step
    /// (plastic jump vector and accumulated plastic jump). Pure: no state is kept.
    CrackLawResult evaluate(const Vector3& jump, const Vector3& plastic_jump, double accumulated_plastic_jump) const;

private:
    double h_, k0_, st0_, c0_, tan_phi_, unc_, usc_, uc_;
    double penalty_young_; // kappa E
};

} // namespace hmsph
