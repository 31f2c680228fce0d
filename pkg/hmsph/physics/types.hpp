// hmsph physics core: the fixed-size Eigen types used throughout.
// Plain C++17 over Eigen 3; no YADE type. All quantities in SI units (Pa, m, s, kg, N/m).
#pragma once

#include <Eigen/Core>

namespace hmsph {

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;

/// sym(A) = (A + A^T) / 2
inline Matrix3 sym(const Matrix3& a) {
    return 0.5 * (a + a.transpose());
}
/// skw(A) = (A - A^T) / 2
inline Matrix3 skw(const Matrix3& a) {
    return 0.5 * (a - a.transpose());
}

} // namespace hmsph
