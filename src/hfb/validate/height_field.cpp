// Height-field check of one block: every face that faces against the milling direction
// must lie in the base plane. The sign of a face's projection is decided exactly; the
// tolerances then only widen what counts as vertical or as in the base plane.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "hfb/validate/checks.hpp"

namespace hfb {
namespace {

using Point2 = CGAL::Exact_predicates_inexact_constructions_kernel::Point_2;

/// Exact sign of the face's area projected onto the plane perpendicular to `axis`, i.e. of
/// the `axis` component of (b - a) x (c - a): +1, 0 or -1.
int projected_orientation(const Mesh& mesh, int f, int axis) {
  const int u = (axis + 1) % 3;  // cyclic order keeps the sign of the cross product
  const int v = (axis + 2) % 3;
  const auto project = [&](int k) {
    const Vec3& p = mesh.vertices[mesh.faces[f][k]];
    return Point2(p[u], p[v]);
  };
  return static_cast<int>(CGAL::orientation(project(0), project(1), project(2)));
}

double perimeter(const Mesh& mesh, int f) {
  const Triangle& t = mesh.faces[f];
  double length = 0.0;
  for (int k = 0; k < 3; ++k)
    length += (mesh.vertices[t[k]] - mesh.vertices[t[(k + 1) % 3]]).norm();
  return length;
}

double lowest_height(const Mesh& mesh, int axis, int sign) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Triangle& t : mesh.faces) {
    for (int v : t) lowest = std::min(lowest, sign * mesh.vertices[v][axis]);
  }
  return lowest;
}

}  // namespace

HeightFieldReport check_height_field(const Mesh& block, Direction direction, double plane_tolerance,
                                     double angle_tolerance_deg,
                                     std::optional<double> declared_base) {
  const int axis = axis_of(direction);
  const int sign = sign_of(direction);
  // Heights are measured along the direction: h = sign * coordinate, the base at h = base_h.
  const double base_h = declared_base ? sign * *declared_base : lowest_height(block, axis, sign);
  const double sin_limit = std::sin(angle_tolerance_deg * std::numbers::pi / 180.0);

  HeightFieldReport report;
  report.direction = direction;
  report.base = sign * base_h;
  report.base_declared = declared_base.has_value();
  for (int f = 0; f < static_cast<int>(block.faces.size()); ++f) {
    const Vec3 twice_area = area_vector(block, f);
    const double area = 0.5 * twice_area.norm();
    report.area += area;
    if (sign * projected_orientation(block, f, axis) >= 0) continue;
    // -n.d, in (0, 1]; a face too small for its area to be represented faces straight down.
    const double against = area > 0.0 ? -sign * twice_area[axis] / (2.0 * area) : 1.0;
    if (angle_tolerance_deg > 0.0 && against <= sin_limit) continue;
    const double projected_area = area * against;
    if (plane_tolerance > 0.0 && projected_area <= plane_tolerance * perimeter(block, f)) continue;
    const bool in_base = std::all_of(block.faces[f].begin(), block.faces[f].end(), [&](int v) {
      return std::abs(sign * block.vertices[v][axis] - base_h) <= plane_tolerance;
    });
    if (in_base) {
      report.base_area += area;
    } else {
      ++report.violating_faces;
      report.violating_area += area;
      const double overhang = std::asin(std::min(1.0, against)) * 180.0 / std::numbers::pi;
      report.worst_overhang_deg = std::max(report.worst_overhang_deg, overhang);
    }
  }
  report.violating_fraction = report.area > 0.0 ? report.violating_area / report.area : 0.0;
  if (declared_base) {
    std::vector<char> seen(block.vertices.size(), 0);
    for (const Triangle& t : block.faces) {
      for (int v : t) {
        if (seen[v]) continue;
        seen[v] = 1;
        const double below = base_h - sign * block.vertices[v][axis];
        if (below > plane_tolerance) {
          ++report.below_base_vertices;
          report.max_below_base = std::max(report.max_below_base, below);
        }
      }
    }
  }
  return report;
}

HeightFieldReport infer_direction(const Mesh& block, double plane_tolerance,
                                  double angle_tolerance_deg) {
  std::optional<HeightFieldReport> best;
  for (Direction d : all_directions) {
    HeightFieldReport candidate =
        check_height_field(block, d, plane_tolerance, angle_tolerance_deg);
    const bool better =
        !best || (candidate.ok() && !best->ok()) ||
        (candidate.ok() && best->ok() && candidate.base_area > best->base_area) ||
        (!candidate.ok() && !best->ok() && candidate.violating_area < best->violating_area);
    if (better) best = candidate;
  }
  return *best;
}

}  // namespace hfb
