// Smooth shapes with analytic volumes: the icosphere and the torus.
#include <algorithm>
#include <cstdint>
#include <map>
#include <utility>

#include "hfb/shapes/option_checks.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb::shapes {
namespace {

using detail::require;
using detail::require_in;
using detail::require_positive;

// (cos, sin) of x for |x| <= pi/4 by Taylor series: only + - * /, so every IEEE machine
// computes the same bits (std::cos may differ in the last place between libraries).
std::pair<double, double> cos_sin_small(double x) {
  const double x2 = x * x;
  double cos_term = 1.0;
  double sin_term = x;
  double c = 1.0;
  double s = x;
  for (int j = 1; j <= 10; ++j) {
    cos_term *= -x2 / ((2.0 * j - 1.0) * (2.0 * j));
    sin_term *= -x2 / ((2.0 * j) * (2.0 * j + 1.0));
    c += cos_term;
    s += sin_term;
  }
  return {c, s};
}

// (cos, sin) of 2 pi k / n, reduced exactly to the nearest quarter turn in integers.
std::pair<double, double> unit_circle(std::int64_t k, std::int64_t n) {
  constexpr double half_pi = 1.5707963267948966;
  const std::int64_t quarter = (8 * k + n) / (2 * n);  // nearest multiple of n/4, rounded
  const std::int64_t remainder = 4 * k - quarter * n;  // in [-n/2, n/2]
  const auto [c, s] =
      cos_sin_small(half_pi * static_cast<double>(remainder) / static_cast<double>(n));
  switch (quarter % 4) {
    case 0:
      return {c, s};
    case 1:
      return {-s, c};
    case 2:
      return {-c, -s};
    default:
      return {s, -c};
  }
}

Mesh icosahedron() {
  constexpr double t = 1.6180339887498949;  // golden ratio
  Mesh mesh;
  mesh.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& v : mesh.vertices) v.normalize();
  mesh.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return mesh;
}

// Splits every face of a unit-sphere mesh into four, projecting edge midpoints onto the
// sphere. Midpoints are shared through the edge they split.
Mesh subdivide_on_unit_sphere(const Mesh& mesh) {
  Mesh out;
  out.vertices = mesh.vertices;
  std::map<std::pair<int, int>, int> midpoints;
  const auto midpoint = [&](int a, int b) {
    const auto [it, inserted] = midpoints.try_emplace({std::min(a, b), std::max(a, b)},
                                                      static_cast<int>(out.vertices.size()));
    if (inserted) out.vertices.push_back((mesh.vertices[a] + mesh.vertices[b]).normalized());
    return it->second;
  };
  for (const Triangle& f : mesh.faces) {
    const int ab = midpoint(f[0], f[1]);
    const int bc = midpoint(f[1], f[2]);
    const int ca = midpoint(f[2], f[0]);
    out.faces.push_back({f[0], ab, ca});
    out.faces.push_back({f[1], bc, ab});
    out.faces.push_back({f[2], ca, bc});
    out.faces.push_back({ab, bc, ca});
  }
  return out;
}

}  // namespace

Mesh sphere(const SphereOptions& o) {
  require_positive("sphere", "radius", o.radius);
  require_in("sphere", "subdivisions", o.subdivisions, 0, 9);
  Mesh mesh = icosahedron();
  for (int level = 0; level < o.subdivisions; ++level) mesh = subdivide_on_unit_sphere(mesh);
  for (Vec3& v : mesh.vertices) v *= o.radius;
  return mesh;
}

Mesh hollow_sphere(const HollowSphereOptions& o) {
  require_positive("hollow-sphere", "radius", o.radius);
  require(o.cavity_radius > 0.0 && o.cavity_radius < o.radius, "hollow-sphere", "cavity_radius",
          o.cavity_radius, "in (0, radius) model units");
  require_in("hollow-sphere", "subdivisions", o.subdivisions, 0, 9);
  Mesh mesh = sphere({o.radius, o.subdivisions});
  // The cavity's vertices lie on its sphere: it must stay inside the outer faces' planes.
  double inradius = o.radius;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    inradius = std::min(inradius, face_normal(mesh, f).dot(mesh.vertices[mesh.faces[f][0]]));
  }
  require(o.cavity_radius < inradius, "hollow-sphere", "cavity_radius", o.cavity_radius,
          "below " + std::to_string(inradius) +
              " model units, where the outer faces come closest to the centre");
  const Mesh cavity = sphere({o.cavity_radius, o.subdivisions});
  const int offset = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), cavity.vertices.begin(), cavity.vertices.end());
  // Reversed: the cavity's wall faces into the cavity, away from the material.
  for (const Triangle& t : cavity.faces) {
    mesh.faces.push_back({t[0] + offset, t[2] + offset, t[1] + offset});
  }
  return mesh;
}

Mesh torus(const TorusOptions& o) {
  require_positive("torus", "major_radius", o.major_radius);
  require(o.minor_radius > 0.0 && o.minor_radius < o.major_radius, "torus", "minor_radius",
          o.minor_radius, "in (0, major_radius) model units");
  require_in("torus", "major_segments", o.major_segments, 3, 4000);
  require_in("torus", "minor_segments", o.minor_segments, 3, 4000);
  const int m = o.major_segments;
  const int n = o.minor_segments;
  Mesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(m) * n);
  for (int i = 0; i < m; ++i) {
    const auto [cos_theta, sin_theta] = unit_circle(i, m);
    for (int j = 0; j < n; ++j) {
      const auto [cos_phi, sin_phi] = unit_circle(j, n);
      const double ring = o.major_radius + o.minor_radius * cos_phi;
      mesh.vertices.emplace_back(ring * cos_theta, ring * sin_theta, o.minor_radius * sin_phi);
    }
  }
  const auto index = [m, n](int i, int j) { return (i % m) * n + (j % n); };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      // d/dtheta x d/dphi points away from the tube's centre line: outward.
      mesh.faces.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      mesh.faces.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
    }
  }
  return mesh;
}

}  // namespace hfb::shapes
