#include "hmsph/physics/moisture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hmsph {

namespace {
[[noreturn]] void bad(const std::string& what) {
    throw std::invalid_argument("diffusivity law: " + what);
}
} // namespace

DiffusivityLaw::Form DiffusivityLaw::parse(const std::string& name) {
    if (name == "constant") return Form::Constant;
    if (name == "exponential") return Form::Exponential;
    if (name == "table") return Form::Table;
    throw std::invalid_argument("diffusivity law must be 'constant', 'exponential' or 'table', got '" + name + "'");
}

void DiffusivityLaw::validate() const {
    if (form != Form::Table) {
        if (!(std::isfinite(value) && value > 0))
            bad("value must be positive and finite, got " + std::to_string(value));
        if (!std::isfinite(exponent)) bad("exponent must be finite, got " + std::to_string(exponent));
        if (!std::isfinite(reference)) bad("reference must be finite, got " + std::to_string(reference));
        return;
    }
    if (water.size() < 2 || water.size() != table.size())
        bad("a table needs two or more water contents and as many diffusivities, got " + std::to_string(water.size()) +
            " and " + std::to_string(table.size()));
    for (size_t k = 0; k < water.size(); ++k) {
        if (!std::isfinite(water[k])) bad("table water content " + std::to_string(k) + " is not finite");
        if (k > 0 && !(water[k] > water[k - 1]))
            bad("table water contents must increase, got " + std::to_string(water[k - 1]) + " then " +
                std::to_string(water[k]));
        if (!(std::isfinite(table[k]) && table[k] > 0))
            bad("table diffusivity " + std::to_string(k) + " must be positive and finite, got " +
                std::to_string(table[k]));
    }
}

double DiffusivityLaw::lowest() const {
    return form == Form::Table ? water.front() : -std::numeric_limits<double>::infinity();
}

double DiffusivityLaw::highest() const {
    return form == Form::Table ? water.back() : std::numeric_limits<double>::infinity();
}

double DiffusivityLaw::at(double w) const {
    switch (form) {
        case Form::Constant:
            return value;
        case Form::Exponential:
            return value * std::exp(exponent * (w - reference));
        case Form::Table: {
            if (!(w >= water.front() && w <= water.back()))
                throw std::out_of_range("water content " + std::to_string(w) + " outside the diffusivity table [" +
                                        std::to_string(water.front()) + ", " + std::to_string(water.back()) + "]");
            const size_t k =
                std::min<size_t>(std::upper_bound(water.begin(), water.end(), w) - water.begin(), water.size() - 1);
            const double t = (w - water[k - 1]) / (water[k] - water[k - 1]);
            return table[k - 1] + t * (table[k] - table[k - 1]);
        }
    }
    return value;
}

double diffusion_pair_factor(const Vector3& r_ij, const Vector3& grad_i_W, double h) {
    const double r2 = r_ij.squaredNorm();
    if (!(r2 > 0)) return 0;
    return 2 * std::abs(r_ij.dot(grad_i_W)) / (r2 + 0.01 * h * h);
}

std::vector<double> diffusion_normalisation(const std::vector<DiffusionPair>& pairs, const std::vector<double>& moment,
                                            const std::vector<double>& volume) {
    std::vector<double> n(volume.size(), 0.0);
    for (size_t p = 0; p < pairs.size(); ++p) {
        const DiffusionPair& q = pairs[p];
        n[q.i] += moment[p] / volume[q.i];
        if (!q.oneSided) n[q.j] += moment[p] / volume[q.j];
    }
    for (double& x : n)
        if (!(x > 0)) x = 1;
    return n;
}

namespace {
// K_ij [kg/s]: the pair's conductance.
inline double conductance(const DiffusionPair& q, const std::vector<double>& diffusivity,
                          const std::vector<double>& dryDensity, const std::vector<double>& norm) {
    const double rho = 0.5 * (dryDensity[q.i] + dryDensity[q.j]);
    const double d = 0.5 * (diffusivity[q.i] + diffusivity[q.j]);
    return rho * d * q.weight / (0.5 * (norm[q.i] + norm[q.j]));
}
} // namespace

void diffusion_rates(const std::vector<DiffusionPair>& pairs, const std::vector<double>& w,
                     const std::vector<double>& diffusivity, const std::vector<double>& dryDensity,
                     const std::vector<double>& norm, std::vector<double>& rate) {
    rate.assign(w.size(), 0.0);
    for (const DiffusionPair& q : pairs) {
        const double flow = -conductance(q, diffusivity, dryDensity, norm) * (w[q.i] - w[q.j]); // into i
        rate[q.i] += flow;
        if (!q.oneSided) rate[q.j] -= flow;
    }
}

double diffusion_stable_step(const std::vector<DiffusionPair>& pairs, const std::vector<double>& diffusivity,
                             const std::vector<double>& dryDensity, const std::vector<double>& norm,
                             const std::vector<double>& solidMass, const std::vector<double>& extra, double fraction) {
    std::vector<double> sum = extra;
    sum.resize(solidMass.size(), 0.0);
    for (const DiffusionPair& q : pairs) {
        const double k = conductance(q, diffusivity, dryDensity, norm);
        sum[q.i] += k;
        if (!q.oneSided) sum[q.j] += k;
    }
    double step = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < sum.size(); ++i)
        if (sum[i] > 0) step = std::min(step, solidMass[i] / sum[i]);
    return fraction * step;
}

double ShrinkageLaw::strain(double w) const {
    return coefficient * (std::max(w, limit) - reference);
}

double water_content_factor(double exponent, double w, double reference) {
    return std::exp(exponent * (w - reference));
}

} // namespace hmsph
