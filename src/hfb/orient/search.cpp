#include "hfb/orient/search.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include "hfb/orient/rotation.hpp"

namespace hfb {
namespace {

/// Right-handed rows (e1, e2, u): a rotation taking u to +z.
Eigen::Matrix3d frame_for_vertical(const Eigen::Vector3d& u) {
  int least = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(u[k]) < std::abs(u[least])) least = k;
  }
  const Eigen::Vector3d axis = Eigen::Vector3d::Unit(least);
  const Eigen::Vector3d e1 = (axis - axis.dot(u) * u).normalized();
  Eigen::Matrix3d frame;
  frame.row(0) = e1;
  frame.row(1) = u.cross(e1);
  frame.row(2) = u;
  return frame;
}

double twist_radians(int t, int twists) {
  return 0.5 * std::numbers::pi * t / twists;
}

/// Objectives of all twists about one axis (rotations Rz(twist) * frame). Row 2 is the same
/// for all, so its term is shared; rows 0 and 1 turn in the plane of the frame's first two.
void axis_objectives(const NormalSet& n, const Eigen::Matrix3d& frame, int twists,
                     double* objectives) {
  const Eigen::ArrayXd p = frame(0, 0) * n.x + frame(0, 1) * n.y + frame(0, 2) * n.z;
  const Eigen::ArrayXd q = frame(1, 0) * n.x + frame(1, 1) * n.y + frame(1, 2) * n.z;
  const double vertical =
      (n.weight * (frame(2, 0) * n.x + frame(2, 1) * n.y + frame(2, 2) * n.z).abs()).sum();
  for (int t = 0; t < twists; ++t) {
    const double c = std::cos(twist_radians(t, twists)), s = std::sin(twist_radians(t, twists));
    const double horizontal = (n.weight * ((c * p - s * q).abs() + (s * p + c * q).abs())).sum();
    objectives[t] = (vertical + horizontal) / n.total_area;
  }
}

}  // namespace

Eigen::Vector3d fibonacci_direction(int i, int n) {
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - (i + 0.5) / n;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double longitude = golden_angle * i;
  return {r * std::cos(longitude), r * std::sin(longitude), z};
}

Eigen::Matrix3d sample_rotation(const SearchGrid& grid, int index) {
  const Eigen::Vector3d axis = fibonacci_direction(index / grid.twists, grid.directions);
  const double twist = twist_radians(index % grid.twists, grid.twists);
  return Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
         frame_for_vertical(axis);
}

std::vector<double> search_objectives(const NormalSet& normals, const SearchGrid& grid) {
  std::vector<double> objectives(static_cast<std::size_t>(grid.directions) * grid.twists);
  tbb::parallel_for(0, grid.directions, [&](int d) {
    const Eigen::Matrix3d frame = frame_for_vertical(fibonacci_direction(d, grid.directions));
    axis_objectives(normals, frame, grid.twists,
                    objectives.data() + static_cast<std::size_t>(d) * grid.twists);
  });
  return objectives;
}

std::vector<Eigen::Matrix3d> best_distinct_samples(const std::vector<double>& objectives,
                                                   const SearchGrid& grid, int count,
                                                   double separation) {
  std::vector<int> order(objectives.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return objectives[a] < objectives[b]; });
  std::vector<Eigen::Matrix3d> chosen;
  for (int index : order) {
    if (static_cast<int>(chosen.size()) == count) break;
    const Eigen::Matrix3d rotation = sample_rotation(grid, index);
    const bool distinct = std::none_of(chosen.begin(), chosen.end(), [&](const auto& other) {
      return angle_modulo_cube(rotation, other) < separation;
    });
    if (distinct) chosen.push_back(rotation);
  }
  return chosen;
}

}  // namespace hfb
