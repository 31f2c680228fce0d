// The fracturing particle, eqs. 1-8: one particle driven by macro strain increments.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "hmsph/physics/fracturing_particle.hpp"

using namespace hmsph;

namespace {

MaterialParameters werribee() {
    return werribee_clay(80.0);
}

Matrix3 uniaxial(double de) {
    Matrix3 d = Matrix3::Zero();
    d(0, 0) = de;
    return d;
}

Vector3 principal(const Matrix3& s) {
    return Eigen::SelfAdjointEigenSolver<Matrix3>(s).eigenvalues();
}

// Mode I under uniaxial strain (eps_yy = eps_zz = 0) until full fracture.
struct ModeICurve {
    std::vector<double> eps, sig;
    double peak = 0.0, work = 0.0, eps_fracture = 0.0;
    int max_iterations = 0;
    bool fractured = false;
};

ModeICurve mode_i(const MaterialParameters& p, double h, int steps_per_crack = 20000, double strength_factor = 1.0) {
    const FracturingModel model(p);
    const CohesiveLaw law = model.cohesive_law(h);
    const double eps_end =
        strength_factor * p.tensile_strength / model.elasticity().p_wave() + 1.2 * law.critical_jump() / h;
    const double de = eps_end / steps_per_crack;
    ModeICurve c;
    ParticleState s;
    double e = 0.0, sig_prev = 0.0;
    for (int i = 0; i < 2 * steps_per_crack; ++i) {
        const UpdateResult r = model.update(h, uniaxial(de), Matrix3::Zero(), s, strength_factor);
        EXPECT_TRUE(r.converged);
        e += de;
        const double sig = s.stress(0, 0);
        c.work += 0.5 * (sig + sig_prev) * de;
        sig_prev = sig;
        c.eps.push_back(e);
        c.sig.push_back(sig);
        c.peak = std::max(c.peak, sig);
        c.max_iterations = std::max(c.max_iterations, r.iterations);
        if (r.fully_fractured) {
            c.fractured = true;
            c.eps_fracture = e;
            break;
        }
    }
    return c;
}

// Strain at which the softening branch (after the peak) passes sigma.
double strain_at_on_softening(const ModeICurve& c, double sigma) {
    size_t i = 0;
    while (i < c.sig.size() && c.sig[i] < c.peak) ++i;
    for (; i + 1 < c.sig.size(); ++i)
        if (c.sig[i] >= sigma && c.sig[i + 1] < sigma)
            return c.eps[i] + (c.eps[i + 1] - c.eps[i]) * (c.sig[i] - sigma) / (c.sig[i] - c.sig[i + 1]);
    return NAN;
}

double stress_at(const ModeICurve& c, double eps) {
    for (size_t i = 0; i + 1 < c.eps.size(); ++i)
        if (c.eps[i] <= eps && c.eps[i + 1] > eps)
            return c.sig[i] + (c.sig[i + 1] - c.sig[i]) * (eps - c.eps[i]) / (c.eps[i + 1] - c.eps[i]);
    return 0.0;
}

} // namespace

TEST(FracturingParticle, IntactPathIsElasticWithoutNewton) {
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    ParticleState s;
    Matrix3 d;
    d << 1e-4, 2e-4, 0, 2e-4, -3e-4, 1e-4, 0, 1e-4, 5e-5;
    const UpdateResult r = model.update(2e-3, d, Matrix3::Zero(), s);
    EXPECT_TRUE(r.converged);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_FALSE(s.crack.active);
    EXPECT_TRUE(s.stress.isApprox(model.elasticity().stress(d), 1e-14));
}

TEST(FracturingParticle, ModeIPeakEnergyAndSizeEffectAtThreeSizes) {
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    const double m = model.elasticity().p_wave();
    std::vector<double> slopes;
    for (double h : {1e-3, 2e-3, 4e-3}) {
        const ModeICurve c = mode_i(p, h);
        const CohesiveLaw law = model.cohesive_law(h);
        ASSERT_TRUE(c.fractured);
        EXPECT_NEAR(c.peak, p.tensile_strength, 0.005 * p.tensile_strength) << h;
        // Energy per unit crack area = (work per unit volume) x H = G_I.
        EXPECT_NEAR(c.work * h, p.fracture_energy_I, 0.01 * p.fracture_energy_I) << h;
        // Size effect. The jump is smeared over H: eps = sigma/M + u/H with
        // u = u_c (1 - sigma/sigma_t) + const, so the macro softening slope is
        //   d sigma / d eps = 1 / (1/M - u_c / (H sigma_t)),
        // which grows (in magnitude) with H, and the strain at full fracture ~ u_c / H.
        const double e1 = strain_at_on_softening(c, 0.75 * p.tensile_strength);
        const double e2 = strain_at_on_softening(c, 0.25 * p.tensile_strength);
        const double slope = -0.5 * p.tensile_strength / (e2 - e1);
        const double expected = 1.0 / (1.0 / m - law.critical_jump() / (h * p.tensile_strength));
        EXPECT_NEAR(slope, expected, 0.005 * std::abs(expected)) << "H = " << h;
        EXPECT_NEAR(c.eps_fracture, law.critical_jump() / h, 0.01 * law.critical_jump() / h);
        EXPECT_LE(c.max_iterations, 4);
        slopes.push_back(slope);
        std::printf("  H = %g mm: peak %.2f Pa, G = %.5f N/m, softening slope %.4g Pa (analytic %.4g)\n", h * 1e3,
                    c.peak, c.work * h, slope, expected);
    }
    // Quantified: the slopes at H = 1, 2, 4 mm are -1.171e4, -2.404e4, -5.080e4 Pa (Werribee
    // clay at GWC 80 %): each doubling of H multiplies the slope by 2.05 and 2.11, slightly
    // more than 2 because of the bulk term 1/M.
    EXPECT_NEAR(slopes[0], -1.171e4, 0.005e4);
    EXPECT_NEAR(slopes[1] / slopes[0], 2.053, 0.01);
    EXPECT_NEAR(slopes[2] / slopes[1], 2.113, 0.01);
}

TEST(FracturingParticle, StrengthFactorScalesPeakAndEnergyNotTheCriticalJump) {
    // A particle of a scattered clay: strengths and fracture energies times f, so the
    // peak is f sigma_t, the energy per crack area f G_I, and the critical jump u_nc the
    // material's (the softening branch ends at the same jump).
    const MaterialParameters p = werribee();
    const double h = 2e-3;
    const ModeICurve base = mode_i(p, h);
    for (double f : {0.7, 1.4}) {
        const ModeICurve c = mode_i(p, h, 20000, f);
        ASSERT_TRUE(c.fractured);
        EXPECT_NEAR(c.peak, f * p.tensile_strength, 0.005 * f * p.tensile_strength) << f;
        EXPECT_NEAR(c.work * h, f * p.fracture_energy_I, 0.01 * f * p.fracture_energy_I) << f;
        const CohesiveLaw law = FracturingModel(p).cohesive_law(h).strengthened(f);
        EXPECT_DOUBLE_EQ(law.critical_jump_normal(), FracturingModel(p).cohesive_law(h).critical_jump_normal());
        EXPECT_GT(std::abs(c.peak - base.peak), 0.2 * p.tensile_strength);
    }
    ParticleState s;
    EXPECT_THROW(FracturingModel(p).update(h, uniaxial(1e-4), Matrix3::Zero(), s, 0.0), std::invalid_argument);
    EXPECT_THROW(FracturingModel(p).cohesive_law(h).strengthened(-1.0), std::invalid_argument);
}

TEST(FracturingParticle, KappaTimesTenChangesResultsBelowOnePercent) {
    MaterialParameters p = werribee();
    const double h = 2e-3;
    const ModeICurve a = mode_i(p, h);
    p.crack_penalty *= 10.0;
    const ModeICurve b = mode_i(p, h);
    EXPECT_NEAR(b.peak, a.peak, 0.01 * a.peak);
    EXPECT_NEAR(b.work, a.work, 0.01 * a.work);
    EXPECT_NEAR(b.eps_fracture, a.eps_fracture, 0.01 * a.eps_fracture);
    // The whole curve: stress at the same strains, relative to the strength.
    for (double f : {0.1, 0.3, 0.5, 0.7, 0.9}) {
        const double eps = f * a.eps_fracture;
        EXPECT_NEAR(stress_at(b, eps), stress_at(a, eps), 0.01 * p.tensile_strength) << f;
    }
    // Mixed mode path (tension + shear + rotation of principal axes).
    auto mixed = [&](double kappa) {
        MaterialParameters q = werribee();
        q.crack_penalty = kappa;
        const FracturingModel model(q);
        ParticleState s;
        std::vector<Matrix3> out;
        Matrix3 d;
        const double e0 = q.tensile_strength / q.young_modulus;
        for (int i = 0; i < 3000; ++i) {
            const double ang = 0.5 * i / 3000.0;
            d << std::cos(ang), 0.5 * std::sin(ang), 0, 0.5 * std::sin(ang), 0.2, 0, 0, 0, -0.1;
            d *= 0.02 * e0;
            model.update(h, d, Matrix3::Zero(), s);
            if (i % 100 == 0) out.push_back(s.stress);
        }
        return out;
    };
    const auto ma = mixed(1e3), mb = mixed(1e4);
    for (size_t i = 0; i < ma.size(); ++i)
        EXPECT_LT((ma[i] - mb[i]).cwiseAbs().maxCoeff(), 0.01 * p.tensile_strength) << i;
}

TEST(FracturingParticle, ModeIIWithAnExistingCrack) {
    // A crack of normal x sheared by eps_xy: t_n = sigma_xx stays 0, t_s = sigma_xy.
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    const double h = 2e-3;
    const CohesiveLaw law = model.cohesive_law(h);
    ParticleState s;
    initiate_crack(s, Vector3::UnitX(), law.stiffness());
    const double gamma_end = p.cohesion / model.elasticity().shear + 1.2 * law.critical_jump_shear() / h;
    const int n = 20000;
    Matrix3 d = Matrix3::Zero();
    d(0, 1) = d(1, 0) = 0.5 * gamma_end / n;
    double work = 0.0, peak = 0.0, prev = 0.0;
    bool fractured = false;
    for (int i = 0; i < 2 * n && !fractured; ++i) {
        const UpdateResult r = model.update(h, d, Matrix3::Zero(), s);
        ASSERT_TRUE(r.converged);
        const double tau = s.stress(0, 1);
        work += 0.5 * (tau + prev) * 2.0 * d(0, 1);
        prev = tau;
        peak = std::max(peak, tau);
        fractured = r.fully_fractured;
        if (!fractured) {
            EXPECT_NEAR(s.stress(0, 0), 0.0, 1e-9 * p.cohesion);
        }
    }
    EXPECT_TRUE(fractured);
    EXPECT_NEAR(peak, p.cohesion, 0.005 * p.cohesion);
    EXPECT_NEAR(work * h, p.fracture_energy_II, 0.01 * p.fracture_energy_II);
}

TEST(FracturingParticle, UnloadingReloadingFollowsDamagedSecantClosedCycleNoEnergy) {
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    const double h = 2e-3;
    const CohesiveLaw law = model.cohesive_law(h);
    const double m = model.elasticity().p_wave();
    ParticleState s;
    const double de = 1e-6;
    while (s.crack.damage < 0.4) model.update(h, uniaxial(de), Matrix3::Zero(), s);
    const double dmg = s.crack.damage;
    const ParticleState turn = s;
    // Series of the bulk and the damaged crack smeared over H.
    const double k_macro = 1.0 / (1.0 / m + 1.0 / (h * (1.0 - dmg) * law.stiffness()));
    const double sig_star = s.stress(0, 0);
    const double de_cycle = (sig_star + 0.5 * p.tensile_strength) / k_macro; // down to -0.5 sigma_t
    const int n = 200;
    double work = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
        const double step = (pass == 0 ? -de_cycle : de_cycle) / n;
        for (int i = 0; i < n; ++i) {
            const double before = s.stress(0, 0);
            const UpdateResult r = model.update(h, uniaxial(step), Matrix3::Zero(), s);
            ASSERT_TRUE(r.converged);
            work += 0.5 * (before + s.stress(0, 0)) * step;
            EXPECT_NEAR((s.stress(0, 0) - before) / step, k_macro, 1e-6 * k_macro);
            EXPECT_EQ(s.crack.damage, dmg);
            EXPECT_EQ(s.crack.accumulated_plastic_jump, turn.crack.accumulated_plastic_jump);
        }
        if (pass == 0) {
            EXPECT_NEAR(s.stress(0, 0), -0.5 * p.tensile_strength, 1e-6 * p.tensile_strength);
        }
    }
    EXPECT_NEAR(s.stress(0, 0), sig_star, 1e-9 * p.tensile_strength);
    EXPECT_LT((s.crack.jump - turn.crack.jump).norm(), 1e-9 * law.critical_jump());
    EXPECT_NEAR(work, 0.0, 1e-9 * p.tensile_strength * de_cycle); // nothing created
}

TEST(FracturingParticle, RigidRotationKeepsPrincipalStresses) {
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    const double h = 2e-3;
    const Vector3 axis = Vector3(1, -2, 2).normalized();
    const int steps = 2000;
    Matrix3 w;
    w << 0, -axis(2), axis(1), axis(2), 0, -axis(0), -axis(1), axis(0), 0;
    w *= 0.5 * M_PI / steps;
    const Matrix3 rot = Eigen::AngleAxisd(0.5 * M_PI, axis).toRotationMatrix();
    // (a) Intact, stressed below the criterion.
    {
        ParticleState s;
        s.stress << 500, 100, -50, 100, -300, 80, -50, 80, 200;
        const Vector3 e0 = principal(s.stress);
        for (int i = 0; i < steps; ++i) model.update(h, Matrix3::Zero(), w, s);
        EXPECT_LT((principal(s.stress) - e0).cwiseAbs().maxCoeff(), 1e-11 * 500);
        EXPECT_FALSE(s.crack.active);
    }
    // (b) Cracked and partly damaged: the crack turns with the particle, nothing else moves.
    {
        ParticleState s;
        Matrix3 d = Matrix3::Zero();
        d(0, 0) = 1e-5;
        d(1, 1) = 2e-6;
        d(0, 2) = d(2, 0) = 1e-6;
        while (s.crack.damage < 0.2) ASSERT_TRUE(model.update(h, d, Matrix3::Zero(), s).converged);
        const ParticleState start = s;
        const Vector3 e0 = principal(s.stress);
        for (int i = 0; i < steps; ++i) {
            const UpdateResult r = model.update(h, Matrix3::Zero(), w, s);
            ASSERT_TRUE(r.converged);
            EXPECT_LE(r.iterations, 1);
        }
        EXPECT_LT((principal(s.stress) - e0).cwiseAbs().maxCoeff(), 1e-9 * p.tensile_strength);
        EXPECT_LT((s.crack.normal - rot * start.crack.normal).norm(), 1e-6);
        EXPECT_LT((s.stress - rot * start.stress * rot.transpose()).norm(), 1e-5 * p.tensile_strength);
        EXPECT_EQ(s.crack.damage, start.crack.damage);
        EXPECT_LT((s.crack.jump - start.crack.jump).norm(), 1e-12 * model.cohesive_law(h).critical_jump());
        // The frame stays orthonormal.
        EXPECT_LT((s.crack.frame().transpose() * s.crack.frame() - Matrix3::Identity()).norm(), 1e-14);
    }
}

TEST(FracturingParticle, CrackOpensNormalToMajorPrincipalStress) {
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    const double h = 2e-3;
    // Principal direction of the applied strain: n0 = rotation of x by 30 deg about z.
    const double c = std::cos(M_PI / 6), sn = std::sin(M_PI / 6);
    const Vector3 n0(c, sn, 0);
    const Vector3 m0(-sn, c, 0);
    const Matrix3 d = 1e-7 * (n0 * n0.transpose()) - 2e-8 * (m0 * m0.transpose());
    ParticleState s;
    int steps = 0;
    UpdateResult r;
    Vector3 sigma1_before;
    for (; steps < 100000; ++steps) {
        const ParticleState before = s;
        r = model.update(h, d, Matrix3::Zero(), s);
        if (r.crack_initiated) {
            sigma1_before = principal(before.stress);
            break;
        }
    }
    ASSERT_TRUE(r.crack_initiated);
    EXPECT_LE(sigma1_before(2), p.tensile_strength); // not before the criterion
    EXPECT_NEAR(std::abs(s.crack.normal.dot(n0)), 1.0, 1e-12);
    // Initiated this step: at most the step's small plastic increment (M d_eps ~ 0.01 % of
    // sigma_t beyond the peak) has happened.
    EXPECT_LT(s.crack.damage, 1e-4);
    EXPECT_EQ(s.crack.full_fractures, 0);
    // The frame is orthonormal and right-handed.
    EXPECT_LT((s.crack.frame().transpose() * s.crack.frame() - Matrix3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(s.crack.frame().determinant(), 1.0, 1e-14);
    // Traction continuity holds: sigma n = t(u) in the crack frame.
    const CohesiveLaw law = model.cohesive_law(h);
    const CrackLawResult t = law.evaluate(s.crack.jump, s.crack.plastic_jump, s.crack.accumulated_plastic_jump);
    EXPECT_LT((s.crack.frame().transpose() * s.stress * s.crack.normal - t.traction).norm(),
              1e-10 * p.tensile_strength);
    // The normal stays put while the crack lives, although the load direction turns.
    const Vector3 n_fixed = s.crack.normal;
    const Matrix3 d2 = 1e-7 * Matrix3::Identity();
    for (int i = 0; i < 100; ++i) model.update(h, d2, Matrix3::Zero(), s);
    EXPECT_TRUE(s.crack.active);
    EXPECT_EQ(s.crack.normal, n_fixed);
}

TEST(FracturingParticle, ShrinkageCracksAtTheRestrainedStrain) {
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    const auto el = model.elasticity();
    const double h = 2e-3, d_sh = -1e-6; // volumetric shrinkage increment per step
    // (a) Bar: restrained along x, free (zero stress) laterally. sigma_xx = E |eps_sh| / 3.
    // (b) Layer: restrained in x and y, free in z. sigma_xx = E |eps_sh| / (3 (1 - nu)).
    for (int layer = 0; layer < 2; ++layer) {
        ParticleState s;
        double eps_sh = 0.0;
        for (int i = 0; i < 100000; ++i) {
            // Lateral total strains that keep the free stresses zero (elastic, intact).
            Matrix3 dmech = -shrinkage_strain_increment(d_sh); // mechanical = total - eigen
            if (layer == 0) {
                const double lat = -el.lambda * dmech(0, 0) / (2 * el.lambda + 2 * el.shear);
                dmech(1, 1) = dmech(2, 2) = lat;
            } else {
                dmech(2, 2) = -el.lambda * (dmech(0, 0) + dmech(1, 1)) / (el.lambda + 2 * el.shear);
            }
            const UpdateResult r = model.update(h, dmech, Matrix3::Zero(), s);
            eps_sh += d_sh;
            if (r.crack_initiated) break;
        }
        const double expected = layer == 0 ? -3.0 * p.tensile_strength / p.young_modulus
                                           : -3.0 * (1 - p.poisson_ratio) * p.tensile_strength / p.young_modulus;
        EXPECT_NEAR(eps_sh, expected, 1.01 * std::abs(d_sh)) << layer;
        EXPECT_TRUE(s.crack.active);
        if (layer == 0) {
            EXPECT_NEAR(std::abs(s.crack.normal(0)), 1.0, 1e-12);
        }
        if (layer == 1) {
            EXPECT_NEAR(s.crack.normal(2), 0.0, 1e-12);
        }
    }
}

TEST(FracturingParticle, FullFractureResetsTheParticle) {
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    const double h = 2e-3;
    ParticleState s;
    Matrix3 d = Matrix3::Zero();
    d(0, 0) = 2e-5;
    d(1, 1) = 3e-6; // some in-plane tension that must survive the reset
    UpdateResult r;
    double sigma_yy_before = 0.0;
    for (int i = 0; i < 100000; ++i) {
        sigma_yy_before = s.stress(1, 1);
        r = model.update(h, d, Matrix3::Zero(), s);
        ASSERT_TRUE(r.converged);
        if (r.fully_fractured) break;
    }
    ASSERT_TRUE(r.fully_fractured);
    EXPECT_NEAR(std::abs(r.fracture_normal(0)), 1.0, 1e-12);
    EXPECT_GT(r.fracture_jump(0), 0.9 * model.cohesive_law(h).critical_jump());
    EXPECT_FALSE(s.crack.active);
    EXPECT_EQ(s.crack.damage, 0.0);
    EXPECT_TRUE(s.crack.jump.isZero(0.0));
    EXPECT_TRUE(s.crack.plastic_jump.isZero(0.0));
    EXPECT_EQ(s.crack.accumulated_plastic_jump, 0.0);
    EXPECT_EQ(s.crack.full_fractures, 1);
    // Zero traction across the old plane, in-plane stress kept.
    EXPECT_LT((s.stress * r.fracture_normal).norm(), 1e-12 * p.tensile_strength);
    EXPECT_GT(s.stress(1, 1), 0.5 * sigma_yy_before);
    // The particle is intact again and opens a new crack when loaded along y.
    Matrix3 dy = Matrix3::Zero();
    dy(1, 1) = 2e-5;
    bool again = false;
    for (int i = 0; i < 100000 && !again; ++i) {
        r = model.update(h, dy, Matrix3::Zero(), s);
        again = r.fully_fractured;
        if (r.crack_initiated) {
            EXPECT_NEAR(std::abs(s.crack.normal(1)), 1.0, 1e-9);
        }
    }
    EXPECT_TRUE(again);
    EXPECT_EQ(s.crack.full_fractures, 2);
    // Direct call of the reset on a hand-made state.
    ParticleState t;
    t.stress << 3, 1, 2, 1, 4, 0.5, 2, 0.5, 5;
    initiate_crack(t, Vector3(1, 1, 1), 1e10);
    t.crack.damage = 0.7;
    const Vector3 n = t.crack.normal;
    full_fracture_reset(t);
    EXPECT_LT((t.stress * n).norm(), 1e-14);
    EXPECT_LT((t.stress - t.stress.transpose()).norm(), 1e-15);
    EXPECT_EQ(t.crack.full_fractures, 1);
}

TEST(FracturingParticle, InitiationAndFullFractureInOneHugeStep) {
    const MaterialParameters p = werribee();
    const FracturingModel model(p);
    ParticleState s;
    const UpdateResult r = model.update(2e-3, uniaxial(0.5), Matrix3::Zero(), s);
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE(r.crack_initiated);
    EXPECT_TRUE(r.fully_fractured);
    EXPECT_LT(s.stress.col(0).norm(), 1e-10 * p.tensile_strength);
    EXPECT_TRUE(s.stress.allFinite());
}

TEST(FracturingParticle, SideOfTheOldCrackPlane) {
    const Vector3 n = Vector3(1, 1, 0).normalized();
    EXPECT_EQ(fracture_side(Vector3(0.1, 0.0, 0.0), n), 1);
    EXPECT_EQ(fracture_side(Vector3(-0.1, 0.02, 0.0), n), -1);
    EXPECT_EQ(fracture_side(Vector3(0.0, 0.0, 1.0), n), 1); // tie: +n
    EXPECT_EQ(neighbour_side(Vector3(1, 0, 0), n), 1);
    EXPECT_EQ(neighbour_side(Vector3(-1, 0, 0), n), -1);
    EXPECT_EQ(neighbour_side(Vector3(1, -1, 0), n), 0); // in the plane
    // On a lattice neighbourhood the particle joining +n loses exactly the -n half.
    int severed = 0, kept = 0;
    for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
            for (int k = -1; k <= 1; ++k) {
                const Vector3 off(i, j, k);
                if (off.isZero()) continue;
                const bool cut = severs_interaction(off, n, +1);
                EXPECT_EQ(cut, i + j < 0);
                severed += cut;
                kept += !cut;
            }
    EXPECT_EQ(severed, 9);
    EXPECT_EQ(kept, 17);
}

TEST(FracturingParticle, SolverSweepOfRandomIncrements) {
    // >= 1e4 random strain increments (and spins) on intact, cracking and open cracks,
    // several materials and sizes: every solve reaches 1e-10 within 25 iterations.
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> uni(-1.0, 1.0), pos(0.0, 1.0);
    const int particles = 250, steps = 50;
    int updates = 0, cracked = 0, failures = 0, max_it = 0, initiated = 0, fractured = 0;
    std::vector<int> histogram(26, 0);
    for (int k = 0; k < particles; ++k) {
        MaterialParameters p = (k % 2) ? werribee() : rodriguez_disc_material();
        switch (k % 6) {
            case 2:
                p.fracture_energy_II = 0.4 * p.fracture_energy_I;
                break;
            case 3:
                p.fracture_energy_II = 2.5 * p.fracture_energy_I;
                break;
            case 4:
                p.friction_angle_rad = 0.0;
                break;
            case 5:
                p.friction_angle_rad = degrees_to_radians(60.0);
                break;
            default:
                break;
        }
        const FracturingModel model(p);
        const double h = 0.5e-3 * std::pow(8.0, pos(rng)); // 0.5 .. 4 mm
        const double e0 = p.tensile_strength / p.young_modulus;
        Matrix3 drift;
        drift << uni(rng), uni(rng), uni(rng), 0, uni(rng), uni(rng), 0, 0, uni(rng);
        drift = sym(drift + drift.transpose()) + 0.7 * Matrix3::Identity();
        ParticleState s;
        for (int i = 0; i < steps; ++i) {
            Matrix3 noise;
            noise << uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng);
            const double mag = e0 * std::pow(10.0, -2.0 + 2.5 * pos(rng)); // 0.01 .. 3 e0
            const double sign = pos(rng) < 0.8 ? 1.0 : -1.0;               // some unloading
            const Matrix3 d = mag * (sign * drift + 0.5 * sym(noise));
            const Matrix3 w = 0.3 * mag * skw(noise);
            const bool was_cracked = s.crack.active;
            const UpdateResult r = model.update(h, d, w, s);
            ++updates;
            cracked += was_cracked || r.crack_initiated;
            initiated += r.crack_initiated;
            fractured += r.fully_fractured;
            ASSERT_TRUE(s.stress.allFinite());
            ASSERT_TRUE(s.crack.jump.allFinite());
            ASSERT_TRUE(std::isfinite(r.residual));
            ASSERT_TRUE(std::isfinite(s.crack.damage));
            EXPECT_GE(s.crack.damage, 0.0);
            EXPECT_LT(s.crack.damage, 1.0);
            if (!r.converged) {
                ++failures;
                continue;
            }
            EXPECT_LE(r.residual, 1e-10);
            EXPECT_LE(r.iterations, 25);
            max_it = std::max(max_it, r.iterations);
            histogram[std::min(r.iterations, 25)]++;
        }
    }
    std::printf(
        "  %d updates, %d on cracked particles, %d initiations, %d full fractures, "
        "%d failures, max %d iterations\n  iterations histogram:",
        updates, cracked, initiated, fractured, failures, max_it);
    for (int i = 0; i <= max_it; ++i) std::printf(" %d:%d", i, histogram[i]);
    std::printf("\n");
    EXPECT_GE(updates, 10000);
    EXPECT_GE(cracked, 5000);
    EXPECT_GT(fractured, 50);
    EXPECT_EQ(failures, 0);
}

TEST(FracturingParticle, FailureIsReportedAndTheStateStaysFinite) {
    MaterialParameters p = werribee();
    const double h = 2e-3;
    // (a) Iteration cap of 1 on random mixed-mode steps: the steps that need more are
    // reported (after 1 + 1 iterations: the first start and the traction-free restart),
    // and the state is exactly the start-of-step state (zero spin here).
    {
        p.solver_max_iterations = 1;
        const FracturingModel model(p);
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> uni(-1.0, 1.0), pos(0.0, 1.0);
        int failures = 0;
        for (int k = 0; k < 20; ++k) {
            ParticleState s;
            for (int i = 0; i < 50; ++i) {
                Matrix3 d;
                d << uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng);
                d = 3e-3 * pos(rng) * (sym(d) + 0.5 * Matrix3::Identity());
                const ParticleState before = s;
                const UpdateResult r = model.update(h, d, Matrix3::Zero(), s);
                if (r.converged) continue;
                ++failures;
                EXPECT_EQ(r.iterations, 2);
                EXPECT_GT(r.residual, p.solver_tolerance);
                EXPECT_TRUE(std::isfinite(r.residual));
                EXPECT_FALSE(r.crack_initiated);
                EXPECT_FALSE(r.fully_fractured);
                EXPECT_EQ(s.stress, before.stress);
                EXPECT_EQ(s.crack.active, before.crack.active);
                EXPECT_EQ(s.crack.jump, before.crack.jump);
                EXPECT_EQ(s.crack.plastic_jump, before.crack.plastic_jump);
                EXPECT_EQ(s.crack.damage, before.crack.damage);
            }
        }
        EXPECT_GT(failures, 10);
        p.solver_max_iterations = 25;
    }
    // (b) Non-finite input.
    {
        const FracturingModel model(p);
        ParticleState s;
        s.stress(0, 0) = 100.0;
        const ParticleState before = s;
        Matrix3 bad = Matrix3::Zero();
        bad(1, 2) = std::nan("");
        UpdateResult r = model.update(h, bad, Matrix3::Zero(), s);
        EXPECT_FALSE(r.converged);
        EXPECT_TRUE(std::isfinite(r.residual));
        EXPECT_EQ(s.stress, before.stress);
        r = model.update(h, Matrix3::Zero(), Matrix3::Constant(INFINITY), s);
        EXPECT_FALSE(r.converged);
        EXPECT_EQ(s.stress, before.stress);
    }
    // (c) Hostile: particles beyond the snap-back size M u_nc / sigma_t = 39 mm (they break
    // completely in the step that cracks them) and increments up to 50 cracking strains.
    // Nothing non-finite comes out; failures, if any, are reported (none at present).
    {
        const FracturingModel model(p);
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> uni(-1.0, 1.0);
        int failures = 0, n = 0;
        for (double hh : {0.1, 1.0}) {
            for (int k = 0; k < 20; ++k) {
                ParticleState s;
                for (int i = 0; i < 50; ++i) {
                    Matrix3 d;
                    d << uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng), uni(rng);
                    d = (1e-3 * std::pow(10.0, 2 * uni(rng))) * (sym(d) + 0.3 * Matrix3::Identity());
                    const UpdateResult r = model.update(hh, d, 0.1 * skw(d), s);
                    ++n;
                    failures += !r.converged;
                    ASSERT_TRUE(s.stress.allFinite());
                    ASSERT_TRUE(s.crack.jump.allFinite() && s.crack.plastic_jump.allFinite());
                    ASSERT_TRUE(std::isfinite(r.residual));
                }
            }
        }
        std::printf("  hostile sweep: %d updates, %d reported failures\n", n, failures);
        EXPECT_LE(failures, n / 100);
    }
}

TEST(FracturingParticle, BadEffectiveSizeThrows) {
    const FracturingModel model(werribee());
    ParticleState s;
    for (double h : {0.0, -2e-3, std::nan("")}) {
        try {
            model.update(h, Matrix3::Zero(), Matrix3::Zero(), s);
            ADD_FAILURE() << h;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("effective size H"), std::string::npos) << e.what();
        }
    }
    MaterialParameters bad = werribee();
    bad.tensile_strength = -1.0;
    EXPECT_THROW(FracturingModel{bad}, std::invalid_argument);
    EXPECT_THROW(update_particle(bad, 2e-3, Matrix3::Zero(), Matrix3::Zero(), s), std::invalid_argument);
}
