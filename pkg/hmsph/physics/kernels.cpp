#include "hmsph/physics/kernels.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <stdexcept>
#include <string>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hmsph {

namespace {

void require_positive(const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
        std::ostringstream msg;
        msg << name << " must be positive and finite, got " << value;
        throw std::invalid_argument(msg.str());
    }
}

} // namespace

double smoothing_length(double ratio, double spacing) {
    require_positive("smoothing length ratio (h / spacing)", ratio);
    require_positive("particle spacing [m]", spacing);
    return ratio * spacing;
}

void Kernel::invalid_smoothing_length(double h) {
    require_positive("smoothing length h [m]", h);
    throw std::logic_error("Kernel: invalid_smoothing_length called for a valid h"); // not reached
}

Matrix3 correction_matrix(const Matrix3& moment, bool* applied, double max_condition) {
    if (applied) *applied = false;
    if (!moment.allFinite()) return Matrix3::Identity();
    // Inverse by the adjugate: cheap, and it gives the condition number for free.
    Matrix3 adj;
    const Matrix3& m = moment;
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
    // cond_F = |M|_F |M^-1|_F = |M|_F |adj M|_F / |det M|. A physical neighbourhood has
    // det > 0 (M is close to a positive multiple of a rotation-free matrix).
    const double scale = m.norm() * adj.norm();
    if (!(det > 0.0) || !(scale <= max_condition * det)) return Matrix3::Identity();
    const Matrix3 inv = adj / det;
    if (!inv.allFinite()) return Matrix3::Identity();
    if (applied) *applied = true;
    return inv;
}

Matrix3 bounded_correction_matrix(const Matrix3& moment, double min_singular_value) {
    if (!(min_singular_value > 0.0 && min_singular_value <= 1.0))
        throw std::invalid_argument("bounded_correction_matrix: min_singular_value must be in (0, 1], got " +
                                    std::to_string(min_singular_value));
    if (!moment.allFinite()) return Matrix3::Identity();
    // Fast path: a well-conditioned neighbourhood, whose inverse is already bounded.
    bool applied = false;
    const Matrix3 inv = correction_matrix(moment, &applied, kDefaultMaxCorrectionCondition);
    // |B|_2 <= |B|_F; |B|_F <= 1/floor is enough, and |M^-1|_2 = 1/s_min.
    if (applied && inv.norm() <= 1.0 / min_singular_value) return inv;
    Eigen::JacobiSVD<Matrix3> svd(moment, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vector3 s = svd.singularValues().cwiseMax(min_singular_value);
    const Matrix3 b = svd.matrixV() * s.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
    return b.allFinite() ? b : Matrix3::Identity();
}
bool quadratic_correction_rows(const Matrix9& moment, double h, Matrix39& rows, double min_rcond) {
    if (!moment.allFinite() || !(h > 0.0)) return false;
    // The blocks of A scale as 1 (gradient-gradient), h (mixed) and h^2 (Hessian-Hessian).
    // A' = D A D with D = diag(1, 1, 1, 1/h, ..., 1/h) has all blocks of order one, and
    // A^-1 = D A'^-1 D, whose first three rows are those of A'^-1 times D.
    Vector9 d;
    d << 1, 1, 1, 1 / h, 1 / h, 1 / h, 1 / h, 1 / h, 1 / h;
    const Matrix9 scaled = d.asDiagonal() * moment * d.asDiagonal();
    const Eigen::PartialPivLU<Matrix9> lu(scaled);
    if (!(lu.rcond() >= min_rcond)) return false;
    const Matrix39 r = lu.inverse().topRows<3>() * d.asDiagonal();
    if (!r.allFinite()) return false;
    rows = r;
    return true;
}

} // namespace hmsph
