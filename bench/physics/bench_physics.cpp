// Google Benchmark of the physics core: particle updates per second for intact, cracking
// and fully cracking particles, and the SPH pair helpers. Figures: doc/performance.md.
//
// Every particle benchmark works on a batch of 1024 prepared particles; each iteration
// copies the batch from its pristine copy and updates all 1024, so the workload is the
// same in every iteration. BM_Copy measures the copy alone.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <random>
#include <vector>

#include "hmsph/physics/physics.hpp"

using namespace hmsph;

namespace {

constexpr int kBatch = 1024;
constexpr double kH = 1.5e-3; // effective size: a 1.5 mm spacing

struct Batch {
    std::vector<ParticleState> pristine, work;
    std::vector<Matrix3> strain, spin;
};

const FracturingModel& model() {
    static const FracturingModel m(werribee_clay(80.0));
    return m;
}

Matrix3 random_sym(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Matrix3 a;
    for (int i = 0; i < 9; ++i) a(i) = u(rng);
    return scale * sym(a);
}

Matrix3 random_skw(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Matrix3 a;
    for (int i = 0; i < 9; ++i) a(i) = u(rng);
    return scale * skw(a);
}

// Particles cracked along a random normal and opened by `opening` (fraction of the
// critical jump, mode I plus some shear) before the benchmarked step.
Batch cracked_batch(double opening, double step_strain, bool shear) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const FracturingModel& m = model();
    const double uc = m.cohesive_law(kH).critical_jump();
    const double e0 = m.parameters().tensile_strength / m.parameters().young_modulus;
    Batch b;
    for (int k = 0; k < kBatch; ++k) {
        const Vector3 n = Vector3(u(rng), u(rng), u(rng)).normalized();
        Matrix3 d = 0.05 * e0 * (n * n.transpose());
        if (shear) {
            const Vector3 t = n.cross(Vector3(u(rng), u(rng), u(rng))).normalized();
            d += 0.02 * e0 * (n * t.transpose() + t * n.transpose());
        }
        ParticleState s;
        while (s.crack.accumulated_plastic_jump < opening * uc && s.crack.full_fractures == 0)
            m.update(kH, d, Matrix3::Zero(), s);
        b.pristine.push_back(s);
        b.strain.push_back(d * (step_strain / (0.05 * e0)) + random_sym(rng, 0.1 * step_strain));
        b.spin.push_back(random_skw(rng, 0.1 * step_strain));
    }
    b.work = b.pristine;
    return b;
}

void run(benchmark::State& state, Batch& b) {
    const FracturingModel& m = model();
    long iterations = 0, failures = 0, fractures = 0;
    for (auto _ : state) {
        std::copy(b.pristine.begin(), b.pristine.end(), b.work.begin());
        for (int k = 0; k < kBatch; ++k) {
            const UpdateResult r = m.update(kH, b.strain[k], b.spin[k], b.work[k]);
            iterations += r.iterations;
            failures += !r.converged;
            fractures += r.fully_fractured;
        }
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kBatch);
    const double n = static_cast<double>(state.iterations()) * kBatch;
    state.counters["newton_its"] = iterations / n;
    state.counters["failures"] = failures / n;
    state.counters["fractured"] = fractures / n;
}

} // namespace

// Intact, well inside the criterion (compressive or low stress): the Gershgorin bound
// skips the eigen-solve. This is the bulk of the particles in a desiccation run.
static void BM_UpdateIntact(benchmark::State& state) {
    std::mt19937 rng(1);
    Batch b;
    for (int k = 0; k < kBatch; ++k) {
        ParticleState s;
        s.stress = random_sym(rng, 150.0) - 200.0 * Matrix3::Identity();
        b.pristine.push_back(s);
        b.strain.push_back(random_sym(rng, 1e-7));
        b.spin.push_back(random_skw(rng, 1e-7));
    }
    b.work = b.pristine;
    run(state, b);
}
BENCHMARK(BM_UpdateIntact);

// Intact, close to the criterion (sigma_1 between 0.8 and 1 sigma_t): the eigen-solve runs.
static void BM_UpdateIntactNearCriterion(benchmark::State& state) {
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.8, 0.99);
    const double st = model().parameters().tensile_strength;
    Batch b;
    for (int k = 0; k < kBatch; ++k) {
        const Matrix3 r =
            Eigen::AngleAxisd(3.0 * u(rng), Vector3(u(rng), -u(rng), u(rng)).normalized()).toRotationMatrix();
        const Vector3 pr(u(rng) * st, 0.3 * u(rng) * st, -0.2 * st);
        ParticleState s;
        s.stress = r * pr.asDiagonal() * r.transpose();
        b.pristine.push_back(s);
        b.strain.push_back(random_sym(rng, 1e-8));
        b.spin.push_back(random_skw(rng, 1e-8));
    }
    b.work = b.pristine;
    run(state, b);
}
BENCHMARK(BM_UpdateIntactNearCriterion);

// Cracking: an active crack (D ~ 0.3) loaded further, softening in mixed mode.
static void BM_UpdateCracking(benchmark::State& state) {
    static Batch b = cracked_batch(0.3, 2e-5, true);
    run(state, b);
}
BENCHMARK(BM_UpdateCracking);

// Cracking, pure mode I opening.
static void BM_UpdateCrackingModeI(benchmark::State& state) {
    static Batch b = cracked_batch(0.3, 2e-5, false);
    run(state, b);
}
BENCHMARK(BM_UpdateCrackingModeI);

// An open crack unloaded (elastic branch of the crack law).
static void BM_UpdateCrackUnloading(benchmark::State& state) {
    static Batch b = cracked_batch(0.3, -2e-6, true);
    run(state, b);
}
BENCHMARK(BM_UpdateCrackUnloading);

// Fully cracking: D ~ 0.97, and the step takes it to 1: full fracture and reset.
static void BM_UpdateFullFracture(benchmark::State& state) {
    static Batch b = cracked_batch(0.97, 2e-3, false);
    run(state, b);
}
BENCHMARK(BM_UpdateFullFracture);

// Fully cracked and reset particles (full_fractures >= 1, intact again, sigma n = 0).
static void BM_UpdateAfterFullFracture(benchmark::State& state) {
    static Batch b = [] {
        Batch f = cracked_batch(0.97, 2e-3, false);
        const FracturingModel& m = model();
        for (int k = 0; k < kBatch; ++k) m.update(kH, f.strain[k], f.spin[k], f.pristine[k]);
        std::mt19937 rng(4);
        for (int k = 0; k < kBatch; ++k) {
            f.strain[k] = random_sym(rng, 1e-7);
            f.spin[k] = random_skw(rng, 1e-7);
        }
        f.work = f.pristine;
        return f;
    }();
    run(state, b);
}
BENCHMARK(BM_UpdateAfterFullFracture);

static void BM_Copy(benchmark::State& state) {
    Batch b;
    b.pristine.resize(kBatch);
    b.work.resize(kBatch);
    for (auto _ : state) {
        std::copy(b.pristine.begin(), b.pristine.end(), b.work.begin());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_Copy);

// Kernel value + gradient for a neighbour inside the support.
template <KernelType T>
static void BM_Kernel(benchmark::State& state) {
    const Kernel w(T, 1.3 * kH);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.4 * kH, 1.4 * kH);
    std::vector<Vector3> r(kBatch);
    for (auto& x : r) x = Vector3(u(rng), u(rng), u(rng));
    for (auto _ : state) {
        double sum = 0.0;
        Vector3 g = Vector3::Zero();
        for (const auto& x : r) {
            sum += w.value(x.norm());
            g += w.gradient(x);
        }
        benchmark::DoNotOptimize(sum);
        benchmark::DoNotOptimize(g);
    }
    state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_Kernel<KernelType::CubicSpline>);
BENCHMARK(BM_Kernel<KernelType::WendlandC2>);

// The Law2 pair work: f^n, Monaghan viscosity and the pair force.
static void BM_PairForce(benchmark::State& state) {
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Kernel w(KernelType::CubicSpline, 1.3 * kH);
    const double w_dp = w.value(kH);
    struct P {
        Matrix3 s, a;
        Vector3 x, v;
    };
    std::vector<P> p(kBatch + 1);
    for (auto& q : p) {
        q.s = random_sym(rng, 700.0);
        q.a = artificial_stress(q.s, 1540.0, 0.3);
        q.x = kH * Vector3(u(rng), u(rng), u(rng));
        q.v = 1e-3 * Vector3(u(rng), u(rng), u(rng));
    }
    const double m = 1540.0 * kH * kH * kH;
    for (auto _ : state) {
        Vector3 total = Vector3::Zero();
        for (int k = 0; k < kBatch; ++k) {
            const P &i = p[k], &j = p[k + 1];
            const Vector3 xij = i.x - j.x;
            const double fn = artificial_stress_factor(w.value(xij.norm()), w_dp, 2.55);
            const double pi = monaghan_viscosity(xij, i.v - j.v, 1.3 * kH, 17.0, 17.0, 1540.0, 1540.0, 1.0, 1.0);
            total += pair_force(m, m, 1540.0, 1540.0, i.s, j.s, i.a, j.a, fn, pi, w.gradient(xij));
        }
        benchmark::DoNotOptimize(total);
    }
    state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_PairForce);

// Per-particle SPH work outside the update: artificial stress and the correction matrix.
static void BM_ArtificialStress(benchmark::State& state) {
    std::mt19937 rng(7);
    std::vector<Matrix3> s(kBatch);
    for (auto& x : s) x = random_sym(rng, 700.0);
    for (auto _ : state) {
        Matrix3 total = Matrix3::Zero();
        for (const auto& x : s) total += artificial_stress(x, 1540.0, 0.3);
        benchmark::DoNotOptimize(total);
    }
    state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_ArtificialStress);

static void BM_CorrectionMatrix(benchmark::State& state) {
    std::mt19937 rng(8);
    std::vector<Matrix3> s(kBatch);
    for (auto& x : s) x = Matrix3::Identity() + random_sym(rng, 0.2);
    for (auto _ : state) {
        Matrix3 total = Matrix3::Zero();
        for (const auto& x : s) total += correction_matrix(x);
        benchmark::DoNotOptimize(total);
    }
    state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_CorrectionMatrix);

BENCHMARK_MAIN();
