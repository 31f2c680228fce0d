#include "hmsph/physics/fracturing_particle.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hmsph {

FracturingModel::FracturingModel(const MaterialParameters& material)
    : p_(material), law_(material, 1.0) { // CohesiveLaw validates the parameters
    d_ = IsotropicElasticity::from_young_poisson(p_.young_modulus, p_.poisson_ratio);
}

bool FracturingModel::initiation_normal(const Matrix3& s, Vector3* normal, double strength_factor) const {
    const double st = p_.tensile_strength * strength_factor;
    // Gershgorin: every eigenvalue lies in a disc |x - s_ii| <= sum_j!=i |s_ij|.
    const double b0 = s(0, 0) + std::abs(s(0, 1)) + std::abs(s(0, 2));
    const double b1 = s(1, 1) + std::abs(s(1, 0)) + std::abs(s(1, 2));
    const double b2 = s(2, 2) + std::abs(s(2, 0)) + std::abs(s(2, 1));
    if (b0 <= st && b1 <= st && b2 <= st) return false;
    Eigen::SelfAdjointEigenSolver<Matrix3> es;
    es.computeDirect(s); // eigenvalues ascending
    if (!(es.eigenvalues()(2) > st)) return false;
    if (normal) *normal = es.eigenvectors().col(2).normalized();
    return true;
}

void initiate_crack(ParticleState& state, const Vector3& normal, double crack_stiffness) {
    if (!(crack_stiffness > 0.0) || !std::isfinite(crack_stiffness)) {
        std::ostringstream msg;
        msg << "initiate_crack: crack stiffness k0 must be positive, got " << crack_stiffness << " Pa/m";
        throw std::invalid_argument(msg.str());
    }
    const double len = normal.norm();
    if (!(len > 0.0) || !std::isfinite(len))
        throw std::invalid_argument("initiate_crack: the crack normal must be a non-zero finite vector");
    CrackState& c = state.crack;
    const Vector3 n = normal / len;
    int k = 0;
    n.cwiseAbs().minCoeff(&k); // the axis least aligned with n
    const Vector3 s1 = n.cross(Vector3::Unit(k)).normalized();
    c.active = true;
    c.normal = n;
    c.tangent1 = s1;
    c.tangent2 = n.cross(s1);
    c.jump = c.frame().transpose() * (state.stress * n) / crack_stiffness;
    c.plastic_jump.setZero();
    c.accumulated_plastic_jump = 0.0;
    c.damage = 0.0;
}

void full_fracture_reset(ParticleState& state) {
    CrackState& c = state.crack;
    const Matrix3 p = Matrix3::Identity() - c.normal * c.normal.transpose();
    state.stress = p * state.stress * p;
    c.active = false;
    c.jump.setZero();
    c.plastic_jump.setZero();
    c.accumulated_plastic_jump = 0.0;
    c.damage = 0.0;
    c.full_fractures += 1;
}

int fracture_side(const Vector3& relative_velocity, const Vector3& normal) {
    return relative_velocity.dot(normal) >= 0.0 ? 1 : -1;
}

int neighbour_side(const Vector3& offset, const Vector3& normal, double plane_tolerance) {
    const double d = offset.dot(normal);
    if (std::abs(d) <= plane_tolerance * offset.norm() * normal.norm()) return 0;
    return d > 0.0 ? 1 : -1;
}

UpdateResult update_particle(const MaterialParameters& material, double effective_size, const Matrix3& strain_increment,
                             const Matrix3& spin_increment, ParticleState& state) {
    return FracturingModel(material).update(effective_size, strain_increment, spin_increment, state);
}

namespace {

// x = J^-1 b by the adjugate; false if J is (numerically) singular.
bool solve3(const Matrix3& m, const Vector3& b, Vector3& x) {
    Matrix3 adj;
    adj(0, 0) = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
    adj(0, 1) = m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2);
    adj(0, 2) = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
    adj(1, 0) = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
    adj(1, 1) = m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0);
    adj(1, 2) = m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2);
    adj(2, 0) = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
    adj(2, 1) = m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1);
    adj(2, 2) = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
    const double det = m(0, 0) * adj(0, 0) + m(0, 1) * adj(1, 0) + m(0, 2) * adj(2, 0);
    if (!(std::abs(det) > 1e-13 * m.norm() * adj.norm())) return false;
    x = adj * b / det;
    return x.allFinite();
}

// Traction continuity (eq. 5) with the bulk stress of eq. 8, in the crack frame, for the
// jump increment du of one step:
//     r(du) = t_tr - A du / H - t(u0 + du) = 0,   A = n.D_o.n = diag(M, G, G),
// t the crack law's traction. Newton with the crack law's tangent, steps cut at the
// open/closed kink and backtracked on |r|.
class TractionContinuity {
public:
    TractionContinuity(const CohesiveLaw& law, const IsotropicElasticity& bulk, double h, const CrackState& crack,
                       const Vector3& t_tr, const MaterialParameters& p)
        : law_(law),
          t_tr_(t_tr),
          a_(bulk.p_wave() / h, bulk.shear / h, bulk.shear / h),
          u0_(crack.jump),
          up0_(crack.plastic_jump),
          q0_(crack.accumulated_plastic_jump),
          secant_((1.0 - crack.damage) * law.stiffness()),
          // Residual scale: the larger of the tractions and the tensile strength. Near a
          // zero traction a purely relative measure would ask for more than the round-off
          // of t = (1 - D) k0 (u - u^p) allows (~eps k0 |u|); 1e-10 sigma_t is far below
          // anything physical.
          floor_(law.tensile_strength()),
          t_tr_norm_(t_tr.norm()),
          tolerance_(p.solver_tolerance),
          max_iterations_(p.solver_max_iterations) {}

    // Solves from the better of du = 0 and the coupled elastic predictor; if that fails,
    // from the traction-free crack. True if converged.
    bool solve() {
        start_elastic();
        bool ok = newton();
        if (!ok) {
            // Second start: the traction-free crack, du = H A^-1 t_tr. It is the solution
            // when the step breaks the particle completely, which is what happens beyond
            // the snap-back size (H > M u_nc / sigma_t), where the first start finds no root.
            const int first = it_;
            it_ = 0;
            du_ = t_tr_.cwiseQuotient(a_);
            evaluate(du_, cl_, r_);
            rel_ = relative(r_, cl_);
            ok = newton();
            it_ += first;
        }
        return ok;
    }

    const Vector3& jump_increment() const { return du_; }
    const CrackLawResult& crack_law() const { return cl_; }
    int iterations() const { return it_; }
    double residual() const { return rel_; }

private:
    void evaluate(const Vector3& du, CrackLawResult& c, Vector3& r) const {
        c = law_.evaluate(u0_ + du, up0_, q0_);
        r = t_tr_ - a_.cwiseProduct(du) - c.traction;
    }
    double relative(const Vector3& r, const CrackLawResult& c) const {
        return r.norm() / std::max(std::max(t_tr_norm_, c.traction.norm()), floor_);
    }

    // The better of du = 0 and the coupled elastic predictor, the exact solution if the
    // crack stays elastic (crack secant (1 - D) k0 in series with the bulk).
    void start_elastic() {
        du_.setZero();
        evaluate(du_, cl_, r_);
        const Vector3 e0 = u0_ - up0_;
        const Vector3 du_el = (t_tr_ - secant_ * e0).cwiseQuotient(a_ + Vector3::Constant(secant_));
        CrackLawResult cl_el;
        Vector3 r_el;
        evaluate(du_el, cl_el, r_el);
        if (r_el.norm() < r_.norm()) {
            du_ = du_el;
            cl_ = cl_el;
            r_ = r_el;
        }
        rel_ = relative(r_, cl_);
    }

    // Newton from du_ (in/out); true if converged.
    bool newton() {
        while (!(rel_ <= tolerance_) && it_ < max_iterations_) {
            Matrix3 jac = cl_.tangent;
            jac.diagonal() += a_;
            Vector3 delta;
            if (!solve3(jac, r_, delta)) { // singular tangent: use the elastic secant
                delta = r_.cwiseQuotient(a_ + Vector3::Constant(secant_));
            }
            double lambda = kink_cut(delta);
            // Backtracking on |r|: the (cut) Newton step unless it increases the residual.
            Vector3 du_new = du_, r_new;
            CrackLawResult cl_new;
            for (int ls = 0; ls < 8; ++ls) {
                du_new = du_ + lambda * delta;
                evaluate(du_new, cl_new, r_new);
                if (r_new.norm() < r_.norm()) break;
                lambda *= 0.5;
            }
            ++it_;
            du_ = du_new;
            cl_ = cl_new;
            r_ = r_new;
            rel_ = relative(r_, cl_);
        }
        return rel_ <= tolerance_ && du_.allFinite() && cl_.traction.allFinite();
    }

    // A step that opens a closed crack or closes an open one (sign change of the normal
    // elastic jump e_n = u_n - u^p_n) is cut just across the kink: the tangents of the
    // two sides differ by orders of magnitude (penalty vs softening) and full steps
    // across would cycle. Returns the step length factor.
    double kink_cut(const Vector3& delta) const {
        const double e_n = u0_(0) + du_(0) - up0_(0);
        const double e_n_new = e_n + delta(0);
        if (e_n != 0.0 && (e_n > 0.0) != (e_n_new > 0.0)) return std::min(1.0, (1.0 + 1e-6) * e_n / (e_n - e_n_new));
        return 1.0;
    }

    const CohesiveLaw& law_;
    const Vector3 t_tr_, a_, u0_, up0_;
    const double q0_, secant_, floor_, t_tr_norm_, tolerance_;
    const int max_iterations_;
    Vector3 du_ = Vector3::Zero(), r_ = Vector3::Zero();
    CrackLawResult cl_;
    double rel_ = 0.0;
    int it_ = 0;
};

// The crack frame turned with the material by the incremental rotation.
CrackState rotated(const CrackState& c, const Matrix3& rot) {
    CrackState out = c;
    if (!c.active) return out;
    const Vector3 n = (rot * c.normal).normalized();
    Vector3 s1 = rot * c.tangent1;
    s1 = (s1 - s1.dot(n) * n).normalized();
    out.normal = n;
    out.tangent1 = s1;
    out.tangent2 = n.cross(s1);
    return out;
}

} // namespace

UpdateResult FracturingModel::update(double h, const Matrix3& d_eps, const Matrix3& d_spin, ParticleState& state,
                                     double strength_factor) const {
    if (!(h > 0.0) || !std::isfinite(h)) {
        std::ostringstream msg;
        msg << "FracturingModel::update: effective size H must be positive, got " << h << " m";
        throw std::invalid_argument(msg.str());
    }
    if (!(strength_factor > 0.0) || !std::isfinite(strength_factor)) {
        std::ostringstream msg;
        msg << "FracturingModel::update: the strength factor must be positive, got " << strength_factor;
        throw std::invalid_argument(msg.str());
    }
    UpdateResult res;
    if (!d_eps.allFinite() || !d_spin.allFinite() || !state.stress.allFinite()) {
        res.converged = false;
        res.residual = std::numeric_limits<double>::max();
        return res;
    }

    // 1. Jaumann: rotate the stress and the crack frame with the material.
    const Matrix3 rot = incremental_rotation(d_spin);
    const Matrix3 sigma0 = sym(rotate_tensor(rot, state.stress));
    CrackState crack = rotated(state.crack, rot);

    // 2. Elastic trial.
    const Matrix3 sigma_tr = sigma0 + d_.stress(sym(d_eps));

    // 3. Intact particle: the cheap path, unless the criterion is violated.
    const bool initiated = !crack.active;
    Vector3 n_init;
    if (initiated && !initiation_normal(sigma_tr, &n_init, strength_factor)) {
        state.stress = sigma_tr;
        return res;
    }
    const CohesiveLaw law = strength_factor == 1.0 ? law_.resized(h) : law_.resized(h).strengthened(strength_factor);
    if (initiated) { // open the crack at the start of the step
        ParticleState start{sigma0, crack};
        initiate_crack(start, n_init, law.stiffness());
        crack = start.crack;
    }

    // 4. Traction continuity for the jump increment.
    const Matrix3 frame = crack.frame();
    const Vector3 n = crack.normal;
    TractionContinuity continuity(law, d_, h, crack, frame.transpose() * (sigma_tr * n), p_);
    const bool ok = continuity.solve();
    const double rel = continuity.residual();
    res.iterations = continuity.iterations();
    res.residual = std::isfinite(rel) ? rel : std::numeric_limits<double>::max();
    if (!ok) {
        // Failure: keep the start-of-step state (rotated), do not apply the increment.
        res.converged = false;
        state.stress = sigma0;
        if (state.crack.active) state.crack = crack;
        return res;
    }

    // 5. Commit: eq. 8 for the stress, the crack law's state for the crack.
    const Vector3& du = continuity.jump_increment();
    const CrackLawResult& cl = continuity.crack_law();
    const Vector3 du_global = frame * du;
    state.stress = sym(sigma_tr - d_.stress_of_dyad(n, du_global) / h);
    crack.jump = crack.jump + du;
    crack.plastic_jump = cl.plastic_jump;
    crack.accumulated_plastic_jump = cl.accumulated_plastic_jump;
    crack.damage = cl.damage;
    state.crack = crack;
    res.crack_initiated = initiated;
    if (cl.fully_damaged) {
        res.fully_fractured = true;
        res.fracture_normal = n;
        res.fracture_jump = crack.jump;
        full_fracture_reset(state);
    }
    return res;
}

} // namespace hmsph
