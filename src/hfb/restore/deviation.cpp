#include "hfb/restore/deviation.hpp"

#include <algorithm>
#include <cmath>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <tbb/parallel_for.h>

#include "hfb/core/random.hpp"
#include "hfb/mesh/cgal_mesh.hpp"

namespace hfb {
namespace {

using K = cgal::Epick;
using Triangle3 = K::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle3>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 to_point(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}

std::vector<Triangle3> triangles_of(const Mesh& mesh) {
  std::vector<Triangle3> triangles;
  triangles.reserve(mesh.faces.size());
  for (const Triangle& t : mesh.faces) {
    triangles.emplace_back(to_point(mesh.vertices[t[0]]), to_point(mesh.vertices[t[1]]),
                           to_point(mesh.vertices[t[2]]));
  }
  return triangles;
}

// Area-weighted random points on the mesh (deterministic for a seed).
std::vector<Vec3> random_samples(const Mesh& mesh, int count, std::uint64_t seed) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.faces.size());
  double total = 0.0;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    total += face_area(mesh, f);
    cumulative.push_back(total);
  }
  std::vector<Vec3> points;
  if (total <= 0.0) return points;
  SplitMix64 rng(seed);
  points.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double pick = rng.uniform() * total;
    const auto face = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        mesh.faces.size() - 1);
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const Triangle& t = mesh.faces[face];
    points.push_back((1.0 - r1) * mesh.vertices[t[0]] + r1 * (1.0 - r2) * mesh.vertices[t[1]] +
                     r1 * r2 * mesh.vertices[t[2]]);
  }
  return points;
}

std::vector<Vec3> vertices_and_centroids(const Mesh& mesh) {
  std::vector<Vec3> points;
  for (const Triangle& t : mesh.faces) {
    points.push_back((mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0);
  }
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const Triangle& t : mesh.faces) {
    for (int v : t) used[v] = 1;
  }
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (used[v]) points.push_back(mesh.vertices[v]);
  }
  return points;
}

std::vector<double> distances(const std::vector<Vec3>& points, const Tree& tree) {
  std::vector<double> result(points.size());
  tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t i) {
    result[i] = std::sqrt(CGAL::to_double(tree.squared_distance(to_point(points[i]))));
  });
  return result;
}

struct OneSided {
  double mean = 0.0;
  double max = 0.0;
};

// Distances from the samples of `from` to the surface of `to`.
OneSided one_sided(const Mesh& from, const Mesh& to, const DeviationOptions& options) {
  const std::vector<Triangle3> triangles = triangles_of(to);
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  OneSided result;
  const std::vector<double> random =
      distances(random_samples(from, options.samples, options.seed), tree);
  for (double d : random) {
    result.mean += d;
    result.max = std::max(result.max, d);
  }
  if (!random.empty()) result.mean /= static_cast<double>(random.size());
  const std::vector<double> fixed = distances(vertices_and_centroids(from), tree);
  for (double d : fixed) result.max = std::max(result.max, d);
  if (random.empty() && !fixed.empty()) {
    for (double d : fixed) result.mean += d;
    result.mean /= static_cast<double>(fixed.size());
  }
  return result;
}

}  // namespace

Deviation surface_deviation(const Mesh& surface, const Mesh& reference,
                            const DeviationOptions& options) {
  Deviation result;
  result.diagonal = bounding_box_diagonal(reference);
  if (surface.empty() || reference.empty() || result.diagonal <= 0.0) return result;
  const OneSided forward = one_sided(surface, reference, options);
  const OneSided backward = one_sided(reference, surface, options);
  result.mean_relative = std::max(forward.mean, backward.mean) / result.diagonal;
  result.max_relative = std::max(forward.max, backward.max) / result.diagonal;
  return result;
}

}  // namespace hfb
