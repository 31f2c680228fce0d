// The fracturing SPH particle: embedded-crack bridging of the paper, eqs. 1-8, the crack
// initiation and the full-fracture reset (doc/physics.md sections 2 and 4).
//
// Usage (the YADE layer, per particle and step):
//   FracturingModel model(material);                 // validates once; thread-safe, const
//   Matrix3 d_eps = mechanical_strain_increment(sym(L) * dt, d_eps_sh);
//   UpdateResult res = model.update(H, d_eps, skw(L) * dt, state);
//   if (res.fully_fractured) { side = fracture_side(v_i - v_mean, res.fracture_normal);
//                              sever every neighbour j with
//                              severs_interaction(x_j - x_i, res.fracture_normal, side); }
#pragma once

#include "hmsph/physics/cohesive_law.hpp"
#include "hmsph/physics/elasticity.hpp"
#include "hmsph/physics/material.hpp"
#include "hmsph/physics/types.hpp"

namespace hmsph {

/// The embedded crack of one particle. Vectors in the crack frame are (n, s1, s2)
/// components; the frame itself is stored in the global frame and turns with the
/// particle's spin (so n is fixed relative to the material while the crack lives).
struct CrackState {
    bool active = false;                    ///< a crack exists
    Vector3 normal = Vector3::UnitX();      ///< n, unit (global frame)
    Vector3 tangent1 = Vector3::UnitY();    ///< s1, unit, normal to n (global frame)
    Vector3 tangent2 = Vector3::UnitZ();    ///< s2 = n x s1 (global frame)
    Vector3 jump = Vector3::Zero();         ///< u = (u_n, u_s1, u_s2), crack frame [m]
    Vector3 plastic_jump = Vector3::Zero(); ///< plastic jump vector, crack frame [m]
    double accumulated_plastic_jump = 0.0;  ///< u^p of eqs. 12-13 [m]
    double damage = 0.0;                    ///< D in [0, 1) [-]
    int full_fractures = 0;                 ///< times D reached 1 (and the crack was reset)

    /// The rotation whose columns are n, s1, s2 (crack frame -> global).
    Matrix3 frame() const {
        Matrix3 f;
        f << normal, tangent1, tangent2;
        return f;
    }
};

/// What the YADE layer stores per particle.
struct ParticleState {
    Matrix3 stress = Matrix3::Zero(); ///< Cauchy stress sigma = sigma_o (eq. 4) [Pa]
    CrackState crack;
};

/// Outcome of one particle update. All fields are finite.
struct UpdateResult {
    bool converged = true;                     ///< false: the state was left as at the start of the step
                                               ///< (rotated by the spin), the strain increment not applied
    int iterations = 0;                        ///< Newton iterations for traction continuity: 0 if intact or
                                               ///< if the coupled elastic predictor is exact; if the first
                                               ///< start fails, the traction-free restart's are added
                                               ///< (so up to 2 x solver_max_iterations)
    double residual = 0.0;                     ///< relative residual |sigma n - t| / max(|sigma_tr n|, |t|, sigma_t^0)
    bool crack_initiated = false;              ///< an intact particle opened a crack this step
    bool fully_fractured = false;              ///< D reached 1 this step; the crack was reset
    Vector3 fracture_normal = Vector3::Zero(); ///< n of that crack (global), for severing
    Vector3 fracture_jump = Vector3::Zero();   ///< its jump u at full fracture (crack frame) [m]
};

/// A material's fracturing-particle model. Construct once (it validates the parameters);
/// all methods are const and thread-safe.
class FracturingModel {
public:
    explicit FracturingModel(const MaterialParameters& material);

    const MaterialParameters& parameters() const { return p_; }
    const IsotropicElasticity& elasticity() const { return d_; }
    /// The crack law for effective size H (throws for H <= 0).
    CohesiveLaw cohesive_law(double effective_size) const { return law_.resized(effective_size); }

    /// One step of the particle (updated Lagrangian, doc/physics.md sections 1-4):
    ///  1. Jaumann rotation of sigma and of the crack frame by the spin increment W;
    ///  2. elastic trial sigma_tr = sigma + D_o : d_eps;
    ///  3. intact: if the crack criterion holds (initiation_normal), stop; otherwise open a
    ///     crack normal to the major principal stress of sigma_tr (crack_initiated);
    ///  4. cracked: Newton on the jump increment du (3 unknowns, crack frame) for traction
    ///     continuity t(u + du) = sigma(du) n (eq. 5), sigma(du) = sigma_tr - D_o :
    ///     sym(n (x) du) / H (eq. 8), to the relative residual solver_tolerance within
    ///     solver_max_iterations (the crack law's return mapping inside each evaluation).
    ///     Starts from the better of du = 0 and the coupled elastic predictor; steps are cut
    ///     at the open/closed kink and backtracked; if that fails, a second Newton starts
    ///     from the traction-free crack du = H A^-1 sigma_tr n (full fracture);
    ///  5. D reached 1: full_fracture_reset (fully_fractured; the old n in the result).
    /// d_eps: mechanical strain increment sym(L dt), the eigenstrain already removed
    /// (mechanical_strain_increment); d_spin: skw(L dt). effective_size: H = V/S [m].
    /// Throws std::invalid_argument for H <= 0. Non-finite input: converged = false.
    /// strength_factor: this particle's strengths and fracture energies over the
    /// material's (CohesiveLaw::strengthened; 1 without scatter); throws unless > 0.
    UpdateResult update(double effective_size, const Matrix3& strain_increment, const Matrix3& spin_increment,
                        ParticleState& state, double strength_factor = 1.0) const;

    /// Crack criterion of an intact particle: eq. 10 (undamaged) on the plane normal to
    /// the major principal stress, where t_s = 0, i.e. sigma_1 > sigma_t^0. Returns true
    /// and the normal (unit eigenvector of sigma_1) if violated. A Gershgorin bound skips
    /// the eigen-solve for stresses well inside.
    bool initiation_normal(const Matrix3& stress, Vector3* normal = nullptr, double strength_factor = 1.0) const;

private:
    MaterialParameters p_;
    IsotropicElasticity d_;
    CohesiveLaw law_; // for H = 1 m; resized per call
};

/// Convenience: FracturingModel(material).update(...). Validates every call.
UpdateResult update_particle(const MaterialParameters& material, double effective_size, const Matrix3& strain_increment,
                             const Matrix3& spin_increment, ParticleState& state);

/// Opens a crack of normal n (normalised here) in `state`: builds the crack frame
/// (tangents from n only, so deterministic), zero plastic jump and damage, and the
/// elastic jump u = t / k0 that carries the current traction t = sigma n, so that
/// traction continuity holds at once (no kappa-dependent stress drop at initiation).
void initiate_crack(ParticleState& state, const Vector3& normal, double crack_stiffness);

/// The particle's part of the full fracture (doc/physics.md section 4): sigma <- P sigma P with
/// P = I - n (x) n (zero traction across the old plane, sigma n = 0; in-plane stress
/// kept), then D = 0, jump and plastic jump 0, crack inactive, full_fractures + 1.
void full_fracture_reset(ParticleState& state);

/// The side of the old crack plane the particle joins: "the side it has moved towards".
/// relative_velocity = v_i - (mean velocity of its neighbourhood); returns +1 if
/// relative_velocity . n >= 0 (ties go to +n), else -1.
int fracture_side(const Vector3& relative_velocity, const Vector3& normal);

/// Side of the plane (through x_i, normal n) on which a neighbour at offset x_j - x_i
/// lies: +1, -1, or 0 when |offset . n| <= plane_tolerance |offset| (in the plane).
int neighbour_side(const Vector3& offset, const Vector3& normal, double plane_tolerance = 1e-9);

/// True if the interaction with the neighbour at `offset` = x_j - x_i is to be removed
/// for good when the particle joins `side`: the neighbour lies strictly on the other side.
/// Neighbours in the plane are kept.
inline bool severs_interaction(const Vector3& offset, const Vector3& normal, int side) {
    return neighbour_side(offset, normal) == -side;
}

} // namespace hmsph
