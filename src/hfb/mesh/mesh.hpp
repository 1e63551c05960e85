// The triangle mesh every stage works on: an indexed face set with outward, counter-
// clockwise faces. Small on purpose; CGAL structures are built from it where needed.
#pragma once

#include <array>
#include <vector>

#include "hfb/core/geometry.hpp"

namespace hfb {

using Triangle = std::array<int, 3>;

struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> faces;  ///< vertex indices, counter-clockwise seen from outside

  [[nodiscard]] bool empty() const { return faces.empty(); }
};

/// Bounding box of the vertices used by faces (unreferenced vertices do not count).
Box bounding_box(const Mesh& mesh);
/// Length of the bounding box diagonal: the scale every relative tolerance refers to.
double bounding_box_diagonal(const Mesh& mesh);
/// Twice the area times the unit normal of face f: (b - a) x (c - a).
Vec3 area_vector(const Mesh& mesh, int f);
double face_area(const Mesh& mesh, int f);
/// Unit normal of face f (zero for a degenerate face).
Vec3 face_normal(const Mesh& mesh, int f);
double surface_area(const Mesh& mesh);
/// Signed volume (positive for a closed, outward oriented mesh).
double signed_volume(const Mesh& mesh);
double mean_edge_length(const Mesh& mesh);
/// Bounding box of face f.
Box face_box(const Mesh& mesh, int f);
/// The same mesh in a canonical order: vertices sorted by x, then y, then z (vertices at one
/// point keep their order), each face starting at its least vertex (orientation kept), faces
/// sorted. Meshes that differ only in that order become equal: CGAL's booleans return their
/// results in an order that depends on memory addresses, so from one run to the next.
Mesh in_canonical_order(const Mesh& mesh);

}  // namespace hfb
