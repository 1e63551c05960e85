// Small hand-built meshes shared by the tests.
#pragma once

#include <string>
#include <utility>

#include "hfb/mesh/mesh.hpp"
#include "hfb/mesh/unite.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb::test {

/// The axis-aligned box [lo, hi], outward, 8 vertices and 12 triangles (vertex i has the
/// high coordinate on axis k where bit k of i is set).
inline Mesh box_mesh(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  }
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

/// The box of box_mesh with each side split along its other diagonal: beside a box_mesh, the
/// two share corners but no triangle.
inline Mesh box_mesh_other_diagonals(const Vec3& lo, const Vec3& hi) {
  Mesh m = box_mesh(lo, hi);
  // Each side as an outward cycle a-b-c-d; box_mesh splits it into a-b-d and b-c-d.
  const int sides[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  m.faces.clear();
  for (const auto& s : sides) {
    m.faces.push_back({s[0], s[1], s[2]});
    m.faces.push_back({s[0], s[2], s[3]});
  }
  return m;
}

/// Axis-aligned cube [lo, lo + size]^3, as box_mesh.
inline Mesh cube(const Vec3& lo = Vec3::Zero(), double size = 1.0) {
  return box_mesh(lo, lo + Vec3::Constant(size));
}

/// Both meshes in one (b's vertex indices shifted).
inline Mesh combined(Mesh a, const Mesh& b) {
  const int offset = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Triangle t : b.faces) a.faces.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

/// A sphere (radius 1, 3 subdivisions) whose vertex 0 is pulled through the far side: a spike
/// through its own surface (10 pairs of faces cross).
inline Mesh pierced_sphere() {
  Mesh pierced = shapes::sphere({1.0, 3});
  pierced.vertices[0] *= -1.2;
  return pierced;
}

/// What a raw scan can have: pierced_sphere() and a speck inside it, a cube of side 0.01 facing
/// outward (1/4000000 of the sphere's volume).
inline Mesh scan_with_defects() {
  return combined(pierced_sphere(), cube(Vec3(0.5, 0.0, 0.0), 0.01));
}

/// A sphere (radius 1, 3 subdivisions) with a fin: a triangle standing out on the edge of its
/// first face, which then has three faces, as decimated scans have (a non-manifold edge within
/// one part).
inline Mesh finned_sphere() {
  Mesh finned = shapes::sphere({1.0, 3});
  const Triangle base = finned.faces[0];
  finned.vertices.push_back(0.65 * (finned.vertices[base[0]] + finned.vertices[base[1]]));
  finned.faces.push_back({base[1], base[0], static_cast<int>(finned.vertices.size()) - 1});
  return finned;
}

/// A blob of thickness 0.12 and resolution 12 from `seed`, turned by `angles`: thin enough that
/// blunting alone may thin a rim rather than round it (seeds 2369 and 3664 in the tests).
inline Mesh thin_blob(unsigned seed, const char* angles) {
  return apply_rotation(shapes::blob({0.12, 12, seed}), parse_rotation(angles));
}

/// A thin blob (thickness 0.1, resolution 12), turned, whose ear folds over triangles larger
/// than its thickness: neither blunting nor smoothing the surface holds the fold, splitting the
/// triangles around it first does.
inline Mesh coarse_eared_blob() {
  return apply_rotation(shapes::blob({0.1, 12, 1592}), parse_rotation("128,112,256"));
}

/// A coarse blob turned at random (bench case "turned 78") with one sharp fold no axis sees
/// from both sides: refused without blunting, blunted in a round or two.
inline Mesh folded_blob() {
  return apply_rotation(shapes::blob({0.16, 14, 61232}), parse_rotation("221,128,337"));
}

/// `mesh` turned by `rotation` (parse_rotation's text) in floating point and turned back: a
/// model exported in another frame and back, whose walls along the axes rounding left tilted
/// by about 1e-14 degrees.
inline Mesh turned_and_back(const Mesh& mesh, const std::string& rotation) {
  const Eigen::Matrix3d r = parse_rotation(rotation);
  return apply_inverse_rotation(apply_rotation(mesh, r), r);
}

/// A slender square spike (base half-width 0.2, length 2) pointing along (0, 1, 1): the two
/// faces at its tip lie along the x axis exactly (normal x = 0) and fold so that no axis sees
/// both sides; a fold, not walls rounding tilted, though their normals have a zero component.
inline Mesh diagonal_spike() {
  const Vec3 tip = Vec3(0, 1, 1).normalized();
  const Vec3 across = Vec3(0, 1, -1).normalized();
  Mesh m;
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
    m.vertices.push_back(0.2 * (a * Vec3::UnitX() + b * across));
  m.vertices.push_back(2.0 * tip);
  m.faces = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return m;
}

/// Two tori passing through each other (as bench case "union 100"), united exactly: where they
/// cross, 2 triangles no valid box covers in the input frame, which splitting the triangles
/// around them holds without blunting anything.
inline Mesh crossed_tori() {
  const auto part = [](const shapes::TorusOptions& torus, const char* angles, double scale,
                       const Vec3& shift) {
    Mesh m = apply_rotation(shapes::torus(torus), parse_rotation(angles));
    for (Vec3& v : m.vertices) v = scale * v + shift;
    return m;
  };
  const Mesh a = part({1.0, 0.327, 52, 6}, "270,180,270", 0.99, Vec3(0.52, -0.61, 0.09));
  const Mesh b = part({1.0, 0.244, 31, 16}, "0,0,90", 0.85, Vec3(0.12, -0.56, -0.55));
  return *exact_union({&a, &b});
}

/// Three icospheres (3 subdivisions) of radii 1, 0.7 and 0.45 stacked along z, each pushed
/// into the one below, as three separate closed parts (a snowman built of overlapping shells).
inline Mesh stacked_spheres() {
  Mesh stack;
  const std::pair<double, double> radius_and_height[] = {{1.0, 0.0}, {0.7, 1.4}, {0.45, 2.4}};
  for (const auto& [radius, height] : radius_and_height) {
    Mesh ball = shapes::sphere({radius, 3});
    for (Vec3& v : ball.vertices) v.z() += height;
    stack = combined(std::move(stack), ball);
  }
  return stack;
}

/// Every face turned the other way.
inline Mesh inverted(Mesh m) {
  for (Triangle& t : m.faces) std::swap(t[1], t[2]);
  return m;
}

}  // namespace hfb::test
