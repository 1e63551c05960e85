#include "hfb/mesh/triangulate.hpp"

#include <algorithm>

#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>

#include "hfb/core/error.hpp"
#include "hfb/mesh/cgal_mesh.hpp"

namespace hfb {
namespace {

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

/// Appends the triangles of one polygon with at least four distinct corners; false when
/// CGAL cannot triangulate it. `scratch` is reused to avoid allocations.
bool triangulate_polygon(const std::vector<Vec3>& points, const std::vector<int>& corners,
                         cgal::InexactMesh& scratch, std::vector<Triangle>& out) {
  scratch.clear();
  std::vector<cgal::InexactMesh::Vertex_index> vertices;
  vertices.reserve(corners.size());
  for (int v : corners) {
    vertices.push_back(scratch.add_vertex({points[v].x(), points[v].y(), points[v].z()}));
  }
  if (scratch.add_face(vertices) == cgal::InexactMesh::null_face()) return false;
  if (!CGAL::Polygon_mesh_processing::triangulate_faces(scratch)) return false;
  for (auto f : scratch.faces()) {
    Triangle t{};
    int i = 0;
    for (auto v : CGAL::vertices_around_face(scratch.halfedge(f), scratch)) {
      if (i == 3) return false;
      t[i++] = corners[v.idx()];
    }
    out.push_back(t);
  }
  return true;
}

}  // namespace

Mesh triangulate_polygons(const PolygonSoup& soup, int* polygons_triangulated) {
  Mesh mesh;
  mesh.vertices = soup.points;
  mesh.faces.reserve(soup.polygons.size());
  cgal::InexactMesh scratch;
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
    if (distinct_count(corners) < 3) {
      mesh.faces.push_back({corners[0], corners[corners.size() - 1], corners[0]});
      continue;
    }
    if (!triangulate_polygon(soup.points, corners, scratch, mesh.faces)) {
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
