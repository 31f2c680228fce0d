// The cohesive-frictional crack law, eqs. 9-13, at the crack level (jump -> traction).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hmsph/physics/cohesive_law.hpp"

using namespace hmsph;

namespace {

// Drives the crack law along a jump path, committing the plastic state after each step.
struct CrackDriver {
    const CohesiveLaw& law;
    Vector3 up = Vector3::Zero();
    double q = 0.0;
    Vector3 u = Vector3::Zero();
    Vector3 t = Vector3::Zero();
    double work = 0.0; // trapezoidal integral of t . du
    bool broken = false;
    CrackLawResult last;

    explicit CrackDriver(const CohesiveLaw& l) : law(l) {}
    const CrackLawResult& go(const Vector3& u_new) {
        last = law.evaluate(u_new, up, q);
        work += 0.5 * (t + last.traction).dot(u_new - u);
        u = u_new;
        t = last.traction;
        up = last.plastic_jump;
        q = last.accumulated_plastic_jump;
        broken = broken || last.fully_damaged;
        return last;
    }
};

MaterialParameters werribee() {
    return werribee_clay(80.0);
}

// sigma_t tan(phi) = C, so alpha = C and eq. 10 becomes Mohr-Coulomb with slope tan(phi);
// G_I chosen so that u_nc = u_sc.
MaterialParameters alpha_equals_cohesion() {
    MaterialParameters p = werribee();
    p.tensile_strength = p.cohesion / std::tan(p.friction_angle_rad);
    p.fracture_energy_I = p.fracture_energy_II * p.tensile_strength / p.cohesion;
    return p;
}

// |y| of eq. 10 relative to its scale alpha^2 (c^2 + |t|^2).
double yield_residual(const YieldSurface& f, const Vector3& t) {
    const double ts = std::hypot(t(1), t(2));
    const double scale = f.alpha_squared() * (f.cohesion() * f.cohesion() + t.squaredNorm());
    return std::abs(f.eq10(t(0), ts)) / scale;
}

} // namespace

TEST(YieldSurface, InterceptsAndEquation11) {
    const double st = 740.0, c = 600.0, tp = std::tan(M_PI / 6);
    const YieldSurface f(st, c, tp);
    EXPECT_NEAR(f.alpha_squared(), 2 * c * st * tp - st * st * tp * tp, 1e-9 * c * c); // eq. 11
    const double scale = f.alpha_squared() * c * c;
    EXPECT_NEAR(f.eq10(st, 0.0) / scale, 0.0, 1e-14); // t_s = 0 -> t_n = sigma_t F_n
    EXPECT_NEAR(f.eq10(0.0, c) / scale, 0.0, 1e-14);  // t_n = 0 -> t_s = C F_s
    EXPECT_NEAR(f.ray_radius(1.0, 0.0), st, 1e-12 * st);
    EXPECT_NEAR(f.ray_radius(0.0, 1.0), c, 1e-12 * c);
    EXPECT_NEAR(f.shear_strength(0.0), c, 1e-12 * c);
    EXPECT_EQ(f.shear_strength(st), 0.0);
    EXPECT_LT(f.eq10(0.0, 0.0), 0.0);
    // Points found along rays lie on eq. 10.
    for (double ang = 0.0; ang <= 0.5 * M_PI + 1e-12; ang += M_PI / 40) {
        const double r = f.ray_radius(std::cos(ang), std::sin(ang));
        EXPECT_LT(yield_residual(f, Vector3(r * std::cos(ang), r * std::sin(ang), 0.0)), 1e-13);
    }
    // Compression side: S(t_n) lies on eq. 10, grows with compression, and tends to the
    // asymptote t_s = -t_n c tan(phi) / alpha ("Mohr-Coulomb" at large compression).
    double prev = c;
    for (double tn = -100.0; tn > -1e5; tn *= 2) {
        const double s = f.shear_strength(tn);
        EXPECT_GT(s, prev);
        prev = s;
        EXPECT_LT(yield_residual(f, Vector3(tn, s, 0.0)), 1e-12);
    }
    const double slope = c * tp / std::sqrt(f.alpha_squared());
    EXPECT_NEAR(f.shear_strength(-1e7 * c) / (1e7 * c), slope, 1e-6 * slope);
}

TEST(YieldSurface, AdmissibleAgreesWithSignOfEq10) {
    const YieldSurface f(740.0, 740.0, std::tan(M_PI / 6));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> tn(-2000.0, 740.0), ts(0.0, 2500.0);
    int inside = 0;
    for (int i = 0; i < 20000; ++i) {
        const double a = tn(rng), b = ts(rng);
        const bool adm = f.admissible(a, b);
        EXPECT_EQ(adm, f.eq10(a, b) <= 0.0) << a << " " << b;
        EXPECT_EQ(adm, f.normalised(a, b) <= 0.0);
        inside += adm;
    }
    EXPECT_GT(inside, 2000);
    EXPECT_FALSE(f.admissible(741.0, 0.0));
}

TEST(YieldSurface, ZeroFrictionAngleIsNotDegenerate) {
    // Eq. 10 is identically zero for phi = 0; Y = y / tan(phi) is the parabola
    // t_s^2 = c^2 (1 - t_n / s_t).
    const YieldSurface f(740.0, 500.0, 0.0);
    EXPECT_EQ(f.eq10(100.0, 100.0), 0.0);
    EXPECT_NEAR(f.shear_strength(0.0), 500.0, 1e-10);
    EXPECT_NEAR(f.shear_strength(-740.0), 500.0 * std::sqrt(2.0), 1e-10);
    EXPECT_NEAR(f.ray_radius(1.0, 0.0), 740.0, 1e-10);
    EXPECT_GT(f.normalised(800.0, 0.0), 0.0);
    EXPECT_LT(f.normalised(-800.0, 600.0), 0.0);
}

TEST(YieldSurface, NegativeAlphaSquaredIsRegularised) {
    // sigma_t F_n tan(phi) > 2 C F_s makes alpha^2 of eq. 11 negative.
    const double st = 1000.0, c = 200.0, tp = std::tan(M_PI / 6);
    ASSERT_LT(2 * c * st * tp - st * st * tp * tp, 0.0);
    const YieldSurface f(st, c, tp);
    EXPECT_GT(f.alpha_squared(), 0.0);
    EXPECT_NEAR(f.tan_phi(), c / st, 1e-15);
    EXPECT_NEAR(f.ray_radius(1.0, 0.0), st, 1e-9 * st); // both intercepts are kept
    EXPECT_NEAR(f.ray_radius(0.0, 1.0), c, 1e-9 * c);
    // Degenerate strengths never give NaN.
    for (auto [a, b] : {std::pair{0.0, 500.0}, std::pair{500.0, 0.0}, std::pair{0.0, 0.0}, std::pair{1e-300, 1.0}}) {
        const YieldSurface g(a, b, tp);
        EXPECT_TRUE(std::isfinite(g.ray_radius(0.6, 0.8)));
        EXPECT_TRUE(std::isfinite(g.shear_strength(-100.0)));
        EXPECT_TRUE(std::isfinite(g.normalised(10.0, 10.0)));
        EXPECT_GE(g.alpha_squared(), 0.0);
    }
}

TEST(CohesiveLaw, CriticalJumpsStiffnessAndDamage) {
    const MaterialParameters p = werribee();
    const CohesiveLaw law(p, 2e-3);
    EXPECT_DOUBLE_EQ(law.stiffness(), 1e3 * p.young_modulus / 2e-3);
    EXPECT_DOUBLE_EQ(law.critical_jump_normal(), 2 * p.fracture_energy_I / p.tensile_strength);
    EXPECT_DOUBLE_EQ(law.critical_jump_shear(), 2 * p.fracture_energy_II / p.cohesion);
    EXPECT_DOUBLE_EQ(law.critical_jump(), law.critical_jump_normal());
    EXPECT_DOUBLE_EQ(law.damage(0.5 * law.critical_jump()), 0.5);
    EXPECT_DOUBLE_EQ(law.damage(2 * law.critical_jump()), 1.0);
    EXPECT_DOUBLE_EQ(law.softening_normal(0.25 * law.critical_jump_normal()), 0.75); // eq. 12
    EXPECT_EQ(law.softening_shear(2 * law.critical_jump_shear()), 0.0);
    EXPECT_THROW(CohesiveLaw(p, 0.0), std::invalid_argument);
    EXPECT_THROW(CohesiveLaw(p, -1e-3), std::invalid_argument);
    try {
        CohesiveLaw(p, -1e-3);
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("effective size H"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("-0.001"), std::string::npos);
    }
}

TEST(CohesiveLaw, PureModeIPeakAndEnergyAtThreeSizes) {
    const MaterialParameters p = werribee();
    for (double h : {1e-3, 2e-3, 4e-3}) {
        const CohesiveLaw law(p, h);
        CrackDriver d(law);
        const int n = 20000;
        const double u_end = 1.1 * law.critical_jump();
        double peak = 0.0;
        for (int i = 1; i <= n && !d.broken; ++i) {
            d.go(Vector3(u_end * i / n, 0.0, 0.0));
            peak = std::max(peak, d.t(0));
            EXPECT_EQ(d.t(1), 0.0);
            EXPECT_EQ(d.up(1), 0.0);
        }
        EXPECT_TRUE(d.broken);
        EXPECT_NEAR(peak, p.tensile_strength, 0.005 * p.tensile_strength);
        EXPECT_NEAR(d.work, p.fracture_energy_I, 0.01 * p.fracture_energy_I) << "H = " << h;
        // Linear softening: t_n = sigma_t (1 - u_p / u_nc) on the branch.
        EXPECT_NEAR(d.u(0), law.critical_jump(), 0.001 * law.critical_jump());
    }
}

TEST(CohesiveLaw, PureModeIIPeakAndEnergyIn3D) {
    const MaterialParameters p = werribee();
    const CohesiveLaw law(p, 2e-3);
    // Shear along a direction of the crack plane that is not a frame axis: t_s is the norm.
    const Vector3 dir(0.0, std::cos(0.4), std::sin(0.4));
    CrackDriver d(law);
    const int n = 20000;
    const double u_end = 1.1 * law.critical_jump_shear();
    double peak = 0.0;
    for (int i = 1; i <= n && !d.broken; ++i) {
        d.go(u_end * i / n * dir);
        peak = std::max(peak, std::hypot(d.t(1), d.t(2)));
        EXPECT_EQ(d.t(0), 0.0);                                                 // no normal stress,
        EXPECT_EQ(d.up(0), 0.0);                                                // no dilatancy
        EXPECT_NEAR(d.t(1) * dir(2) - d.t(2) * dir(1), 0.0, 1e-9 * p.cohesion); // coaxial
    }
    EXPECT_TRUE(d.broken);
    EXPECT_NEAR(peak, p.cohesion, 0.005 * p.cohesion);
    EXPECT_NEAR(d.work, p.fracture_energy_II, 0.01 * p.fracture_energy_II);
}

TEST(CohesiveLaw, EnergiesStayExactWhenModesSoftenAtDifferentRates) {
    // u_nc != u_sc: F_n and F_s soften at different rates, alpha^2 of eq. 11 would go
    // negative for G_II < G_I; the regularisation keeps both energies.
    for (double ratio : {3.0, 1.0 / 3.0}) {
        MaterialParameters p = werribee();
        p.fracture_energy_II = ratio * p.fracture_energy_I;
        const CohesiveLaw law(p, 2e-3);
        const int n = 40000;
        {
            CrackDriver d(law);
            for (int i = 1; i <= n && !d.broken; ++i) {
                d.go(Vector3(1.2 * law.critical_jump() * i / n, 0.0, 0.0));
                ASSERT_TRUE(d.t.allFinite());
            }
            EXPECT_NEAR(d.work, p.fracture_energy_I, 0.01 * p.fracture_energy_I) << ratio;
        }
        {
            CrackDriver d(law);
            for (int i = 1; i <= n && !d.broken; ++i) {
                d.go(Vector3(0.0, 1.2 * law.critical_jump() * i / n, 0.0));
                ASSERT_TRUE(d.t.allFinite());
            }
            EXPECT_NEAR(d.work, p.fracture_energy_II, 0.01 * p.fracture_energy_II) << ratio;
        }
    }
}

namespace {

// Shear the crack at a constant normal traction t_n = -pressure (the normal jump is
// adjusted each step so that (1 - D) k0 u_n = -pressure). Returns (D, t_s) samples.
std::vector<std::pair<double, double>> shear_under_compression(const CohesiveLaw& law, double pressure, int n) {
    CrackDriver d(law);
    std::vector<std::pair<double, double>> out;
    const double us_end = 1.2 * law.critical_jump();
    for (int i = 1; i <= n; ++i) {
        const double us = us_end * i / n;
        // t_n(u_n) = (1 - D(u_n)) k0 u_n is monotone in u_n: bracket and bisect t_n = -p.
        auto tn = [&](double un) { return law.evaluate(Vector3(un, us, 0.0), d.up, d.q).traction(0); };
        double hi = -pressure / ((1.0 - law.damage(d.q)) * law.stiffness()); // t_n(hi) >= -p
        double lo = 2.0 * hi;
        while (tn(lo) > -pressure && lo > 1e6 * hi) lo *= 2.0;
        if (tn(lo) > -pressure) break; // cannot hold the pressure any more: D -> 1
        for (int k = 0; k < 200 && hi - lo > 1e-15 * std::abs(lo); ++k) {
            const double mid = 0.5 * (lo + hi);
            (tn(mid) > -pressure ? hi : lo) = mid;
        }
        const double un = 0.5 * (lo + hi);
        d.go(Vector3(un, us, 0.0));
        if (d.broken) break;
        EXPECT_NEAR(d.t(0), -pressure, 1e-9 * pressure);
        if (d.last.plastic) out.emplace_back(d.last.damage, d.t(1));
    }
    return out;
}

} // namespace

TEST(CohesiveLaw, ShearUnderCompressionTendsToFriction) {
    // (a) sigma_t tan(phi) = C (alpha = C): eq. 10 is Mohr-Coulomb t_s = C F - t_n tan(phi),
    // so the residual shear tends to -t_n tan(phi).
    {
        const MaterialParameters p = alpha_equals_cohesion();
        const CohesiveLaw law(p, 2e-3);
        const double pressure = 2.0 * p.cohesion;
        const auto path = shear_under_compression(law, pressure, 20000);
        ASSERT_GT(path.size(), 100u);
        const double tp = std::tan(p.friction_angle_rad);
        for (const auto& [dmg, ts] : path) EXPECT_NEAR(ts, (1.0 - dmg) * p.cohesion + tp * pressure, 1e-8 * p.cohesion);
        EXPECT_GT(path.back().first, 0.99);
        EXPECT_NEAR(path.back().second / pressure, tp, 0.01 * tp);
    }
    // (b) Werribee (sigma_t = C, phi = 30 deg): eq. 10's asymptote has the slope
    // C tan(phi) / alpha = 0.637 (not tan 30 = 0.577, see doc/physics.md), and the residual
    // shear tends to it.
    {
        const MaterialParameters p = werribee();
        const CohesiveLaw law(p, 2e-3);
        const double pressure = 2.0 * p.cohesion;
        const auto path = shear_under_compression(law, pressure, 20000);
        ASSERT_GT(path.size(), 100u);
        const double tp = std::tan(p.friction_angle_rad);
        const double alpha = std::sqrt(2 * p.cohesion * p.tensile_strength * tp - std::pow(p.tensile_strength * tp, 2));
        const double slope = p.cohesion * tp / alpha;
        EXPECT_NEAR(slope, 0.637, 0.001);
        // On the path: t_s = (1 - D) S_reduced(t_n / (1 - D)).
        const YieldSurface reduced(law.reduced_strengths(0.0));
        for (const auto& [dmg, ts] : path)
            EXPECT_NEAR(ts, (1 - dmg) * reduced.shear_strength(-pressure / (1 - dmg)), 1e-8 * p.cohesion);
        EXPECT_GT(path.back().first, 0.99);
        EXPECT_NEAR(path.back().second / pressure, slope, 0.01 * slope);
        // The peak under compression is above the cohesion (friction adds strength).
        EXPECT_GT(path.front().second, p.cohesion);
    }
}

TEST(CohesiveLaw, ReturnEndsOnYieldSurfaceForRandomTrials) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> uni(-1.0, 1.0), pos(0.0, 1.0);
    for (double g2_ratio : {1.0, 0.3, 3.0}) {
        MaterialParameters p = werribee();
        p.fracture_energy_II = g2_ratio * p.fracture_energy_I;
        const CohesiveLaw law(p, 2e-3);
        const double uc = law.critical_jump();
        int plastic = 0;
        for (int i = 0; i < 5000; ++i) {
            // A random plastic state and a random trial jump.
            const double q = 0.95 * uc * pos(rng);
            const Vector3 up = q * Vector3(pos(rng), uni(rng), uni(rng)).normalized();
            const Vector3 u = up + 0.3 * uc * Vector3(uni(rng), uni(rng), uni(rng)) * std::pow(pos(rng), 3);
            const CrackLawResult r = law.evaluate(u, up, q);
            ASSERT_TRUE(r.traction.allFinite());
            ASSERT_TRUE(r.tangent.allFinite());
            EXPECT_GE(r.accumulated_plastic_jump, q);
            EXPECT_LE(r.damage, 1.0);
            if (!r.plastic || r.fully_damaged) continue;
            ++plastic;
            const YieldSurface f = law.surface(r.accumulated_plastic_jump);
            const double ts = std::hypot(r.traction(1), r.traction(2));
            // Distance to the surface, |Y| / |dY/dt|, relative to its size (larger intercept):
            // the algebraic value alone is ill-conditioned on the degenerate (floored) surfaces.
            const double size = std::max(f.tensile(), f.cohesion());
            const Vector3 tt(r.traction(0), ts, 0.0);
            EXPECT_LT(std::abs(f.polynomial(tt(0), ts)) / f.gradient(tt).norm(), 1e-10 * size);
            if (g2_ratio == 1.0) {
                EXPECT_LT(yield_residual(f, r.traction), 1e-10); // eq. 10 verbatim
            }
            // Eq. 13: the accumulated plastic jump grew by |du_p|.
            EXPECT_NEAR(r.accumulated_plastic_jump - q, (r.plastic_jump - up).norm(), 1e-12 * uc);
            // Dissipation is non-negative: t . du_p >= 0.
            EXPECT_GE(r.traction.dot(r.plastic_jump - up), -1e-12 * p.tensile_strength * uc);
        }
        EXPECT_GT(plastic, 1000);
    }
}

TEST(CohesiveLaw, TangentMatchesFiniteDifferences) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> uni(-1.0, 1.0), pos(0.0, 1.0);
    for (double g2_ratio : {1.0, 0.5, 2.0}) {
        MaterialParameters p = werribee();
        p.fracture_energy_II = g2_ratio * p.fracture_energy_I;
        const CohesiveLaw law(p, 2e-3);
        const double uc = law.critical_jump();
        int checked = 0;
        for (int i = 0; i < 400; ++i) {
            const double q = 0.5 * uc * pos(rng);
            const Vector3 up = q * Vector3(pos(rng), uni(rng), uni(rng)).normalized();
            // Trials well outside: a plastic increment of 1e-3..1e-1 u_c.
            const Vector3 dir = Vector3(uni(rng), uni(rng), uni(rng)).normalized();
            const Vector3 u = up + uc * (1e-3 + 0.1 * pos(rng)) * dir;
            const CrackLawResult r = law.evaluate(u, up, q);
            if (!r.plastic || r.fully_damaged) continue;
            // Richardson extrapolation of central differences at steps h and h/2 (error O(h^4)):
            // small steps drown in the return's tolerance (1e-14 k0 |e|, growing as 1/step),
            // large ones in the curvature of S(t_n) amplified by k0.
            const double step = 1e-4 * (u - up).norm();
            Matrix3 fd;
            bool same_branch = true;
            for (int a = 0; a < 3; ++a) {
                Vector3 col[2];
                for (int k = 0; k < 2; ++k) {
                    Vector3 du = Vector3::Zero();
                    du(a) = step / (1 + k);
                    const CrackLawResult rp = law.evaluate(u + du, up, q), rm = law.evaluate(u - du, up, q);
                    same_branch = same_branch && rp.plastic && rm.plastic && !rp.fully_damaged && !rm.fully_damaged &&
                                  ((u + du - up)(0) > 0) == ((u - up)(0) > 0) &&
                                  ((u - du - up)(0) > 0) == ((u - up)(0) > 0);
                    col[k] = (rp.traction - rm.traction) / (2 * du(a));
                }
                fd.col(a) = (4.0 * col[1] - col[0]) / 3.0;
            }
            if (!same_branch) continue;
            // Where one strength is exhausted (floored) the tangent is ~1e2 Pa/m, at the level of
            // the finite-difference round-off (eps k0 |e| / step); compare elsewhere only.
            const YieldStrengths rs = law.reduced_strengths(r.accumulated_plastic_jump);
            if (std::min(rs.tensile, rs.cohesion) < 1e-3 * std::max(rs.tensile, rs.cohesion)) continue;
            ++checked;
            EXPECT_LT((r.tangent - fd).norm(), 1e-6 * r.tangent.norm()) << r.tangent << "\n\n" << fd;
        }
        EXPECT_GT(checked, 200);
    }
}

TEST(CohesiveLaw, UnloadingReloadingFollowsDamagedSecantAndCreatesNoEnergy) {
    const MaterialParameters p = werribee();
    const CohesiveLaw law(p, 2e-3);
    const double uc = law.critical_jump();
    for (const Vector3& dir : {Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(0.6, 0.8, 0).eval()}) {
        CrackDriver d(law);
        const int n = 4000;
        for (int i = 1; i <= n; ++i) d.go(0.4 * uc * i / n * dir); // load to D ~ 0.4
        const double dmg = d.last.damage;
        ASSERT_GT(dmg, 0.3);
        const Vector3 u_star = d.u, t_star = d.t, up_star = d.up;
        const double q_star = d.q, w_star = d.work;
        // Unload through zero traction into compression/reverse shear, then reload.
        const Vector3 u_lo = up_star - 0.9 * (u_star - up_star); // t = -0.9 t*: elastic
        const double k_sec = (1.0 - dmg) * law.stiffness();
        for (int pass = 0; pass < 2; ++pass) {
            const Vector3 from = pass == 0 ? u_star : u_lo, to = pass == 0 ? u_lo : u_star;
            for (int i = 1; i <= 100; ++i) {
                const Vector3 u_prev = d.u, t_prev = d.t;
                d.go(from + (to - from) * (i / 100.0));
                EXPECT_FALSE(d.last.plastic);
                // Secant stiffness (1 - D) k0 of eq. 9, the same along every component.
                EXPECT_LT((d.t - t_prev - k_sec * (d.u - u_prev)).norm(), 1e-6 * k_sec * (d.u - u_prev).norm());
                EXPECT_EQ(d.q, q_star);
                EXPECT_EQ(d.last.damage, dmg);
            }
        }
        EXPECT_LT((d.t - t_star).norm(), 1e-9 * t_star.norm());
        // Closed cycle: no work done, nothing created.
        EXPECT_NEAR(d.work - w_star, 0.0, 1e-9 * w_star);
        // Beyond the turning point softening resumes on the monotonic envelope.
        CrackDriver mono(law);
        for (int i = 1; i <= 5000; ++i) mono.go(0.5 * uc * i / 5000 * dir);
        for (int i = 1; i <= 1000; ++i) d.go(u_star + (0.5 * uc * dir - u_star) * (i / 1000.0));
        EXPECT_LT((d.t - mono.t).norm(), 1e-6 * mono.t.norm());
    }
}
