#include "hfb/orient/refine.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "hfb/orient/nelder_mead.hpp"

namespace hfb {
namespace {

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

LocalMinimum local_minimum(const NormalSet& normals, const Eigen::Matrix3d& start, double step,
                           double tolerance, int max_evaluations) {
  const auto objective = [&](const Eigen::Vector3d& w) {
    return alignment_objective(normals, rotation_from_vector(w) * start);
  };
  const NelderMeadResult m =
      nelder_mead(objective, Eigen::Vector3d::Zero(), step, tolerance, max_evaluations);
  return {rotation_from_vector(m.point) * start, m.value, m.evaluations};
}

Eigen::Matrix3d snap_to_axes(const NormalSet& normals, const Eigen::Matrix3d& rotation,
                             double angle) {
  const double min_major = std::cos(angle);
  // Kabsch: maximise sum_f A_f t_f . (Q m_f), m_f the rotated normal, t_f its nearest axis.
  Eigen::Matrix3d correlation = 1e-12 * normals.total_area * Eigen::Matrix3d::Identity();
  for (Eigen::Index i = 0; i < normals.size(); ++i) {
    const Eigen::Vector3d m = rotation * Eigen::Vector3d(normals.x[i], normals.y[i], normals.z[i]);
    Eigen::Index major = 0;
    if (m.cwiseAbs().maxCoeff(&major) < min_major) continue;
    correlation += normals.weight[i] * m * (m[major] > 0.0 ? 1.0 : -1.0) *
                   Eigen::Vector3d::Unit(major).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(correlation,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d v = svd.matrixV();
  if ((v * svd.matrixU().transpose()).determinant() < 0.0) v.col(2) = -v.col(2);
  return v * svd.matrixU().transpose() * rotation;
}

}  // namespace hfb
