#include "hfb/mesh/facing.hpp"

#include <cmath>
#include <numbers>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace hfb {

int facing_sign(const Mesh& mesh, int face, Direction d) {
  using Point2 = CGAL::Exact_predicates_inexact_constructions_kernel::Point_2;
  // The axis-k component of (b - a) x (c - a) is the 2D orientation in the axes (k+1, k+2).
  const int axis = axis_of(d);
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  const Triangle& t = mesh.faces[face];
  const auto project = [&](int i) {
    const Vec3& p = mesh.vertices[t[i]];
    return Point2(p[u], p[v]);
  };
  const int orientation = static_cast<int>(CGAL::orientation(project(0), project(1), project(2)));
  return orientation * sign_of(d);
}

bool faces_against(const Mesh& mesh, int face, Direction d, double overhang_degrees) {
  if (overhang_degrees <= 0.0) return facing_sign(mesh, face, d) < 0;
  const double n_dot_d = face_normal(mesh, face)[axis_of(d)] * sign_of(d);
  return n_dot_d < -std::sin(overhang_degrees * std::numbers::pi / 180.0);
}

}  // namespace hfb
