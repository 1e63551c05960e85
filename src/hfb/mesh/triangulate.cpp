#include "hfb/mesh/triangulate.hpp"

#include <algorithm>
#include <queue>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "hfb/core/error.hpp"

namespace hfb {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;  // corner
using FaceInfo = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;      // inside?
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceInfo>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Any constraint crossing or overlap throws: such a polygon is refused, not repaired.
using Cdt =
    CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::No_constraint_intersection_tag>;

/// The polygon without corners that repeat the previous one (cyclically).
std::vector<int> without_repeats(const std::vector<int>& polygon) {
  std::vector<int> corners;
  for (int v : polygon) {
    if (corners.empty() || corners.back() != v) corners.push_back(v);
  }
  while (corners.size() > 1 && corners.back() == corners.front()) corners.pop_back();
  return corners;
}

std::size_t distinct_count(std::vector<int> corners) {
  std::sort(corners.begin(), corners.end());
  return static_cast<std::size_t>(std::unique(corners.begin(), corners.end()) - corners.begin());
}

/// The coordinate axis along which the polygon's (Newell) normal is largest; -1 when the
/// normal vanishes.
int dominant_axis(const std::vector<Vec3>& points, const std::vector<int>& corners) {
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < corners.size(); ++i) {
    normal += points[corners[i]].cross(points[corners[(i + 1) % corners.size()]]);
  }
  if (normal.isZero(0.0)) return -1;
  int axis = 0;
  normal.cwiseAbs().maxCoeff(&axis);
  return axis;
}

/// Marks the finite faces inside the constrained outline (info 1), the others 0.
void mark_inside(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = 1;
  std::queue<Cdt::Face_handle> outside;
  cdt.infinite_face()->info() = 0;
  outside.push(cdt.infinite_face());
  while (!outside.empty()) {
    const Cdt::Face_handle face = outside.front();
    outside.pop();
    for (int i = 0; i < 3; ++i) {
      const Cdt::Face_handle next = face->neighbor(i);
      if (next->info() == 1 && !face->is_constrained(i)) {
        next->info() = 0;
        outside.push(next);
      }
    }
  }
}

/// Appends the triangles of a polygon with at least four distinct corners, triangulated in
/// its projection onto the coordinate plane it is most parallel to (dropping a coordinate is
/// exact, and so are the predicates). False when the projected outline is not simple.
bool triangulate_polygon(const std::vector<Vec3>& points, const std::vector<int>& corners,
                         std::vector<Triangle>& out) {
  const int axis = dominant_axis(points, corners);
  if (axis < 0) return false;
  const int u = (axis + 1) % 3;  // cyclic order keeps orientation about +axis
  const int v = (axis + 2) % 3;
  const int n = static_cast<int>(corners.size());
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> vertex;
  vertex.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Vec3& p = points[corners[i]];
    vertex.push_back(cdt.insert(Kernel::Point_2(p[u], p[v])));
    vertex.back()->info() = i;
  }
  if (static_cast<int>(cdt.number_of_vertices()) != n) return false;  // coincident corners
  try {
    for (int i = 0; i < n; ++i) cdt.insert_constraint(vertex[i], vertex[(i + 1) % n]);
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    return false;
  }
  for (int i = 0; i < n; ++i) {
    if (!cdt.is_edge(vertex[i], vertex[(i + 1) % n])) return false;  // a corner on an edge
  }
  mark_inside(cdt);
  // The lowest corner is convex in a simple polygon: its turn gives the polygon's orientation.
  const auto lowest = std::min_element(vertex.begin(), vertex.end(),
                                       [](auto a, auto b) { return a->point() < b->point(); }) -
                      vertex.begin();
  const CGAL::Orientation turn =
      CGAL::orientation(vertex[(lowest + n - 1) % n]->point(), vertex[lowest]->point(),
                        vertex[(lowest + 1) % n]->point());
  const std::size_t first = out.size();
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() == 0) continue;
    const int a = corners[f->vertex(0)->info()];
    const int b = corners[f->vertex(1)->info()];
    const int c = corners[f->vertex(2)->info()];
    out.push_back(turn == CGAL::LEFT_TURN ? Triangle{a, b, c} : Triangle{a, c, b});
  }
  return out.size() - first == corners.size() - 2;
}

}  // namespace

Mesh triangulate_polygons(const PolygonSoup& soup, int* polygons_triangulated) {
  Mesh mesh;
  mesh.vertices = soup.points;
  mesh.faces.reserve(soup.polygons.size());
  int split = 0;
  for (std::size_t p = 0; p < soup.polygons.size(); ++p) {
    const std::vector<int>& polygon = soup.polygons[p];
    if (polygon.size() == 3) {
      mesh.faces.push_back({polygon[0], polygon[1], polygon[2]});
      continue;
    }
    const std::vector<int> corners = without_repeats(polygon);
    if (corners.size() == 3) {
      mesh.faces.push_back({corners[0], corners[1], corners[2]});
      continue;
    }
    const std::size_t distinct = distinct_count(corners);
    if (distinct < 3) {
      mesh.faces.push_back({corners[0], corners[corners.size() - 1], corners[0]});
      continue;
    }
    if (distinct < corners.size() || !triangulate_polygon(soup.points, corners, mesh.faces)) {
      throw InputError("polygon " + std::to_string(p) + " (" + std::to_string(corners.size()) +
                       " corners, counting polygons from 0) cannot be triangulated: its outline "
                       "touches or crosses itself, or all its corners are collinear");
    }
    ++split;
  }
  if (polygons_triangulated != nullptr) *polygons_triangulated = split;
  return mesh;
}

}  // namespace hfb
