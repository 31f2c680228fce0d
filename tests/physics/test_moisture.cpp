// Moisture transport: the diffusivity and shrinkage laws, and the SPH diffusion operator
// on a column of particles (periodic sideways, sealed at both ends by mirror images)
// against the analytic series, a fine finite-difference solution and water conservation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hmsph/physics/kernels.hpp"
#include "hmsph/physics/moisture.hpp"

using namespace hmsph;

TEST(DiffusivityLaw, ConstantExponentialAndTable) {
    DiffusivityLaw law;
    law.value = 2e-8;
    EXPECT_DOUBLE_EQ(law.at(0.3), 2e-8);
    law.form = DiffusivityLaw::Form::Exponential;
    law.exponent = 5;
    law.reference = 0.8;
    EXPECT_NEAR(law.at(0.6), 2e-8 * std::exp(-1.0), 1e-22);
    law.form = DiffusivityLaw::Form::Table;
    law.water = {0.1, 0.5, 0.9};
    law.table = {1e-9, 5e-9, 2e-8};
    law.validate();
    EXPECT_NEAR(law.at(0.3), 3e-9, 1e-22);
    EXPECT_NEAR(law.at(0.7), 1.25e-8, 1e-22);
    EXPECT_DOUBLE_EQ(law.at(0.9), 2e-8);
    EXPECT_DOUBLE_EQ(law.at(0.1), 1e-9);
    EXPECT_THROW(law.at(0.95), std::out_of_range);
    EXPECT_THROW(law.at(0.05), std::out_of_range);
    EXPECT_DOUBLE_EQ(law.lowest(), 0.1);
    EXPECT_DOUBLE_EQ(law.highest(), 0.9);
}

TEST(DiffusivityLaw, BadLawsAreRefused) {
    DiffusivityLaw law;
    law.value = -1e-8;
    EXPECT_THROW(law.validate(), std::invalid_argument);
    law.value = 1e-8;
    law.form = DiffusivityLaw::Form::Table;
    law.water = {0.1};
    law.table = {1e-9};
    EXPECT_THROW(law.validate(), std::invalid_argument);
    law.water = {0.5, 0.1};
    law.table = {1e-9, 1e-9};
    EXPECT_THROW(law.validate(), std::invalid_argument);
    law.water = {0.1, 0.5};
    law.table = {1e-9, 0};
    EXPECT_THROW(law.validate(), std::invalid_argument);
    EXPECT_THROW(DiffusivityLaw::parse("linear"), std::invalid_argument);
    EXPECT_EQ(DiffusivityLaw::parse("table"), DiffusivityLaw::Form::Table);
}

TEST(ShrinkageLaw, LinearAboveTheLimitNoneBelow) {
    const ShrinkageLaw law{0.85, 0.3, 0.8};
    EXPECT_DOUBLE_EQ(law.strain(0.8), 0);
    EXPECT_NEAR(law.strain(0.7), -0.085, 1e-15);
    EXPECT_NEAR(law.strain(0.3), -0.425, 1e-15);
    EXPECT_NEAR(law.strain(0.1), -0.425, 1e-15); // below the shrinkage limit: no more
    EXPECT_NEAR(water_content_factor(-10.29, 0.7, 0.8), std::exp(1.029), 1e-12);
}

namespace {

// A column of n x n x nz particles at spacing dx, periodic in x and y (period n dx),
// sealed at z = 0 and z = nz dx by the mirror images of the first and last layers.
struct Column {
    int n, nz;
    double dx;
    std::vector<Vector3> x;
    std::vector<DiffusionPair> pairs;
    std::vector<double> volume, rhoD, solid, norm;

    Column(int n_, int nz_, double dx_, double ratio = 1.3) : n(n_), nz(nz_), dx(dx_) {
        for (int k = 0; k < nz; ++k)
            for (int b = 0; b < n; ++b)
                for (int a = 0; a < n; ++a) x.emplace_back((a + 0.5) * dx, (b + 0.5) * dx, (k + 0.5) * dx);
        const double h = ratio * dx, V = dx * dx * dx, L = nz * dx, P = n * dx;
        const Kernel w(KernelType::CubicSpline, h);
        std::vector<double> moment;
        auto add = [&](int i, int j, const Vector3& r, bool oneSided) {
            const double rn = r.norm();
            if (!(rn > 0) || rn >= w.support_radius()) return;
            const double f = diffusion_pair_factor(r, w.gradient(r), h);
            pairs.push_back({i, j, V * V * f, oneSided});
            moment.push_back(V * V * f * rn * rn / 6);
        };
        const int N = x.size();
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) {
                Vector3 r = x[i] - x[j];
                for (int c = 0; c < 2; ++c) r(c) -= P * std::round(r(c) / P); // nearest periodic image
                if (j > i) add(i, j, r, false);
                // j's mirror images across z = 0 and z = L: i sees them, j is their value source
                Vector3 below = r, above = r;
                below(2) = x[i](2) + x[j](2);
                above(2) = x[i](2) - (2 * L - x[j](2));
                add(i, j, below, true);
                add(i, j, above, true);
            }
        volume.assign(N, V);
        rhoD.assign(N, 854.4);
        solid.assign(N, 854.4 * V);
        norm = diffusion_normalisation(pairs, moment, volume);
    }
    double length() const { return nz * dx; }
    double mass(const std::vector<double>& w) const {
        double m = 0;
        for (size_t i = 0; i < w.size(); ++i) m += solid[i] * w[i];
        return m;
    }
    // Explicit steps to time t with the law's D(w), at `fraction` of the stable step.
    void advance(std::vector<double>& w, const DiffusivityLaw& law, double t, double fraction = 0.5) const {
        std::vector<double> d(w.size()), rate;
        const std::vector<double> none;
        double done = 0;
        while (done < t) {
            for (size_t i = 0; i < w.size(); ++i) d[i] = law.at(w[i]);
            const double dt = std::min(t - done, diffusion_stable_step(pairs, d, rhoD, norm, solid, none, fraction));
            diffusion_rates(pairs, w, d, rhoD, norm, rate);
            for (size_t i = 0; i < w.size(); ++i) w[i] += dt * rate[i] / solid[i];
            done += dt;
        }
    }
};

// Relative L2 error of the first sealed mode after one e-folding time, with time steps
// small enough that the time error (of the opposite sign) does not mask the operator's.
double modeError(double dx) {
    const double L = 16e-3, D = 1e-8, k = M_PI / L;
    const Column col(6, int(std::lround(L / dx)), dx);
    std::vector<double> w(col.x.size());
    for (size_t i = 0; i < w.size(); ++i) w[i] = 0.5 + 0.2 * std::cos(k * col.x[i](2));
    DiffusivityLaw law;
    law.value = D;
    const double t = 1 / (D * k * k);
    col.advance(w, law, t, 0.05); // small steps: the error is the operator's
    double e2 = 0, a2 = 0;
    for (size_t i = 0; i < w.size(); ++i) {
        const double exact = 0.5 + 0.2 * std::exp(-1.0) * std::cos(k * col.x[i](2));
        e2 += std::pow(w[i] - exact, 2);
        a2 += std::pow(0.2 * std::cos(k * col.x[i](2)), 2);
    }
    return std::sqrt(e2 / a2); // relative to the initial amplitude's L2 norm
}

} // namespace

TEST(Diffusion, TheNormalisationIsTheLatticeMoment) {
    const Column col(6, 8, 2e-3);
    // inside a full (periodic + mirrored) support: the cubic spline's lattice moment at h = 1.3 dx
    for (double n : col.norm) EXPECT_NEAR(n, 0.98485, 2e-5);
}

// The sealed mode cos(pi z / L) of a 16 mm layer decays as exp(-D pi^2 t / L^2): at the
// bar's spacing (2 mm) the L2 error after one e-folding time is below 1 % of the initial
// amplitude, and it falls fourfold per halving of dx (second order).
TEST(Diffusion, SealedModeMatchesTheSeriesToSecondOrder) {
    const double e2 = modeError(2e-3), e1 = modeError(1e-3), e05 = modeError(0.5e-3);
    std::printf("L2 error: dx 2 mm %.3e, 1 mm %.3e, 0.5 mm %.3e (orders %.2f, %.2f)\n", e2, e1, e05, std::log2(e2 / e1),
                std::log2(e1 / e05));
    EXPECT_LT(e2, 0.01);
    EXPECT_GT(std::log2(e2 / e1), 1.8);
    EXPECT_GT(std::log2(e1 / e05), 1.8);
}

TEST(Diffusion, SealedColumnConservesWaterToRoundOff) {
    const Column col(6, 10, 2e-3);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.2, 0.8);
    std::vector<double> w(col.x.size());
    for (double& x : w) x = u(rng);
    DiffusivityLaw law;
    law.form = DiffusivityLaw::Form::Exponential;
    law.value = 1e-8;
    law.exponent = 6;
    const double before = col.mass(w);
    col.advance(w, law, 3000);
    double lo = 1, hi = 0;
    for (double x : w) lo = std::min(lo, x), hi = std::max(hi, x);
    EXPECT_NEAR(col.mass(w) / before, 1.0, 1e-13);
    EXPECT_GE(lo, 0.2); // no new extremum
    EXPECT_LE(hi, 0.8);
    EXPECT_LT(hi - lo, 0.3); // and it did diffuse
}

// dw/dt = d/dz (D(w) dw/dz), D = 1e-8 exp(6 (w - 0.8)), sealed, against a finite-volume
// solution on 400 cells: within 2 % of the initial amplitude at the bar's spacing.
TEST(Diffusion, NonlinearDiffusivityMatchesAFineFiniteVolumeSolution) {
    const double L = 16e-3, t = 4000;
    DiffusivityLaw law;
    law.form = DiffusivityLaw::Form::Exponential;
    law.value = 1e-8;
    law.exponent = 6;
    auto initial = [&](double z) { return 0.5 + 0.25 * std::tanh((z - 0.6 * L) / (0.15 * L)); };
    const int m = 400;
    const double dz = L / m;
    std::vector<double> f(m), flux(m + 1, 0.0);
    for (int c = 0; c < m; ++c) f[c] = initial((c + 0.5) * dz);
    for (double done = 0; done < t;) {
        double dmax = 0;
        for (double x : f) dmax = std::max(dmax, law.at(x));
        const double dt = std::min(t - done, 0.25 * dz * dz / dmax);
        for (int c = 1; c < m; ++c) flux[c] = 0.5 * (law.at(f[c - 1]) + law.at(f[c])) * (f[c] - f[c - 1]) / dz;
        for (int c = 0; c < m; ++c) f[c] += dt * (flux[c + 1] - flux[c]) / dz;
        done += dt;
    }
    const Column col(6, 8, 2e-3);
    std::vector<double> w(col.x.size());
    for (size_t i = 0; i < w.size(); ++i) w[i] = initial(col.x[i](2));
    col.advance(w, law, t);
    double e2 = 0, a2 = 0;
    for (size_t i = 0; i < w.size(); ++i) {
        const double z = col.x[i](2);
        const double s = std::clamp(z / dz - 0.5, 0.0, m - 1.0);
        const int c = std::min(int(s), m - 2);
        const double ref = f[c] + (s - c) * (f[c + 1] - f[c]);
        e2 += std::pow(w[i] - ref, 2);
        a2 += std::pow(initial(z) - 0.5, 2);
    }
    const double e = std::sqrt(e2 / a2);
    std::printf("nonlinear diffusion, dx 2 mm: L2 error %.3e of the initial amplitude\n", e);
    EXPECT_LT(e, 0.02);
}
