// The organic blob: a metaball surface meshed by CGAL's Delaunay surface mesher.
//
// Determinism: the mesher's own initial points come from a time-seeded global random
// generator, so the initial surface points are computed here from `seed` instead; and the
// triangulation's vertices and cells carry time stamps, so that CGAL orders handles by
// creation rather than by memory address (as Mesh_3 does for the same reason).
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_with_circumcenter_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Robust_circumcenter_traits_3.h>
#include <CGAL/Surface_mesh_cell_base_3.h>
#include <CGAL/Surface_mesh_default_criteria_3.h>
#include <CGAL/Surface_mesh_vertex_base_3.h>
#include <CGAL/make_surface_mesh.h>

#include "hfb/core/error.hpp"
#include "hfb/core/random.hpp"
#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/shapes/option_checks.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb::shapes {
namespace {

// A vertex or cell base whose handles compare by creation order (see Time_stamper.h).
template <class Base>
class TimeStamped : public Base {
 public:
  using Has_timestamp = CGAL::Tag_true;
  template <class Tds>
  struct Rebind_TDS {
    using Other = TimeStamped<typename Base::template Rebind_TDS<Tds>::Other>;
  };
  using Base::Base;

  [[nodiscard]] std::size_t time_stamp() const { return time_stamp_; }
  void set_time_stamp(std::size_t stamp) { time_stamp_ = stamp; }

 private:
  std::size_t time_stamp_ = static_cast<std::size_t>(-1);
};

using Kernel = cgal::Epick;
using Traits = CGAL::Robust_circumcenter_traits_3<Kernel>;
using VertexBase = TimeStamped<CGAL::Surface_mesh_vertex_base_3<Traits>>;
using CellBase = CGAL::Delaunay_triangulation_cell_base_with_circumcenter_3<
    Traits, TimeStamped<CGAL::Surface_mesh_cell_base_3<Traits>>>;
using Triangulation =
    CGAL::Delaunay_triangulation_3<Traits,
                                   CGAL::Triangulation_data_structure_3<VertexBase, CellBase>>;
using Complex = CGAL::Complex_2_in_triangulation_3<Triangulation>;
using Point = Kernel::Point_3;

// A spheroid metaball: `axis` is a unit vector, `along` and `across` the radii of the surface
// it makes on its own (model units).
struct Spheroid {
  Vec3 center;
  Vec3 axis;
  double along;
  double across;

  // Squared distance scaled so that the spheroid's own surface is at 1.
  [[nodiscard]] double scaled_squared_distance(const Vec3& p) const {
    const Vec3 d = p - center;
    const double a = d.dot(axis);
    return a * a / (along * along) + (d.squaredNorm() - a * a) / (across * across);
  }
};

// Field = threshold - sum of (1 - q/2)^3 over the spheroids reaching p: negative inside. The
// kernel has compact support (q < 2) and needs only + - * /, so it is the same everywhere.
class Metaballs {
 public:
  explicit Metaballs(double thickness) {
    const double half = 0.5 * thickness;
    spheroids_ = {
        {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 1.0, 0.7},                           // body
        {{0.95, 0.0, 0.55}, {1.0, 0.0, 0.0}, 0.45, 0.45},                       // head
        {{1.0, 0.1, 1.05}, Vec3(0.3, 1.0, 0.0).normalized(), half, 0.32},       // ear
        {{-0.2, 0.95, -0.1}, Vec3(-0.25, 1.0, -0.3).normalized(), 0.55, half},  // arm
    };
  }

  [[nodiscard]] double operator()(const Vec3& p) const {
    constexpr double threshold = 0.125;  // (1 - 1/2)^3: a lone spheroid's surface is at q = 1
    double sum = 0.0;
    for (const Spheroid& s : spheroids_) {
      const double t = 1.0 - 0.5 * s.scaled_squared_distance(p);
      if (t > 0.0) sum += t * t * t;
    }
    return threshold - sum;
  }
  [[nodiscard]] const std::vector<Spheroid>& spheroids() const { return spheroids_; }

 private:
  std::vector<Spheroid> spheroids_;
};

// In [-1, 1): twice a uniform [0, 1) number, exactly.
double symmetric_unit(SplitMix64& random) {
  return 2.0 * random.uniform() - 1.0;
}

Vec3 random_direction(SplitMix64& random) {
  while (true) {  // rejection sampling in the unit ball: uniform, and no trigonometry
    const Vec3 p(symmetric_unit(random), symmetric_unit(random), symmetric_unit(random));
    const double squared = p.squaredNorm();
    if (squared > 1e-4 && squared <= 1.0) return p / std::sqrt(squared);
  }
}

// The first surface crossing on the ray from `inside` along `direction`: marched in small
// steps (so that thin parts are not jumped over), then bisected.
Vec3 first_crossing(const Metaballs& field, const Vec3& inside, const Vec3& direction,
                    double reach) {
  constexpr double step = 0.01;  // model units, well below the thinnest part (0.08)
  double near = 0.0;
  double far = step;
  while (field(inside + far * direction) < 0.0 && far < reach) {
    near = far;
    far += step;
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (near + far);
    (field(inside + mid * direction) < 0.0 ? near : far) = mid;
  }
  return inside + near * direction;
}

// Surface points on every spheroid, so that the mesher starts with all the parts, thin ones
// included.
std::vector<Point> initial_points(const Metaballs& field, double reach, std::uint64_t seed) {
  constexpr int rays_per_spheroid = 8;
  SplitMix64 random(seed);
  std::vector<Point> points;
  for (const Spheroid& s : field.spheroids()) {
    for (int i = 0; i < rays_per_spheroid; ++i) {
      const Vec3 p = first_crossing(field, s.center, random_direction(random), reach);
      points.emplace_back(p.x(), p.y(), p.z());
    }
  }
  return points;
}

// The mesher guarantees the topology only for fine enough sampling: never return a mesh that
// is not one closed genus-0 surface.
void check_closed_sphere(const cgal::InexactMesh& mesh, const BlobOptions& o) {
  const auto euler = static_cast<long>(mesh.number_of_vertices()) -
                     static_cast<long>(mesh.number_of_edges()) +
                     static_cast<long>(mesh.number_of_faces());
  std::vector<std::size_t> component(mesh.number_of_faces());
  const std::size_t components =
      CGAL::Polygon_mesh_processing::connected_components(mesh, CGAL::make_property_map(component));
  if (mesh.is_empty() || !CGAL::is_closed(mesh) || components != 1 || euler != 2) {
    throw Error("blob: the surface mesher returned " + std::to_string(components) +
                " components with Euler characteristic " + std::to_string(euler) +
                " instead of one closed sphere (resolution " + std::to_string(o.resolution) +
                ", thickness " + detail::format_number(o.thickness) + ", seed " +
                std::to_string(o.seed) + "); try another seed, and please report it");
  }
}

}  // namespace

Mesh blob(const BlobOptions& o) {
  detail::require(o.thickness >= 0.08 && o.thickness <= 0.4, "blob", "thickness", o.thickness,
                  "in [0.08, 0.4] model units");
  detail::require_in("blob", "resolution", o.resolution, 4, 400);

  const Metaballs field(o.thickness);
  constexpr double reach = 2.5;  // model units: the bounding sphere's radius, about the origin
  Triangulation triangulation;
  const std::vector<Point> seeds = initial_points(field, reach, o.seed);
  triangulation.insert(seeds.begin(), seeds.end());
  Complex complex(triangulation);

  const CGAL::Implicit_surface_3<Traits> surface(
      [&field](const Point& p) { return field(Vec3(p.x(), p.y(), p.z())); },
      Kernel::Sphere_3(CGAL::ORIGIN, reach * reach), 1e-6);
  // Facet angles of at least 30 degrees and circumradii at most `size`; the surface within a
  // tenth of the size or of the thickness from each facet, which refines the thin parts
  // enough for them to keep their topology even on coarse meshes.
  const double size = 2.0 / o.resolution;
  const double distance = 0.1 * std::min(size, o.thickness);
  const CGAL::Surface_mesh_default_criteria_3<Triangulation> criteria(30.0, size, distance);
  CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_tag(), 0);

  cgal::InexactMesh result;
  CGAL::facets_in_complex_2_to_triangle_mesh(complex, result);
  check_closed_sphere(result, o);
  if (!CGAL::Polygon_mesh_processing::is_outward_oriented(result)) {
    CGAL::Polygon_mesh_processing::reverse_face_orientations(result);
  }
  return cgal::from_surface_mesh(result);
}

}  // namespace hfb::shapes
