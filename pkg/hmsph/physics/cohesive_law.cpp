#include "hmsph/physics/cohesive_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hmsph {

// ---------------------------------------------------------------------------------------
// Regularised strengths
// ---------------------------------------------------------------------------------------

YieldStrengths regularise_strengths(double tensile, double cohesion, double tan_phi, double d_tensile,
                                    double d_cohesion) {
    YieldStrengths s;
    s.tensile = tensile > 0.0 ? tensile : 0.0;
    s.cohesion = cohesion > 0.0 ? cohesion : 0.0;
    s.d_tensile = tensile > 0.0 ? d_tensile : 0.0;
    s.d_cohesion = cohesion > 0.0 ? d_cohesion : 0.0;
    const double m = std::max(s.tensile, s.cohesion);
    if (!(m > 0.0)) { // fully softened in both modes: the zero surface
        s = YieldStrengths{};
        return s;
    }
    const double dm = (s.tensile >= s.cohesion) ? s.d_tensile : s.d_cohesion;
    if (s.tensile < kStrengthFloor * m) {
        s.tensile = kStrengthFloor * m;
        s.d_tensile = kStrengthFloor * dm;
    }
    if (s.cohesion < kStrengthFloor * m) {
        s.cohesion = kStrengthFloor * m;
        s.d_cohesion = kStrengthFloor * dm;
    }
    if (tan_phi * s.tensile > s.cohesion) { // a > c: keep alpha^2 = a (2c - a) >= a c
        s.tan_phi = s.cohesion / s.tensile;
        s.d_tan_phi = (s.d_cohesion * s.tensile - s.cohesion * s.d_tensile) / (s.tensile * s.tensile);
    } else {
        s.tan_phi = tan_phi;
        s.d_tan_phi = 0.0;
    }
    return s;
}

// ---------------------------------------------------------------------------------------
// Yield surface, eqs. 10-11
// ---------------------------------------------------------------------------------------

YieldSurface::YieldSurface(double tensile, double cohesion, double tan_phi)
    : YieldSurface(regularise_strengths(tensile, cohesion, tan_phi)) {}

YieldSurface::YieldSurface(const YieldStrengths& s)
    : st_(s.tensile), c_(s.cohesion), tp_(s.tan_phi), p_(s.tensile * (2.0 * s.cohesion - s.tensile * s.tan_phi)) {}

double YieldSurface::eq10(double t_n, double t_s) const {
    const double a = st_ * tp_;
    const double lhs = c_ * (c_ - a);
    const double rhs = c_ * (c_ - t_n * tp_);
    return lhs * lhs + t_s * t_s * alpha_squared() - rhs * rhs;
}

double YieldSurface::polynomial(double t_n, double t_s) const {
    return p_ * t_s * t_s - c_ * c_ * (st_ - t_n) * (2.0 * c_ - tp_ * (t_n + st_));
}

double YieldSurface::normalised(double t_n, double t_s) const {
    if (!(p_ > 0.0)) return t_s * t_s + std::max(t_n, 0.0) * std::max(t_n, 0.0);
    return polynomial(t_n, t_s) / p_;
}

double YieldSurface::shear_strength(double t_n) const {
    if (!(p_ > 0.0) || t_n >= st_) return 0.0;
    const double g = c_ * c_ * (st_ - t_n) * (2.0 * c_ - tp_ * (t_n + st_)) / p_;
    return g > 0.0 ? std::sqrt(g) : 0.0;
}

double YieldSurface::ray_radius(double d_n, double d_s) const {
    if (!(p_ > 0.0)) return 0.0;
    // Y(rho d) = A rho^2 + B rho - c^2 P with A = P d_s^2 - c^2 tan(phi) d_n^2, B = 2 c^3 d_n;
    // its discriminant is 4 c^2 [c^2 (c - a)^2 d_n^2 + P^2 d_s^2] >= 0, and the smaller
    // positive root, in cancellation-free form, is
    const double a = st_ * tp_;
    const double root = std::sqrt(c_ * c_ * (c_ - a) * (c_ - a) * d_n * d_n + p_ * p_ * d_s * d_s);
    const double den = c_ * c_ * d_n + root;
    return den > 0.0 ? c_ * p_ / den : 0.0;
}

bool YieldSurface::admissible(double t_n, double t_s) const {
    if (t_n > 0.0) {
        const double r = std::hypot(t_n, t_s);
        return r <= ray_radius(t_n / r, t_s / r);
    }
    return t_s <= shear_strength(t_n);
}

Vector3 YieldSurface::gradient(const Vector3& t) const {
    return Vector3(2.0 * c_ * c_ * (c_ - tp_ * t(0)), 2.0 * p_ * t(1), 2.0 * p_ * t(2));
}

double YieldSurface::strength_rate(const Vector3& t, const YieldStrengths& s) const {
    const double tn = t(0);
    const double ts2 = t(1) * t(1) + t(2) * t(2);
    const double y_st = 2.0 * (c_ - tp_ * st_) * (ts2 - c_ * c_);
    const double y_c = 2.0 * st_ * ts2 - 2.0 * c_ * (st_ - tn) * (3.0 * c_ - tp_ * (tn + st_));
    const double y_tp = -st_ * st_ * ts2 + c_ * c_ * (st_ * st_ - tn * tn);
    return y_st * s.d_tensile + y_c * s.d_cohesion + y_tp * s.d_tan_phi;
}

// ---------------------------------------------------------------------------------------
// Cohesive law, eqs. 9, 12, 13
// ---------------------------------------------------------------------------------------

namespace {

void check_effective_size(double h) {
    if (!(h > 0.0) || !std::isfinite(h)) {
        std::ostringstream msg;
        msg << "effective size H must be positive, got " << h << " m";
        throw std::invalid_argument(msg.str());
    }
}

} // namespace

CohesiveLaw::CohesiveLaw(const MaterialParameters& p, double effective_size) {
    p.validate();
    check_effective_size(effective_size);
    h_ = effective_size;
    penalty_young_ = p.crack_penalty * p.young_modulus;
    k0_ = penalty_young_ / effective_size;
    st0_ = p.tensile_strength;
    c0_ = p.cohesion;
    tan_phi_ = std::tan(p.friction_angle_rad);
    unc_ = 2.0 * p.fracture_energy_I / p.tensile_strength;
    usc_ = 2.0 * p.fracture_energy_II / p.cohesion;
    uc_ = std::max(unc_, usc_);
}

CohesiveLaw CohesiveLaw::resized(double effective_size) const {
    check_effective_size(effective_size);
    CohesiveLaw law = *this;
    law.h_ = effective_size;
    law.k0_ = penalty_young_ / effective_size;
    return law;
}

CohesiveLaw CohesiveLaw::strengthened(double factor) const {
    if (!(factor > 0.0) || !std::isfinite(factor)) {
        std::ostringstream msg;
        msg << "CohesiveLaw::strengthened: the strength factor must be positive, got " << factor;
        throw std::invalid_argument(msg.str());
    }
    CohesiveLaw law = *this;
    law.st0_ *= factor;
    law.c0_ *= factor;
    return law;
}

double CohesiveLaw::damage(double up) const {
    return std::min(1.0, std::max(up, 0.0) / uc_);
}

double CohesiveLaw::softening_normal(double up) const {
    return std::max(0.0, 1.0 - std::max(up, 0.0) / unc_);
}

double CohesiveLaw::softening_shear(double up) const {
    return std::max(0.0, 1.0 - std::max(up, 0.0) / usc_);
}

YieldSurface CohesiveLaw::surface(double up) const {
    return YieldSurface(st0_ * softening_normal(up), c0_ * softening_shear(up), tan_phi_);
}

namespace {

// F(u^p) / (1 - D(u^p)) for F = 1 - u^p/u_crit and D = u^p/u_c (u_crit <= u_c), and its
// derivative. Finite on [0, u_c]: 1 when u_crit == u_c, else it reaches 0 at u_crit.
inline void reduced_ratio(double up, double u_crit, double u_c, double& ratio, double& rate) {
    if (u_crit >= u_c) {
        ratio = 1.0;
        rate = 0.0;
        return;
    }
    const double num = 1.0 - up / u_crit;
    if (num <= 0.0) {
        ratio = 0.0;
        rate = 0.0;
        return;
    }
    const double den = 1.0 - up / u_c; // > 1 - u_crit/u_c > 0 here
    ratio = num / den;
    rate = (1.0 / u_c - 1.0 / u_crit) / (den * den);
}

} // namespace

YieldStrengths CohesiveLaw::reduced_strengths(double up) const {
    const double q = std::min(std::max(up, 0.0), uc_);
    double rn, drn, rs, drs;
    reduced_ratio(q, unc_, uc_, rn, drn);
    reduced_ratio(q, usc_, uc_, rs, drs);
    return regularise_strengths(st0_ * rn, c0_ * rs, tan_phi_, st0_ * drn, c0_ * drs);
}

CrackLawResult CohesiveLaw::evaluate(const Vector3& u, const Vector3& up_n, double q_n) const {
    CrackLawResult r;
    const double q0 = std::min(std::max(q_n, 0.0), uc_);
    r.plastic_jump = up_n;
    r.accumulated_plastic_jump = q0;
    if (q0 >= uc_) { // already fully damaged: no traction whatever the jump
        r.damage = 1.0;
        r.fully_damaged = true;
        return r;
    }
    const Vector3 e = u - up_n; // elastic trial jump
    const double d0 = q0 / uc_;
    const double es = std::hypot(e(1), e(2));
    const bool opening = e(0) > 0.0;
    double len;                  // |e| (opening) or |e_s| (closed): the length the flow can consume
    Vector3 m = Vector3::Zero(); // flow direction, fixed over the step
    if (opening) {
        len = e.norm();
        m = e / len;
    } else {
        len = es;
        if (es > 0.0) m = Vector3(0.0, e(1) / es, e(2) / es);
    }
    const double m_s = std::hypot(m(1), m(2));
    const double tn_closed = k0_ * e(0); // normal traction / (1 - D) when closed (fixed)
    auto strength = [&](const YieldSurface& f) {
        return opening ? f.ray_radius(m(0), m_s) : f.shear_strength(tn_closed);
    };

    // Elastic predictor on the reduced surface: t/(1-D) = k0 e.
    const YieldStrengths s0 = reduced_strengths(q0);
    const YieldSurface f0(s0);
    const double r0 = strength(f0);
    if (k0_ * len <= r0) {
        r.traction = ((1.0 - d0) * k0_) * e;
        r.tangent = ((1.0 - d0) * k0_) * Matrix3::Identity();
        r.damage = d0;
        return r;
    }
    r.plastic = true;

    // Plastic corrector: find the plastic increment x in [0, min(len, u_c - q0)] with
    //   phi(x) = k0 (len - x) - R(q0 + x) = 0,
    // R the strength of the reduced surface along the (fixed) return direction.
    const double x_full = uc_ - q0; // the increment that brings D to 1
    double x;
    if (unc_ == usc_) {
        // F_n = F_s = 1 - D: the reduced strengths do not change with q, phi is linear and
        // its root is closed-form. (Every material of the paper: sigma_t = C, G_I = G_II.)
        x = len - r0 / k0_;
    } else {
        auto phi = [&](double xx) { return k0_ * (len - xx) - strength(YieldSurface(reduced_strengths(q0 + xx))); };
        const double hi = std::min(len, x_full);
        const double f_hi = phi(hi);
        if (hi >= x_full && f_hi >= 0.0) {
            x = x_full; // still outside at D = 1
        } else {
            // Illinois (modified regula falsi) on the bracket [0, hi], phi(0) > 0 > phi(hi).
            double a = 0.0, fa = k0_ * len - r0, b = hi, fb = f_hi;
            x = b;
            const double tol = 1e-14 * k0_ * len;
            int side = 0;
            for (int it = 0; it < 200; ++it) {
                x = (a * fb - b * fa) / (fb - fa);
                if (!(x > a && x < b)) x = 0.5 * (a + b);
                const double fx = phi(x);
                if (std::abs(fx) <= tol || (b - a) <= 4.0 * std::numeric_limits<double>::epsilon() * b) break;
                if (fx > 0.0) {
                    a = x;
                    fa = fx;
                    if (side == 1) fb *= 0.5;
                    side = 1;
                } else {
                    b = x;
                    fb = fx;
                    if (side == -1) fa *= 0.5;
                    side = -1;
                }
            }
        }
    }
    if (x >= x_full) { // still outside at D = 1: full damage in this step
        r.fully_damaged = true;
        r.damage = 1.0;
        r.accumulated_plastic_jump = uc_;
        r.plastic_jump = up_n + x_full * m;
        return r;
    }

    const double q = q0 + x;
    const double dmg = q / uc_;
    const YieldStrengths s = (unc_ == usc_) ? s0 : reduced_strengths(q);
    const YieldSurface f(s);
    const Vector3 t_red = k0_ * (e - x * m); // t / (1 - D), on the reduced surface
    r.traction = (1.0 - dmg) * t_red;
    r.plastic_jump = up_n + x * m;
    r.accumulated_plastic_jump = q;
    r.damage = dmg;

    // Consistent tangent dt/du by implicit differentiation of Y(t_red, s(q)) = 0:
    //   t_red = k0 (e - x m(e)),  N = I - x dm/de,  dx = w . de,
    //   w = k0 N^T g / (k0 g.m - dY/dq),  g = dY/dt,
    //   dt/du = (1 - D) k0 (N - m w^T) - t_red w^T / u_c.
    Matrix3 n_mat = Matrix3::Identity();
    if (len > 0.0) {
        if (opening) {
            n_mat -= (x / len) * (Matrix3::Identity() - m * m.transpose());
        } else {
            const Eigen::Matrix2d ms = Eigen::Vector2d(m(1), m(2)) * Eigen::Vector2d(m(1), m(2)).transpose();
            n_mat.block<2, 2>(1, 1) -= (x / len) * (Eigen::Matrix2d::Identity() - ms);
        }
    }
    const Vector3 g = f.gradient(t_red);
    const double den = k0_ * g.dot(m) - f.strength_rate(t_red, s);
    Vector3 w = Vector3::Zero();
    if (den > 1e-12 * k0_ * g.norm()) w = (k0_ / den) * (n_mat.transpose() * g);
    r.tangent = ((1.0 - dmg) * k0_) * (n_mat - m * w.transpose()) - (1.0 / uc_) * t_red * w.transpose();
    return r;
}

} // namespace hmsph
