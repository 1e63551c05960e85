// Whether a matrix given as the rotation to the milling frame is one (internal to the
// validator: validate_decomposition and the decomposition.json reader both check it).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "hfb/validate/printf_string.hpp"

namespace hfb::validate_detail {

/// nullopt for a proper rotation (orthonormal to 1e-9, determinant +1); otherwise what is
/// wrong with it.
inline std::optional<std::string> rotation_problem(const Eigen::Matrix3d& r) {
  const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (r.allFinite() && orthogonality <= 1e-9 && r.determinant() > 0.0) return std::nullopt;
  return printf_string(
      "is not a rotation (|R^T R - I| = %.3g, det = %.6g): give an orthonormal matrix with "
      "determinant +1",
      orthogonality, r.determinant());
}

}  // namespace hfb::validate_detail
