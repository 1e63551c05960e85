#include "hfb/orient/normal_set.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hfb/core/error.hpp"

namespace hfb {
namespace {

/// Cube-map cell of a unit vector: major axis and sign pick the cube face, the other two
/// coordinates divided by the major one pick the cell on it.
std::size_t cube_map_cell(const Vec3& n, int bins_per_edge) {
  int major = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(n[k]) > std::abs(n[major])) major = k;
  }
  const double scale = 1.0 / std::abs(n[major]);
  const auto bin = [&](double coordinate) {
    const double t = 0.5 * (coordinate * scale + 1.0) * bins_per_edge;
    return static_cast<std::size_t>(std::clamp(static_cast<int>(t), 0, bins_per_edge - 1));
  };
  const std::size_t face = 2 * static_cast<std::size_t>(major) + (n[major] < 0.0 ? 1 : 0);
  const auto edge = static_cast<std::size_t>(bins_per_edge);
  return (face * edge + bin(n[(major + 1) % 3])) * edge + bin(n[(major + 2) % 3]);
}

/// Column-wise set from unit normals and weights.
NormalSet make_set(const std::vector<Vec3>& normals, const std::vector<double>& weights,
                   double total_area) {
  NormalSet set;
  const auto count = static_cast<Eigen::Index>(normals.size());
  set.x.resize(count);
  set.y.resize(count);
  set.z.resize(count);
  set.weight.resize(count);
  for (Eigen::Index i = 0; i < count; ++i) {
    set.x[i] = normals[i].x();
    set.y[i] = normals[i].y();
    set.z[i] = normals[i].z();
    set.weight[i] = weights[i];
  }
  set.total_area = total_area;
  return set;
}

}  // namespace

NormalSet face_normals(const Mesh& mesh) {
  std::vector<Vec3> normals;
  std::vector<double> areas;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Vec3 area_vec = area_vector(mesh, f);
    const double twice_area = area_vec.norm();
    if (twice_area > 0.0) {
      normals.push_back(area_vec / twice_area);
      areas.push_back(0.5 * twice_area);
    }
  }
  if (normals.empty()) {
    throw InputError("orientation: none of the mesh's " + std::to_string(mesh.faces.size()) +
                     " faces has a positive area, so there is no surface normal to align; "
                     "check that the input is a triangle mesh of a solid");
  }
  NormalSet set = make_set(normals, areas, 0.0);
  // Summed exactly as alignment_objective sums, so that an axis-aligned model gives 1.
  set.total_area = set.weight.sum();
  return set;
}

NormalSet binned_normals(const NormalSet& normals, int bins_per_edge) {
  const std::size_t cells = 6 * static_cast<std::size_t>(bins_per_edge) * bins_per_edge;
  std::vector<Vec3> area_sums(cells, Vec3::Zero());
  for (Eigen::Index i = 0; i < normals.size(); ++i) {
    const Vec3 n(normals.x[i], normals.y[i], normals.z[i]);
    area_sums[cube_map_cell(n, bins_per_edge)] += normals.weight[i] * n;
  }
  std::vector<Vec3> directions;
  std::vector<double> weights;
  for (const Vec3& sum : area_sums) {
    // Normals in one cell lie within 90 degrees of each other, so a used cell's sum is not 0.
    const double length = sum.norm();
    if (length > 0.0) {
      directions.push_back(sum / length);
      weights.push_back(length);
    }
  }
  return make_set(directions, weights, normals.total_area);
}

double alignment_objective(const NormalSet& n, const Eigen::Matrix3d& r) {
  const double sum = (n.weight * ((r(0, 0) * n.x + r(0, 1) * n.y + r(0, 2) * n.z).abs() +
                                  (r(1, 0) * n.x + r(1, 1) * n.y + r(1, 2) * n.z).abs() +
                                  (r(2, 0) * n.x + r(2, 1) * n.y + r(2, 2) * n.z).abs()))
                         .sum();
  return sum / n.total_area;
}

}  // namespace hfb
