// Coverage (the solid's surface lies on block surfaces) and containment (block surfaces lie
// in the solid), measured on deterministic samples with CGAL AABB trees.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Simple_cartesian.h>
#include <boost/iterator/function_output_iterator.hpp>
#include <tbb/parallel_for.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/validate/surface_sampling.hpp"

namespace hfb {
namespace validate_detail {
namespace {

/// Uniform in [0, 1) from the top 53 bits: the same on every standard library, unlike
/// std::uniform_real_distribution.
double unit_random(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

}  // namespace

SurfaceSamples sample_surface(const Mesh& mesh, const SurfaceSampling& sampling) {
  SurfaceSamples samples;
  const int face_count = static_cast<int>(mesh.faces.size());
  samples.samples_of_face.resize(face_count);
  std::vector<int> vertex_sample(mesh.vertices.size(), -1);
  std::vector<double> cumulative_area(face_count);
  double total_area = 0.0;
  for (int f = 0; f < face_count; ++f) {
    const Triangle& t = mesh.faces[f];
    for (int v : t) {
      if (vertex_sample[v] < 0) {
        vertex_sample[v] = static_cast<int>(samples.points.size());
        samples.points.push_back(mesh.vertices[v]);
      }
      samples.samples_of_face[f].push_back(vertex_sample[v]);
    }
    samples.samples_of_face[f].push_back(static_cast<int>(samples.points.size()));
    samples.points.push_back((mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) /
                             3.0);
    total_area += face_area(mesh, f);
    cumulative_area[f] = total_area;
  }
  if (total_area <= 0.0) return samples;
  std::mt19937_64 engine(sampling.seed);
  for (int i = 0; i < sampling.random_points; ++i) {
    const double target = unit_random(engine) * total_area;
    const auto it = std::upper_bound(cumulative_area.begin(), cumulative_area.end(), target);
    const int f =
        static_cast<int>(std::min<std::ptrdiff_t>(it - cumulative_area.begin(), face_count - 1));
    double u = unit_random(engine);
    double v = unit_random(engine);
    if (u + v > 1.0) {  // fold the square onto the triangle: uniform on it
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Triangle& t = mesh.faces[f];
    const Vec3& a = mesh.vertices[t[0]];
    samples.samples_of_face[f].push_back(static_cast<int>(samples.points.size()));
    samples.points.push_back(a + u * (mesh.vertices[t[1]] - a) + v * (mesh.vertices[t[2]] - a));
  }
  return samples;
}

SampleSummary summarise(const Mesh& mesh, const SurfaceSamples& samples,
                        const std::vector<double>& values, const std::vector<char>& failing) {
  SampleSummary summary;
  summary.samples = static_cast<int>(samples.points.size());
  summary.failing_samples = static_cast<int>(std::count(failing.begin(), failing.end(), 1));
  for (double value : values) summary.max_value = std::max(summary.max_value, value);
  double weighted_sum = 0.0;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const std::vector<int>& own = samples.samples_of_face[f];
    double sum = 0.0;
    int failing_count = 0;
    for (int s : own) {
      sum += values[s];
      failing_count += failing[s];
    }
    const double area = face_area(mesh, f);
    const double n = static_cast<double>(own.size());
    summary.total_area += area;
    summary.failing_area += area * failing_count / n;
    weighted_sum += area * sum / n;
  }
  if (summary.total_area > 0.0) summary.area_weighted_mean = weighted_sum / summary.total_area;
  return summary;
}

}  // namespace validate_detail

namespace {

using validate_detail::SampleSummary;
using validate_detail::SurfaceSamples;
// Distances use plain double arithmetic: they are compared with tolerances far above
// rounding, and exact predicates would make every query of a point lying exactly on a
// surface (the normal case here) fall back to exact arithmetic, ten times slower.
using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Tree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;

K::Point_3 to_point(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}

/// The non-degenerate faces of `meshes` as triangles.
Triangles triangles_of(const std::vector<Mesh>& meshes) {
  Triangles triangles;
  for (const Mesh& mesh : meshes) {
    for (const Triangle& t : mesh.faces) {
      K::Triangle_3 triangle(to_point(mesh.vertices[t[0]]), to_point(mesh.vertices[t[1]]),
                             to_point(mesh.vertices[t[2]]));
      if (!triangle.is_degenerate()) triangles.push_back(triangle);
    }
  }
  return triangles;
}

/// Distances to a fixed set of triangles.
class DistanceField {
 public:
  explicit DistanceField(Triangles triangles)
      : triangles_(std::move(triangles)), tree_(triangles_.begin(), triangles_.end()) {
    if (triangles_.empty()) return;
    // Built now, so that the parallel queries only read the tree.
    tree_.build();
    tree_.accelerate_distance_queries();
  }
  DistanceField(const DistanceField&) = delete;
  DistanceField& operator=(const DistanceField&) = delete;

  /// Distance from every point to the nearest triangle (infinite without triangles), in
  /// parallel.
  [[nodiscard]] std::vector<double> distances(const std::vector<Vec3>& points,
                                              double tolerance) const {
    std::vector<double> distance(points.size(), std::numeric_limits<double>::infinity());
    tbb::parallel_for(std::size_t{0}, points.size(),
                      [&](std::size_t i) { distance[i] = this->distance(points[i], tolerance); });
    return distance;
  }

  /// Distance from `point` to the nearest triangle (infinite without triangles). The samples
  /// checked mostly lie on a triangle: the triangles within `tolerance` are found by a box
  /// query, far cheaper than the nearest-point search, which only runs when none is.
  [[nodiscard]] double distance(const Vec3& point, double tolerance) const {
    if (const double near = distance_within(point, tolerance); near <= tolerance) return near;
    return nearest_distance(point);
  }

  /// Distance from `point` to the nearest triangle by a nearest-point search (infinite
  /// without triangles).
  [[nodiscard]] double nearest_distance(const Vec3& point) const {
    if (triangles_.empty()) return std::numeric_limits<double>::infinity();
    return std::sqrt(tree_.squared_distance(to_point(point)));
  }

  /// Distance from `point` to the nearest triangle within `tolerance` of it; infinite when
  /// none is.
  [[nodiscard]] double distance_within(const Vec3& point, double tolerance) const {
    double nearest = std::numeric_limits<double>::infinity();
    if (triangles_.empty()) return nearest;
    const K::Point_3 p = to_point(point);
    const CGAL::Bbox_3 around(point.x() - tolerance, point.y() - tolerance, point.z() - tolerance,
                              point.x() + tolerance, point.y() + tolerance, point.z() + tolerance);
    tree_.all_intersected_primitives(
        around, boost::make_function_output_iterator([&](Triangles::const_iterator t) {
          nearest = std::min(nearest, CGAL::squared_distance(p, *t));
        }));
    nearest = std::sqrt(nearest);
    return nearest <= tolerance ? nearest : std::numeric_limits<double>::infinity();
  }

 private:
  Triangles triangles_;
  Tree tree_;
};

}  // namespace

CoverageReport check_coverage(const Mesh& solid, const std::vector<Mesh>& blocks, double tolerance,
                              const SurfaceSampling& sampling) {
  const SurfaceSamples samples = validate_detail::sample_surface(solid, sampling);
  const std::vector<double> distance =
      DistanceField(triangles_of(blocks)).distances(samples.points, tolerance);
  std::vector<char> uncovered(distance.size());
  for (std::size_t i = 0; i < distance.size(); ++i) uncovered[i] = distance[i] > tolerance;
  const SampleSummary summary = validate_detail::summarise(solid, samples, distance, uncovered);

  const double diagonal = bounding_box_diagonal(solid);
  CoverageReport report;
  report.samples = summary.samples;
  report.uncovered_samples = summary.failing_samples;
  report.uncovered_fraction =
      summary.total_area > 0.0 ? summary.failing_area / summary.total_area : 0.0;
  report.max_distance = summary.max_value;
  report.mean_distance = summary.area_weighted_mean;
  report.max_distance_relative = diagonal > 0.0 ? report.max_distance / diagonal : 0.0;
  report.mean_distance_relative = diagonal > 0.0 ? report.mean_distance / diagonal : 0.0;
  for (std::size_t i = 0; i < uncovered.size(); ++i) {
    if (!uncovered[i]) continue;
    if (report.uncovered_points.size() == CoverageReport::max_points_kept) break;
    report.uncovered_points.push_back(samples.points[i]);
  }
  return report;
}

ContainmentReport check_containment(const Mesh& solid, const std::vector<Mesh>& blocks,
                                    double tolerance, const SurfaceSampling& sampling) {
  const DistanceField to_solid(triangles_of({solid}));
  // Exact ray casting, only for the samples not within the tolerance of the surface; it
  // builds its own tree when first needed.
  const auto solid_mesh = cgal::to_surface_mesh<cgal::InexactMesh>(solid);
  const CGAL::Side_of_triangle_mesh<cgal::InexactMesh, cgal::Epick> side(solid_mesh);

  double total_area = 0.0;
  for (const Mesh& block : blocks) total_area += surface_area(block);

  ContainmentReport report;
  double outside_area = 0.0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const double area = surface_area(blocks[b]);
    SurfaceSampling own = sampling;  // random points spread over the blocks by area
    own.random_points =
        total_area > 0.0 ? static_cast<int>(std::lround(sampling.random_points * area / total_area))
                         : 0;
    own.seed = sampling.seed + b;
    const SurfaceSamples samples = validate_detail::sample_surface(blocks[b], own);
    std::vector<double> distance(samples.points.size(), 0.0);
    std::vector<char> outside(distance.size(), 0);
    tbb::parallel_for(std::size_t{0}, distance.size(), [&](std::size_t i) {
      // Points near the surface count as inside whatever side they are on; only the distance
      // of those outside is reported.
      const Vec3& p = samples.points[i];
      if (to_solid.distance_within(p, tolerance) <= tolerance) return;
      if (side(cgal::Epick::Point_3(p.x(), p.y(), p.z())) != CGAL::ON_UNBOUNDED_SIDE) return;
      const double d = to_solid.nearest_distance(p);
      outside[i] = d > tolerance;
      if (outside[i]) distance[i] = d;
    });
    const SampleSummary summary = validate_detail::summarise(blocks[b], samples, distance, outside);
    BlockContainment& block = report.blocks.emplace_back();
    block.samples = summary.samples;
    block.outside_samples = summary.failing_samples;
    block.outside_fraction =
        summary.total_area > 0.0 ? summary.failing_area / summary.total_area : 0.0;
    block.max_distance = summary.max_value;
    report.samples += block.samples;
    report.outside_samples += block.outside_samples;
    report.max_distance = std::max(report.max_distance, block.max_distance);
    outside_area += summary.failing_area;
  }
  report.outside_fraction = total_area > 0.0 ? outside_area / total_area : 0.0;
  const double diagonal = bounding_box_diagonal(solid);
  report.max_distance_relative = diagonal > 0.0 ? report.max_distance / diagonal : 0.0;
  return report;
}

}  // namespace hfb
