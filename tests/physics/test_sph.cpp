// SPH pair helpers: momentum pair term, artificial stress and viscosity, time step.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "hmsph/physics/elasticity.hpp"
#include "hmsph/physics/kernels.hpp"
#include "hmsph/physics/sph.hpp"

using namespace hmsph;

namespace {

Matrix3 random_sym(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Matrix3 a;
    for (int i = 0; i < 9; ++i) a(i) = u(rng);
    return scale * sym(a);
}

} // namespace

TEST(PairForce, EqualAndOppositeBitForBit) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 1.5);
    const Kernel w(KernelType::WendlandC2, 1.3e-3);
    for (int k = 0; k < 2000; ++k) {
        const double mi = 1e-6 * pos(rng), mj = 1e-6 * pos(rng);
        const double ri = 1540 * pos(rng), rj = 1540 * pos(rng);
        const Matrix3 si = random_sym(rng, 800), sj = random_sym(rng, 800);
        const Matrix3 ai = artificial_stress(si, ri, 0.3), aj = artificial_stress(sj, rj, 0.3);
        const Vector3 xi(u(rng), u(rng), u(rng)), xj = xi + 1.2e-3 * Vector3(u(rng), u(rng), u(rng));
        const Vector3 vi(u(rng), u(rng), u(rng)), vj(u(rng), u(rng), u(rng));
        const double ci = 17 * pos(rng), cj = 17 * pos(rng);
        const double fn = artificial_stress_factor(w.value((xi - xj).norm()), w.value(1e-3), 2.55);
        const double pij = monaghan_viscosity(xi - xj, vi - vj, 1.3e-3, ci, cj, ri, rj, 1.0, 1.0);
        const double pji = monaghan_viscosity(xj - xi, vj - vi, 1.3e-3, cj, ci, rj, ri, 1.0, 1.0);
        ASSERT_EQ(pij, pji);
        const Vector3 fij = pair_force(mi, mj, ri, rj, si, sj, ai, aj, fn, pij, w.gradient(xi - xj));
        const Vector3 fji = pair_force(mj, mi, rj, ri, sj, si, aj, ai, fn, pji, w.gradient(xj - xi));
        for (int a = 0; a < 3; ++a) ASSERT_EQ(fji(a), -fij(a));
    }
}

TEST(PairForce, MomentumOfACloudIsConservedAndUniformStressIsInEquilibrium) {
    // Lattice with a uniform stress: interior particles feel no net force (the symmetric
    // pair sum cancels); the total force on the cloud is zero to round-off.
    const double dx = 1e-3, rho = 1540, m = rho * dx * dx * dx;
    const Kernel w(KernelType::CubicSpline, 1.3 * dx);
    std::vector<Vector3> x;
    for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j)
            for (int k = 0; k < 7; ++k) x.emplace_back(i * dx, j * dx, k * dx);
    Matrix3 sigma;
    sigma << 500, 100, 0, 100, -200, 50, 0, 50, 300;
    std::vector<Vector3> f(x.size(), Vector3::Zero());
    for (size_t i = 0; i < x.size(); ++i)
        for (size_t j = i + 1; j < x.size(); ++j) {
            const Vector3 r = x[i] - x[j];
            if (r.norm() >= w.support_radius()) continue;
            const Vector3 fij =
                pair_force(m, m, rho, rho, sigma, sigma, Matrix3::Zero(), Matrix3::Zero(), 0.0, 0.0, w.gradient(r));
            f[i] += fij;
            f[j] -= fij;
        }
    Vector3 total = Vector3::Zero();
    double scale = 0.0;
    for (const auto& fi : f) {
        total += fi;
        scale = std::max(scale, fi.norm());
    }
    EXPECT_GT(scale, 0.0); // surface particles are pulled by the boundary traction
    EXPECT_LT(total.norm(), 1e-13 * scale);
    const size_t centre = 3 * 49 + 3 * 7 + 3;
    EXPECT_LT(f[centre].norm(), 1e-12 * scale);
    // A free-surface particle of a body in tension is pulled into the body (nothing outside
    // balances the tension): the particle on the face x = 0 feels +x.
    const size_t face = 0 * 49 + 3 * 7 + 3;
    EXPECT_GT(f[face](0), 0.0);
}

TEST(PairForce, TermsEnterWithTheDocumentedSigns) {
    const Vector3 g(-1.0, 0.0, 0.0); // grad_i W_ij for j at +x of i
    const double m = 2.0, rho = 1.0;
    Matrix3 s = Matrix3::Zero();
    s(0, 0) = 3.0;
    // Stress term: m_i m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2) g.
    const Vector3 f_tension = pair_force(m, m, rho, rho, s, s, Matrix3::Zero(), Matrix3::Zero(), 0, 0, g);
    EXPECT_DOUBLE_EQ(f_tension(0), m * m * 6.0 * g(0));
    // Viscosity acts as a pressure: -Pi I.
    const Vector3 f_visc =
        pair_force(m, m, rho, rho, Matrix3::Zero(), Matrix3::Zero(), Matrix3::Zero(), Matrix3::Zero(), 0, 0.5, g);
    EXPECT_DOUBLE_EQ(f_visc(0), -m * m * 0.5 * g(0));
    // Artificial stress enters as (R_i + R_j) f^n.
    Matrix3 r = Matrix3::Zero();
    r(0, 0) = -1.0;
    const Vector3 f_art = pair_force(m, m, rho, rho, Matrix3::Zero(), Matrix3::Zero(), r, r, 0.25, 0, g);
    EXPECT_DOUBLE_EQ(f_art(0), m * m * (-2.0 * 0.25) * g(0));
}

TEST(ArtificialStress, TensilePrincipalComponentsOnly) {
    const Matrix3 rot = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
    const Vector3 principal(800.0, -300.0, 150.0);
    const Matrix3 sigma = rot * principal.asDiagonal() * rot.transpose();
    const double rho = 1540.0, eps = 0.3;
    const Matrix3 r = artificial_stress(sigma, rho, eps);
    const Vector3 expected(-eps * 800.0 / (rho * rho), 0.0, -eps * 150.0 / (rho * rho));
    const Matrix3 r_expected = rot * expected.asDiagonal() * rot.transpose();
    EXPECT_LT((r - r_expected).norm(), 1e-12 * r_expected.norm());
    EXPECT_TRUE(artificial_stress(-(sigma * sigma), rho, eps).isZero(0.0)); // negative definite
    Matrix3 comp = Matrix3::Zero();
    comp.diagonal() << -1, -2, -3;
    EXPECT_TRUE(artificial_stress(comp, rho, eps).isZero(0.0));
    EXPECT_DOUBLE_EQ(artificial_stress_factor(0.5, 1.0, 3.0), 0.125);
}

TEST(ArtificialViscosity, OnlyOnApproachAndDissipative) {
    const double h = 1.3e-3;
    const Vector3 x_ij(1e-3, 0, 0);
    // Receding: zero.
    EXPECT_EQ(monaghan_viscosity(x_ij, Vector3(0.1, 0, 0), h, 17, 17, 1540, 1540, 1, 1), 0.0);
    EXPECT_EQ(monaghan_viscosity(x_ij, Vector3(0, 0.1, 0), h, 17, 17, 1540, 1540, 1, 1), 0.0);
    // Approaching: the formula.
    const Vector3 v_ij(-0.1, 0.02, 0);
    const double mu = h * v_ij.dot(x_ij) / (x_ij.squaredNorm() + 0.01 * h * h);
    const double expected = (-1.0 * 17.0 * mu + 2.0 * mu * mu) / 1540.0;
    EXPECT_NEAR(monaghan_viscosity(x_ij, v_ij, h, 16, 18, 1500, 1580, 1.0, 2.0), expected, 1e-15);
    EXPECT_GT(expected, 0.0);
    // Dissipative: the viscous pair force does negative work on the relative motion.
    const Kernel w(KernelType::CubicSpline, h);
    const double pi = monaghan_viscosity(x_ij, v_ij, h, 17, 17, 1540, 1540, 1, 1);
    const Vector3 f = pair_force(1e-6, 1e-6, 1540, 1540, Matrix3::Zero(), Matrix3::Zero(), Matrix3::Zero(),
                                 Matrix3::Zero(), 0, pi, w.gradient(x_ij));
    EXPECT_LT(f.dot(v_ij), 0.0);
}

TEST(TimeStep, CflOfWerribeeClay) {
    const double cp = p_wave_speed(0.33e6, 0.3, 1540.0);
    EXPECT_NEAR(cp, std::sqrt(p_wave_modulus(0.33e6, 0.3) / 1540.0), 1e-12);
    EXPECT_NEAR(cp, 17.0, 0.1); // about 17 m/s
    const double dt = cfl_time_step(0.3, 1.3 * 2e-3, cp, 0.0);
    EXPECT_NEAR(dt, 0.3 * 2.6e-3 / cp, 1e-18);
    EXPECT_NEAR(dt, 4.6e-5, 0.1e-5); // about 4e-5 s at 2 mm
    EXPECT_LT(cfl_time_step(0.3, 2.6e-3, cp, 5.0), dt);
    EXPECT_THROW(cfl_time_step(0.0, 1e-3, cp, 0), std::invalid_argument);
    EXPECT_THROW(cfl_time_step(0.3, 0.0, cp, 0), std::invalid_argument);
    EXPECT_THROW(cfl_time_step(0.3, 1e-3, 0.0, 0), std::invalid_argument);
    EXPECT_THROW(cfl_time_step(0.3, 1e-3, cp, -1.0), std::invalid_argument);
    EXPECT_THROW(p_wave_speed(0.33e6, 0.3, 0.0), std::invalid_argument);
    try {
        cfl_time_step(0.3, -1e-3, cp, 0);
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("smoothing length h"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("-0.001"), std::string::npos);
    }
}

TEST(CorrectedPairForce, EqualAndOppositeBitForBitAndPlainFormWithoutCorrection) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 1.5);
    const Kernel w(KernelType::CubicSpline, 1.3e-3);
    for (int k = 0; k < 2000; ++k) {
        const double mi = 1e-6 * pos(rng), mj = 1e-6 * pos(rng), rho = 1540;
        const double Vi = mi / rho, Vj = mj / rho;
        const Matrix3 si = random_sym(rng, 800), sj = random_sym(rng, 800);
        Matrix3 bi = Matrix3::Identity() + 0.2 * random_sym(rng, 1.0),
                bj = Matrix3::Identity() + 0.2 * random_sym(rng, 1.0);
        const Matrix3 ai = artificial_stress(si, rho, 0.3), aj = artificial_stress(sj, rho, 0.3);
        const Vector3 g = w.gradient(1e-3 * Vector3(u(rng), u(rng), u(rng)));
        const Vector3 gij = bi * g, gji = bj * (-g); // Bonet-Lok weights of the pair
        const Vector3 fij = corrected_pair_force(mi, mj, Vi, Vj, si, sj, gij, gji, ai, aj, 0.3, 2.0, g);
        const Vector3 fji = corrected_pair_force(mj, mi, Vj, Vi, sj, si, gji, gij, aj, ai, 0.3, 2.0, -g);
        for (int a = 0; a < 3; ++a) ASSERT_EQ(fji(a), -fij(a));
        // B = I, equal densities: the plain symmetric form, to round-off
        const Vector3 plain = pair_force(mi, mj, rho, rho, si, sj, ai, aj, 0.3, 2.0, g);
        const Vector3 uncorrected = corrected_pair_force(mi, mj, Vi, Vj, si, sj, g, -g, ai, aj, 0.3, 2.0, g);
        ASSERT_LT((plain - uncorrected).norm(), 1e-12 * plain.norm());
    }
}

TEST(CorrectedPairForce, WorkOfTheForcesIsMinusTheStressPowerOfTheCorrectedGradient) {
    // On a jittered cloud with random stresses and velocities: sum_k F_k . v_k equals
    // -sum_i V_i sigma_i : L_i, L_i the corrected velocity gradient (exact to round-off),
    // with the Bonet-Lok weights and with the second-order weights.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double dx = 1e-3, rho = 1540, V = dx * dx * dx, m = rho * V;
    const Kernel w(KernelType::CubicSpline, 1.3 * dx);
    std::vector<Vector3> x, v;
    std::vector<Matrix3> sigma;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 4; ++k) {
                x.emplace_back(dx * (i + 0.1 * u(rng)), dx * (j + 0.1 * u(rng)), dx * (k + 0.1 * u(rng)));
                v.emplace_back(u(rng), u(rng), u(rng));
                sigma.push_back(random_sym(rng, 1000));
            }
    const size_t n = x.size();
    for (bool second_order : {false, true}) {
        std::vector<Matrix3> B(n);
        std::vector<Matrix39> R(n);
        for (size_t i = 0; i < n; ++i) {
            Matrix3 M = Matrix3::Zero();
            Matrix9 A = Matrix9::Zero();
            for (size_t j = 0; j < n; ++j) {
                if (j == i) continue;
                M += gradient_moment_term(V, x[j] - x[i], w.gradient(x[i] - x[j]));
                A += quadratic_moment_term(V, w.gradient(x[i] - x[j]), x[j] - x[i]);
            }
            B[i] = correction_matrix(M);
            if (second_order) {
                ASSERT_TRUE(quadratic_correction_rows(A, w.smoothing_length(), R[i]));
            }
        }
        // the weight of neighbour j in particle i's gradient
        auto weight = [&](size_t i, size_t j) -> Vector3 {
            const Vector3 g = w.gradient(x[i] - x[j]);
            return second_order ? quadratic_gradient(R[i], g, x[j] - x[i]) : Vector3(B[i] * g);
        };
        double power = 0, work = 0, scale = 0;
        for (size_t i = 0; i < n; ++i) {
            Matrix3 L = Matrix3::Zero();
            for (size_t j = 0; j < n; ++j)
                if (j != i) L += velocity_gradient_term(V, v[j] - v[i], weight(i, j));
            power += V * (sigma[i].cwiseProduct(L)).sum();
            for (size_t j = 0; j < n; ++j) {
                if (j == i) continue;
                const Vector3 f = corrected_pair_force(m, m, V, V, sigma[i], sigma[j], weight(i, j), weight(j, i),
                                                       Matrix3::Zero(), Matrix3::Zero(), 0, 0, w.gradient(x[i] - x[j]));
                work += f.dot(v[i]);
                scale += f.norm() * v[i].norm();
            }
        }
        EXPECT_GT(std::abs(power), 1e-3 * scale);
        EXPECT_NEAR(work, -power, 1e-12 * scale) << "second order " << second_order;
    }
}
