// Kernels and the Bonet-Lok correction (doc/physics.md section 1).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "hmsph/physics/kernels.hpp"

using namespace hmsph;

namespace {

struct Neighbour {
    Vector3 x; // position
    double volume;
};

// Regular cubic lattice of spacing dx around the origin, cut to |x| < radius; if
// half_space, only x_z <= 0 (the origin is then a free-surface particle).
std::vector<Neighbour> lattice(double dx, double radius, bool half_space = false) {
    std::vector<Neighbour> out;
    const int n = static_cast<int>(std::ceil(radius / dx)) + 1;
    for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j)
            for (int k = -n; k <= n; ++k) {
                if (half_space && k > 0) continue;
                const Vector3 x(i * dx, j * dx, k * dx);
                if (x.norm() < radius) out.push_back({x, dx * dx * dx});
            }
    return out;
}

const KernelType kTypes[] = {KernelType::CubicSpline, KernelType::WendlandC2};

// h/dx at which each kernel's lattice sums are within 1 % (measured: cubic spline at 1.3:
// sum V W = 0.9973, M_xx = 0.9935; Wendland C2 at 1.5: 1.0031, 1.0006; Wendland at 1.3
// is off by 1 % / 2.1 %, see doc/physics.md).
double consistent_ratio(KernelType t) {
    return t == KernelType::CubicSpline ? 1.3 : 1.5;
}

} // namespace

TEST(Kernels, ContinuousNormalisationIsOne) {
    // A fine lattice (dx = h/12) approximates the integral of W over R^3 to ~1e-4.
    for (KernelType t : kTypes) {
        const double h = 1e-3;
        const Kernel w(t, h);
        const double dx = h / 12.0;
        double sum = 0.0;
        for (const auto& nb : lattice(dx, w.support_radius())) sum += nb.volume * w.value(nb.x.norm());
        EXPECT_NEAR(sum, 1.0, 1e-3) << static_cast<int>(t);
    }
}

TEST(Kernels, LatticeNormalisationWithinOnePercent) {
    for (KernelType t : kTypes) {
        const double dx = 1.5e-3;
        const Kernel w(t, smoothing_length(consistent_ratio(t), dx));
        double sum = 0.0;
        for (const auto& nb : lattice(dx, w.support_radius())) sum += nb.volume * w.value(nb.x.norm());
        EXPECT_NEAR(sum, 1.0, 0.01) << static_cast<int>(t);
    }
}

TEST(Kernels, LatticeGradientConsistencyWithinOnePercent) {
    // sum_j V_j grad_i W_ij (x) (x_j - x_i) = I for x_i = 0.
    for (KernelType t : kTypes) {
        const double dx = 1.5e-3;
        const Kernel w(t, smoothing_length(consistent_ratio(t), dx));
        Matrix3 m = Matrix3::Zero();
        for (const auto& nb : lattice(dx, w.support_radius()))
            m += gradient_moment_term(nb.volume, nb.x, w.gradient(-nb.x));
        EXPECT_LT((m - Matrix3::Identity()).cwiseAbs().maxCoeff(), 0.01) << m;
    }
}

TEST(Kernels, CompactSupportAndPositivity) {
    for (KernelType t : kTypes) {
        const double h = 2e-3;
        const Kernel w(t, h);
        EXPECT_DOUBLE_EQ(w.support_radius(), 2.0 * h);
        EXPECT_EQ(w.value(2.0 * h), 0.0);
        EXPECT_EQ(w.value(3.0 * h), 0.0);
        EXPECT_EQ(w.derivative(2.0 * h), 0.0);
        EXPECT_TRUE(w.gradient(Vector3(2.0 * h, 0, 0)).isZero(0.0));
        EXPECT_TRUE(w.gradient(Vector3(1.5 * h, 1.5 * h, 0)).isZero(0.0));
        EXPECT_GT(w.value(1.999 * h), 0.0);
        EXPECT_GT(w.value(0.0), w.value(0.5 * h));
        EXPECT_TRUE(w.gradient(Vector3::Zero()).isZero(0.0));
        // W(0): cubic 1/(pi h^3), Wendland 21/(16 pi h^3).
        const double w0 = (t == KernelType::CubicSpline ? 1.0 : 21.0 / 16.0) / (M_PI * h * h * h);
        EXPECT_NEAR(w.value(0.0), w0, 1e-12 * w0);
    }
}

// check(w, r) for both kernels (h = 1.2 mm) and 1000 random offsets r within 2.2 mm.
template <class Check>
void forRandomOffsets(unsigned seed, Check check) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-2.2e-3, 2.2e-3);
    for (KernelType t : kTypes) {
        const Kernel w(t, 1.2e-3);
        for (int i = 0; i < 1000; ++i) check(w, Vector3(u(rng), u(rng), u(rng)));
    }
}

TEST(Kernels, GradientIsAntisymmetricBitForBit) {
    forRandomOffsets(7, [](const Kernel& w, const Vector3& r) {
        const Vector3 g = w.gradient(r);
        const Vector3 gm = w.gradient(-r);
        for (int a = 0; a < 3; ++a) EXPECT_EQ(gm(a), -g(a));
    });
}

TEST(Kernels, GradientWithAGivenDistanceIsTheSameBitForBitAndUsesThatDistance) {
    forRandomOffsets(11, [](const Kernel& w, const Vector3& r) {
        const Vector3 g = w.gradient(r), given = w.gradient(r, r.norm());
        for (int a = 0; a < 3; ++a) EXPECT_EQ(given(a), g(a));
    });
    for (KernelType t : kTypes) {
        // the distance given sets the magnitude: beyond the support, zero
        const Kernel w(t, 1.2e-3);
        EXPECT_EQ(w.gradient(Vector3(1e-4, 0, 0), 2.5e-3).norm(), 0.0);
        EXPECT_GT(w.gradient(Vector3(1e-4, 0, 0), 1e-4).norm(), 0.0);
    }
}

TEST(Kernels, GradientMatchesFiniteDifferenceOfValue) {
    for (KernelType t : kTypes) {
        const double h = 1e-3;
        const Kernel w(t, h);
        for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
            const Vector3 r = q * h * Vector3(1, 2, -2).normalized();
            const Vector3 g = w.gradient(r);
            for (int a = 0; a < 3; ++a) {
                Vector3 dp = r, dm = r;
                const double d = 1e-8 * h;
                dp(a) += d;
                dm(a) -= d;
                const double fd = (w.value(dp.norm()) - w.value(dm.norm())) / (2 * d);
                EXPECT_NEAR(g(a), fd, 1e-6 * std::abs(w.derivative(r.norm())) + 1e-3) << q;
            }
            // The gradient points from i towards j (W decreases with r).
            EXPECT_LT(g.dot(r), 0.0);
        }
    }
}

namespace {

// Velocity gradient of the linear field v = g x + v0 at the origin particle, with or
// without correction.
Matrix3 linear_field_gradient(const Kernel& w, const std::vector<Neighbour>& nbs, const Matrix3& g, bool correct,
                              bool* applied = nullptr) {
    const Vector3 v0(0.3, -0.2, 0.1);
    const Vector3 xi = Vector3::Zero();
    const Vector3 vi = g * xi + v0;
    Matrix3 m = Matrix3::Zero();
    for (const auto& nb : nbs) {
        const Vector3 x_ji = nb.x - xi;
        if (x_ji.norm() == 0.0) continue;
        m += gradient_moment_term(nb.volume, x_ji, w.gradient(xi - nb.x));
    }
    const Matrix3 b = correct ? correction_matrix(m, applied) : Matrix3::Identity();
    Matrix3 l = Matrix3::Zero();
    for (const auto& nb : nbs) {
        if (nb.x.norm() == 0.0) continue;
        const Vector3 vj = g * nb.x + v0;
        l += velocity_gradient_term(nb.volume, vj - vi, b * w.gradient(xi - nb.x));
    }
    return l;
}

} // namespace

TEST(KernelCorrection, LinearFieldExactInteriorSurfaceAndJittered) {
    Matrix3 g;
    g << 0.1, -0.4, 0.25, 0.3, -0.2, 0.05, -0.15, 0.35, 0.45;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jit(-0.2, 0.2);
    for (KernelType t : kTypes) {
        const double dx = 1e-3;
        const Kernel w(t, 1.2 * dx);
        std::vector<std::vector<Neighbour>> clouds = {lattice(dx, w.support_radius()),
                                                      lattice(dx, w.support_radius(), true)};
        // Corner particle: an octant only.
        std::vector<Neighbour> corner;
        for (const auto& nb : clouds[0])
            if (nb.x(0) <= 0 && nb.x(1) <= 0 && nb.x(2) <= 0) corner.push_back(nb);
        clouds.push_back(corner);
        // Disordered cloud: jittered lattice with varying volumes.
        std::vector<Neighbour> jittered;
        for (auto nb : clouds[0]) {
            if (nb.x.norm() > 0) nb.x += dx * Vector3(jit(rng), jit(rng), jit(rng));
            nb.volume *= 1.0 + jit(rng);
            if (nb.x.norm() < w.support_radius()) jittered.push_back(nb);
        }
        clouds.push_back(jittered);
        for (size_t c = 0; c < clouds.size(); ++c) {
            bool applied = false;
            const Matrix3 l = linear_field_gradient(w, clouds[c], g, true, &applied);
            EXPECT_TRUE(applied) << c;
            EXPECT_LT((l - g).cwiseAbs().maxCoeff(), 1e-10 * g.cwiseAbs().maxCoeff()) << "cloud " << c;
        }
        // Without correction the surface particle is badly wrong (why the correction exists).
        const Matrix3 l_raw = linear_field_gradient(w, clouds[1], g, false);
        EXPECT_GT((l_raw - g).cwiseAbs().maxCoeff(), 0.05);
    }
}

TEST(KernelCorrection, SingularMomentFallsBackToIdentity) {
    const Kernel w(KernelType::CubicSpline, 1.2e-3);
    // Two collinear neighbours: M has rank 1.
    Matrix3 m = Matrix3::Zero();
    for (double s : {-1.0, 1.0}) {
        const Vector3 x(s * 1e-3, 0, 0);
        m += gradient_moment_term(1e-9, x, w.gradient(-x));
    }
    bool applied = true;
    Matrix3 b = correction_matrix(m, &applied);
    EXPECT_FALSE(applied);
    EXPECT_TRUE(b.isIdentity(0.0));
    // Planar neighbourhood (rank 2), no neighbour at all, and non-finite input.
    Matrix3 planar = Matrix3::Zero();
    for (double s : {-1.0, 1.0})
        for (int a = 0; a < 2; ++a) {
            const Vector3 x = s * 1e-3 * Vector3::Unit(a);
            planar += gradient_moment_term(1e-9, x, w.gradient(-x));
        }
    for (const Matrix3& bad :
         {planar, Matrix3::Zero().eval(), Matrix3::Constant(std::nan("")).eval(), Matrix3::Constant(INFINITY).eval()}) {
        b = correction_matrix(bad, &applied);
        EXPECT_FALSE(applied);
        EXPECT_TRUE(b.allFinite());
        EXPECT_TRUE(b.isIdentity(0.0));
    }
    // A well-conditioned moment is inverted.
    Matrix3 good = 0.8 * Matrix3::Identity();
    good(0, 1) = good(1, 0) = 0.1;
    b = correction_matrix(good, &applied);
    EXPECT_TRUE(applied);
    EXPECT_LT((b * good - Matrix3::Identity()).norm(), 1e-14);
}

TEST(Kernels, BadInputThrowsNamingTheParameter) {
    auto expect_throw = [](auto f, const std::string& word) {
        try {
            f();
            ADD_FAILURE() << "no exception for " << word;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
        }
    };
    expect_throw([] { Kernel(KernelType::CubicSpline, 0.0); }, "smoothing length h");
    expect_throw([] { Kernel(KernelType::WendlandC2, -1e-3); }, "-0.001");
    expect_throw([] { smoothing_length(1.2, 0.0); }, "spacing");
    expect_throw([] { smoothing_length(1.2, -2e-3); }, "-0.002");
    expect_throw([] { smoothing_length(0.0, 1e-3); }, "ratio");
    EXPECT_DOUBLE_EQ(smoothing_length(1.3, 2e-3), 2.6e-3);
}

TEST(BoundedCorrection, EqualsTheInverseForAFullNeighbourhoodAndIsBoundedOtherwise) {
    Matrix3 full;
    full << 1.02, 0.01, 0.0, 0.01, 0.98, 0.02, 0.0, 0.02, 1.01;
    EXPECT_LT((bounded_correction_matrix(full, 0.25) - full.inverse()).norm(), 1e-14);
    // a particle with neighbours on one side only: one direction nearly empty
    Matrix3 thin;
    thin << 1.0, 0.0, 0.0, 0.0, 0.9, 0.0, 0.0, 0.0, 0.01;
    const Matrix3 b = bounded_correction_matrix(thin, 0.25);
    EXPECT_NEAR(b(2, 2), 4.0, 1e-12); // 1/floor instead of 100
    EXPECT_NEAR(b(0, 0), 1.0, 1e-12);
    EXPECT_NEAR(b(1, 1), 1.0 / 0.9, 1e-12);
    // rank-deficient and rotated: still bounded, finite, and exact on the kept directions
    const Matrix3 q = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
    const Matrix3 singular = q * Vector3(1.0, 0.5, 0.0).asDiagonal() * q.transpose();
    const Matrix3 bs = bounded_correction_matrix(singular, 0.25);
    ASSERT_TRUE(bs.allFinite());
    EXPECT_LE(Eigen::JacobiSVD<Matrix3>(bs).singularValues()(0), 4.0 + 1e-12);
    EXPECT_LT((bs * singular * q.col(0) - q.col(0)).norm(), 1e-12);
    EXPECT_TRUE(bounded_correction_matrix(Matrix3::Constant(std::nan("")), 0.25).isIdentity());
    EXPECT_THROW(bounded_correction_matrix(full, 0.0), std::invalid_argument);
    EXPECT_THROW(bounded_correction_matrix(full, 1.5), std::invalid_argument);
}

namespace {

// Gradient at the origin particle of f(x) = c + b.x + x.Q.x/2, from the second-order
// correction (or, if `quadratic` is false, the Bonet-Lok correction).
Vector3 quadratic_field_gradient(const Kernel& w, const std::vector<Neighbour>& nbs, const Vector3& b, const Matrix3& q,
                                 bool quadratic, bool* applied = nullptr) {
    auto f = [&](const Vector3& x) { return 0.7 + b.dot(x) + 0.5 * x.dot(q * x); };
    Matrix9 a = Matrix9::Zero();
    Matrix3 m = Matrix3::Zero();
    for (const auto& nb : nbs) {
        if (nb.x.norm() == 0.0) continue;
        const Vector3 g = w.gradient(-nb.x);
        a += quadratic_moment_term(nb.volume, g, nb.x);
        m += gradient_moment_term(nb.volume, nb.x, g);
    }
    Matrix39 rows;
    const bool ok = quadratic_correction_rows(a, w.smoothing_length(), rows);
    if (applied) *applied = ok;
    const Matrix3 bl = correction_matrix(m);
    Vector3 grad = Vector3::Zero();
    for (const auto& nb : nbs) {
        if (nb.x.norm() == 0.0) continue;
        const Vector3 g = w.gradient(-nb.x);
        const Vector3 weight = quadratic && ok ? quadratic_gradient(rows, g, nb.x) : Vector3(bl * g);
        grad += nb.volume * (f(nb.x) - f(Vector3::Zero())) * weight;
    }
    return grad;
}

} // namespace

TEST(QuadraticCorrection, ExactForQuadraticFieldsWhereBonetLokIsNot) {
    const Vector3 b(0.4, -0.3, 0.2);
    Matrix3 q;
    q << 2.0, 0.5, -0.7, 0.5, -1.0, 0.3, -0.7, 0.3, 1.5;
    for (KernelType t : kTypes) {
        const double dx = 1e-3;
        const Kernel w(t, 1.3 * dx);
        const auto full = lattice(dx, w.support_radius());
        const auto surface = lattice(dx, w.support_radius(), true);
        std::vector<Neighbour> edge, corner;
        for (const auto& nb : full) {
            if (nb.x(1) <= 0 && nb.x(2) <= 0) edge.push_back(nb);
            if (nb.x(0) <= 0 && nb.x(1) <= 0 && nb.x(2) <= 0) corner.push_back(nb);
        }
        const double scale = b.norm() + q.norm() * dx;
        const std::vector<const std::vector<Neighbour>*> clouds = {&full, &surface, &edge, &corner};
        for (const auto* cloud : clouds) {
            bool applied = false;
            const Vector3 g2 = quadratic_field_gradient(w, *cloud, b, q, true, &applied);
            EXPECT_TRUE(applied);
            EXPECT_LT((g2 - b).norm(), 1e-9 * scale);
        }
        // Bonet-Lok: exact in the full (symmetric) neighbourhood, wrong by a fraction of
        // q dx at a free surface (the gradient of the neighbourhood's centroid).
        EXPECT_LT((quadratic_field_gradient(w, full, b, q, false) - b).norm(), 1e-9 * scale);
        const double surface_error = (quadratic_field_gradient(w, surface, b, q, false) - b).norm();
        EXPECT_GT(surface_error, 0.1 * q.norm() * dx);
    }
}

TEST(QuadraticCorrection, AccumulatingInPlaceGivesTheBitsOfTheTermAndTheSum) {
    // The engine sums A_i with add_quadratic_moment_term; its results are compared bit for
    // bit with runs that summed the terms, so the two must agree exactly, not closely.
    const double dx = 1.5e-3;
    const Kernel w(KernelType::CubicSpline, 1.3 * dx);
    const auto surface = lattice(dx, w.support_radius(), true);
    Matrix9 summed = Matrix9::Zero(), in_place = Matrix9::Zero();
    int k = 0;
    for (const auto& nb : surface) {
        if (nb.x.norm() == 0.0) continue;
        // an irregular neighbourhood: offsets and volumes with all their bits in use
        const Vector3 d = nb.x + 1e-4 * dx * Vector3(std::sin(k + 1.0), std::cos(3.0 * k), std::sin(0.7 * k * k));
        const double v = nb.volume * (1.0 + 0.01 * std::sin(5.0 * k));
        const Vector3 g = w.gradient(-d);
        summed += quadratic_moment_term(v, g, d);
        add_quadratic_moment_term(in_place, v, g, d);
        ++k;
    }
    EXPECT_GT(k, 30);
    EXPECT_GT(summed.cwiseAbs().maxCoeff(), 0.0);
    for (int i = 0; i < 9; ++i) {
        for (int j = 0; j < 9; ++j) EXPECT_EQ(summed(i, j), in_place(i, j)) << i << ", " << j;
    }
}

TEST(QuadraticCorrection, ReducesToBonetLokInASymmetricNeighbourhood) {
    const double dx = 1e-3;
    const Kernel w(KernelType::CubicSpline, 1.3 * dx);
    const auto full = lattice(dx, w.support_radius());
    Matrix9 a = Matrix9::Zero();
    Matrix3 m = Matrix3::Zero();
    for (const auto& nb : full) {
        if (nb.x.norm() == 0.0) continue;
        a += quadratic_moment_term(nb.volume, w.gradient(-nb.x), nb.x);
        m += gradient_moment_term(nb.volume, nb.x, w.gradient(-nb.x));
    }
    Matrix39 rows;
    ASSERT_TRUE(quadratic_correction_rows(a, w.smoothing_length(), rows));
    const Matrix3 bl = correction_matrix(m);
    for (const auto& nb : full) {
        if (nb.x.norm() == 0.0) continue;
        const Vector3 g = w.gradient(-nb.x);
        EXPECT_LT((quadratic_gradient(rows, g, nb.x) - bl * g).norm(), 1e-9 * (bl * g).norm() + 1e-6);
    }
}

TEST(QuadraticCorrection, RefusesADegenerateNeighbourhood) {
    const double dx = 1e-3;
    const Kernel w(KernelType::CubicSpline, 1.3 * dx);
    // All neighbours on one line: no Hessian can be fitted.
    Matrix9 a = Matrix9::Zero();
    for (int i = 1; i <= 2; ++i)
        for (int s : {-1, 1}) {
            const Vector3 d(s * i * dx, 0, 0);
            a += quadratic_moment_term(dx * dx * dx, w.gradient(-d), d);
        }
    Matrix39 rows = Matrix39::Constant(42.0);
    EXPECT_FALSE(quadratic_correction_rows(a, w.smoothing_length(), rows));
    EXPECT_EQ(rows(0, 0), 42.0); // untouched
    EXPECT_FALSE(quadratic_correction_rows(Matrix9::Constant(std::nan("")), w.smoothing_length(), rows));
}
