#include "hfb/mesh/holes.hpp"

#include <iterator>
#include <tuple>

// Fairing solves a sparse system; CGAL uses Eigen for it only when told.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED
#endif
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/topology.hpp"

namespace hfb {
namespace {

constexpr std::size_t max_edges_for_full_search = 1000;

// The edges of the holes, each running the way the faces closing it must run (against the
// one face along it): per vertex, the edge leaving it (-1 for none) and how many leave and
// arrive, so that vertices the boundary passes twice are known.
struct HoleEdges {
  std::vector<int> next;
  std::vector<int> leaving;
  std::vector<int> arriving;
};

HoleEdges hole_edges(const Mesh& mesh) {
  const topology::EdgeTable edges = topology::build_edge_table(mesh);
  const std::size_t n = mesh.vertices.size();
  HoleEdges holes{std::vector<int>(n, -1), std::vector<int>(n, 0), std::vector<int>(n, 0)};
  for (int e = 0; e < edges.edge_count(); ++e) {
    if (edges.group_size(e) != 1) continue;
    const auto [small, large] = edges.ends(e);
    const bool forward = edges.uses[edges.group_starts[e]].forward;
    const int from = forward ? large : small;
    const int to = forward ? small : large;
    holes.next[from] = to;
    ++holes.leaving[from];
    ++holes.arriving[to];
  }
  return holes;
}

bool passed_once(const HoleEdges& holes, int v) {
  return holes.leaving[v] == 1 && holes.arriving[v] == 1;
}

// The loop through `start`, or nothing when it passes a vertex twice; marks what it visits.
std::vector<int> loop_from(const HoleEdges& holes, int start, std::vector<char>& visited) {
  std::vector<int> loop;
  bool simple = true;
  int v = start;
  while (v >= 0 && visited[v] == 0) {
    visited[v] = 1;
    loop.push_back(v);
    simple = simple && passed_once(holes, v);
    v = holes.next[v];
  }
  if (!simple || v != start) loop.clear();
  return loop;
}

// The vertices of a triangle of `surface`, whose vertex indices are the mesh's.
Triangle corners(const cgal::InexactMesh& surface, cgal::InexactMesh::Face_index f) {
  Triangle t{};
  int i = 0;
  for (const auto v : CGAL::vertices_around_face(surface.halfedge(f), surface)) {
    t[i++] = static_cast<int>(v.idx());
  }
  return t;
}

}  // namespace

std::vector<std::vector<int>> simple_holes(const Mesh& mesh) {
  const HoleEdges holes = hole_edges(mesh);
  std::vector<char> visited(mesh.vertices.size(), 0);
  std::vector<std::vector<int>> loops;
  for (int v = 0; v < static_cast<int>(mesh.vertices.size()); ++v) {
    if (holes.leaving[v] == 0 || visited[v] != 0) continue;
    std::vector<int> loop = loop_from(holes, v, visited);
    if (!loop.empty()) loops.push_back(std::move(loop));
  }
  return loops;
}

HoleFilling fill_holes(Mesh& mesh, HolePatch patch,
                       const std::function<bool(const std::vector<int>&)>& select) {
  HoleFilling filling;
  std::vector<std::vector<int>> holes = simple_holes(mesh);
  if (select) std::erase_if(holes, [&](const std::vector<int>& loop) { return !select(loop); });
  if (holes.empty()) return filling;
  int skipped = 0;
  auto surface = cgal::to_surface_mesh<cgal::InexactMesh>(mesh, &skipped);
  if (skipped > 0) {
    // The halfedge structure cannot hold the mesh (non-manifold), so neither its holes.
    filling.holes_left = static_cast<int>(holes.size());
    return filling;
  }
  using VertexIndex = cgal::InexactMesh::Vertex_index;
  std::vector<cgal::InexactMesh::Face_index> added;
  for (const std::vector<int>& loop : holes) {
    const auto border = CGAL::halfedge(VertexIndex(loop[0]), VertexIndex(loop[1]), surface);
    const std::size_t before = added.size();
    if (border.second && surface.is_border(border.first)) {
      // The search among all triangulations, when the Delaunay one finds none, takes time cubic
      // in the boundary's length: 7 s at 784 edges, so minutes beyond a thousand.
      const auto np =
          CGAL::parameters::do_not_use_cubic_algorithm(loop.size() > max_edges_for_full_search);
      namespace PMP = CGAL::Polygon_mesh_processing;
      if (patch == HolePatch::faired) {
        std::ignore = PMP::triangulate_refine_and_fair_hole(
            surface, border.first, std::back_inserter(added), CGAL::Emptyset_iterator(), np);
      } else {
        PMP::triangulate_hole(surface, border.first, std::back_inserter(added), np);
      }
    }
    if (added.size() == before) {
      ++filling.holes_left;
      continue;
    }
    ++filling.holes_filled;
    filling.faces_added += static_cast<int>(added.size() - before);
  }
  // New vertices (refinement's) come after the mesh's, which keep their indices.
  for (std::size_t v = mesh.vertices.size(); v < surface.num_vertices(); ++v) {
    const auto& p = surface.point(VertexIndex(static_cast<cgal::InexactMesh::size_type>(v)));
    mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (const auto f : added) mesh.faces.push_back(corners(surface, f));
  return filling;
}

}  // namespace hfb
