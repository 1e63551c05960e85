// CGAL views of hfb::Mesh, for the stages that use CGAL's algorithms. Include only from .cpp
// files: CGAL headers are heavy.
#pragma once

#include <vector>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "hfb/mesh/mesh.hpp"

namespace hfb::cgal {

/// Double coordinates, exact predicates: for tests on meshes as they are stored.
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
/// Exact constructions: for booleans whose new vertices must be computed exactly.
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

using InexactMesh = CGAL::Surface_mesh<Epick::Point_3>;
using ExactMesh = CGAL::Surface_mesh<Epeck::Point_3>;

/// Builds a Surface_mesh with the same vertices (in order) and faces. Faces that the halfedge
/// structure cannot take (non-manifold configurations) are skipped; the return value of
/// add_face is checked by callers that care through `skipped_faces`.
template <class SurfaceMesh>
SurfaceMesh to_surface_mesh(const Mesh& mesh, int* skipped_faces = nullptr) {
  using Point = typename SurfaceMesh::Point;
  using VertexIndex = typename SurfaceMesh::Vertex_index;
  SurfaceMesh out;
  out.reserve(mesh.vertices.size(), 3 * mesh.faces.size() / 2, mesh.faces.size());
  std::vector<VertexIndex> index;
  index.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) index.push_back(out.add_vertex(Point(p.x(), p.y(), p.z())));
  int skipped = 0;
  for (const Triangle& t : mesh.faces) {
    if (out.add_face(index[t[0]], index[t[1]], index[t[2]]) == SurfaceMesh::null_face()) ++skipped;
  }
  if (skipped_faces != nullptr) *skipped_faces = skipped;
  return out;
}

/// A coordinate as a double. Exact numbers are rounded from their exact value, so a point that
/// lies exactly on a plane x = c with c a double gets exactly c (CGAL::to_double on a lazy
/// exact number only rounds its interval approximation, which breaks that).
inline double rounded(double x) {
  return x;
}
template <class FT>
double rounded(const FT& x) {
  const std::pair<double, double> bounds = CGAL::to_interval(CGAL::exact(x));
  return bounds.first == bounds.second ? bounds.first : 0.5 * (bounds.first + bounds.second);
}

/// Back to an indexed face set; coordinates are rounded to double. Polygons are fanned
/// (callers triangulate first when faces may be non-convex). Removed elements are skipped.
template <class SurfaceMesh>
Mesh from_surface_mesh(const SurfaceMesh& sm) {
  Mesh out;
  out.vertices.reserve(sm.number_of_vertices());
  std::vector<int> index(sm.num_vertices(), -1);
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    index[v.idx()] = static_cast<int>(out.vertices.size());
    out.vertices.emplace_back(rounded(p.x()), rounded(p.y()), rounded(p.z()));
  }
  out.faces.reserve(sm.number_of_faces());
  for (auto f : sm.faces()) {
    std::vector<int> loop;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) loop.push_back(index[v.idx()]);
    for (std::size_t i = 1; i + 1 < loop.size(); ++i)
      out.faces.push_back({loop[0], loop[i], loop[i + 1]});
  }
  return out;
}

}  // namespace hfb::cgal
