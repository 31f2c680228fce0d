// Isotropic elasticity, the Jaumann rotation and the shrinkage eigenstrain.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "hmsph/physics/elasticity.hpp"

using namespace hmsph;

TEST(Elasticity, ModuliOfWerribeeClay) {
    const double e = 0.33e6, nu = 0.3;
    const auto d = IsotropicElasticity::from_young_poisson(e, nu);
    EXPECT_NEAR(d.shear, e / 2.6, 1e-9 * e);
    EXPECT_NEAR(d.lambda, e * 0.3 / (1.3 * 0.4), 1e-9 * e);
    EXPECT_NEAR(d.bulk(), e / (3 * 0.4), 1e-9 * e);
    EXPECT_NEAR(d.p_wave(), e * 0.7 / (1.3 * 0.4), 1e-9 * e);
    EXPECT_NEAR(d.young(), e, 1e-9 * e);
    EXPECT_NEAR(d.poisson(), nu, 1e-12);
    EXPECT_NEAR(bulk_modulus(e, nu), d.bulk(), 1e-9 * e);
    EXPECT_NEAR(shear_modulus(e, nu), d.shear, 1e-9 * e);
    EXPECT_NEAR(p_wave_modulus(e, nu), d.p_wave(), 1e-9 * e);
}

TEST(Elasticity, UniaxialStressGivesYoungAndPoisson) {
    const double e = 4e6, nu = 0.2;
    const auto d = IsotropicElasticity::from_young_poisson(e, nu);
    Matrix3 eps = Matrix3::Zero();
    eps(0, 0) = 1e-3;
    eps(1, 1) = eps(2, 2) = -nu * 1e-3;
    const Matrix3 s = d.stress(eps);
    EXPECT_NEAR(s(0, 0), e * 1e-3, 1e-9 * e);
    EXPECT_NEAR(s(1, 1), 0.0, 1e-12 * e);
    EXPECT_NEAR(s(2, 2), 0.0, 1e-12 * e);
    // D : sym(a (x) b) equals stress(sym(a b^T)).
    const Vector3 a(0.3, -0.1, 0.7), b(0.2, 0.5, -0.4);
    const Matrix3 ab = a * b.transpose();
    EXPECT_LT((d.stress_of_dyad(a, b) - d.stress(sym(ab))).norm(), 1e-12 * e);
}

TEST(Elasticity, BadInputThrows) {
    for (auto [e, nu, word] :
         {std::tuple{0.0, 0.3, "young_modulus"}, std::tuple{-1.0, 0.3, "-1"}, std::tuple{1e6, 0.5, "poisson_ratio"},
          std::tuple{1e6, -1.0, "-1"}, std::tuple{1e6, 0.7, "0.7"}}) {
        try {
            IsotropicElasticity::from_young_poisson(e, nu);
            ADD_FAILURE() << word;
        } catch (const std::invalid_argument& ex) {
            EXPECT_NE(std::string(ex.what()).find(word), std::string::npos) << ex.what();
        }
    }
}

TEST(Jaumann, IncrementalRotationIsOrthogonalAndFirstOrderJaumann) {
    Matrix3 l;
    l << 0.0, -2e-3, 1e-3, 3e-3, 0.0, -4e-3, 5e-4, 2e-3, 0.0;
    const Matrix3 w = skw(l);
    const Matrix3 q = incremental_rotation(w);
    EXPECT_LT((q * q.transpose() - Matrix3::Identity()).norm(), 1e-15);
    EXPECT_NEAR(q.determinant(), 1.0, 1e-15);
    Matrix3 sigma;
    sigma << 3, 1, 0.5, 1, -2, 0.2, 0.5, 0.2, 1;
    const Matrix3 rotated = rotate_tensor(q, sigma);
    const Matrix3 jaumann = sigma + w * sigma - sigma * w;
    // Agreement to second order in |W| ~ 5e-3: |difference| ~ |W|^2 |sigma|.
    EXPECT_LT((rotated - jaumann).norm(), 5.0 * w.squaredNorm() * sigma.norm());
    EXPECT_GT((rotated - sigma).norm(), 1e-3);
}

TEST(Jaumann, FiniteRotationInSmallSpinsKeepsPrincipalStresses) {
    // 90 degrees about a skew axis in 2000 spin increments.
    const Vector3 axis = Vector3(1, 2, 3).normalized();
    const int steps = 2000;
    const double dtheta = 0.5 * M_PI / steps;
    Matrix3 w;
    w << 0, -axis(2), axis(1), axis(2), 0, -axis(0), -axis(1), axis(0), 0;
    w *= dtheta;
    Matrix3 sigma;
    sigma << 700, 120, -40, 120, -300, 60, -40, 60, 150;
    const Vector3 eig0 = Eigen::SelfAdjointEigenSolver<Matrix3>(sigma).eigenvalues();
    Matrix3 s = sigma;
    const Matrix3 q = incremental_rotation(w);
    for (int i = 0; i < steps; ++i) s = rotate_tensor(q, s);
    const Vector3 eig = Eigen::SelfAdjointEigenSolver<Matrix3>(s).eigenvalues();
    EXPECT_LT((eig - eig0).cwiseAbs().maxCoeff(), 1e-11 * eig0.cwiseAbs().maxCoeff());
    // And the orientation is the exact rotation up to the Cayley angle error
    // (per step 2 atan(dtheta/2) vs dtheta: relative dtheta^2/12 ~ 5e-8).
    const Matrix3 r = Eigen::AngleAxisd(0.5 * M_PI, axis).toRotationMatrix();
    EXPECT_LT((s - r * sigma * r.transpose()).norm(), 1e-6 * sigma.norm());
}

TEST(Shrinkage, EigenstrainDrivesStressOnlyWhenRestrained) {
    const auto d = IsotropicElasticity::from_young_poisson(0.33e6, 0.3);
    const double d_eps_sh = -1e-4; // volumetric shrinkage increment
    EXPECT_TRUE(shrinkage_strain_increment(d_eps_sh).isApprox(Matrix3::Identity() * d_eps_sh / 3));
    // Free shrinkage (the total strain follows the eigenstrain): no stress.
    const Matrix3 free = mechanical_strain_increment(shrinkage_strain_increment(d_eps_sh), d_eps_sh);
    EXPECT_TRUE(d.stress(free).isZero(1e-15));
    // Fully restrained: isotropic tension -K eps_sh.
    const Matrix3 s = d.stress(mechanical_strain_increment(Matrix3::Zero(), d_eps_sh));
    EXPECT_NEAR(s(0, 0), -d.bulk() * d_eps_sh, 1e-12 * d.bulk());
    EXPECT_NEAR(s(0, 1), 0.0, 1e-12);
    EXPECT_GT(s(2, 2), 0.0);
}
