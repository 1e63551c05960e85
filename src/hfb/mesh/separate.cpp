#include "hfb/mesh/separate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "hfb/mesh/topology.hpp"

namespace hfb {
namespace {

using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;

Point point(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

// One face around an edge p-q (p the smaller vertex index): the angle of its third vertex c
// about the axis q - p, and whether it runs from p to q. A face running p -> q bounds the solid
// on the side of smaller angles (its normal (q - p) x (c - p) points to larger ones); a face
// running q -> p on the side of larger angles.
struct Wing {
  int face = 0;
  int apex = 0;
  bool forward = false;
  double angle = 0.0;
};

int apex_of(const Triangle& t, int p, int q) {
  for (int v : t) {
    if (v != p && v != q) return v;
  }
  return t[0];
}

std::vector<Wing> wings_around(const Mesh& mesh, const topology::EdgeTable& edges, int edge) {
  const auto [p, q] = edges.ends(edge);
  const Vec3 axis = (mesh.vertices[q] - mesh.vertices[p]).normalized();
  std::vector<Wing> wings;
  Vec3 reference = Vec3::Zero();
  for (int u = edges.group_starts[edge]; u < edges.group_starts[edge + 1]; ++u) {
    const topology::EdgeUse& use = edges.uses[u];
    Wing wing{use.face, apex_of(mesh.faces[use.face], p, q), use.forward, 0.0};
    Vec3 out = mesh.vertices[wing.apex] - mesh.vertices[p];
    out -= out.dot(axis) * axis;
    if (reference.isZero() && out.squaredNorm() > 0.0) reference = out.normalized();
    wing.angle = std::atan2(axis.cross(reference).dot(out), reference.dot(out));
    wings.push_back(wing);
  }
  std::sort(wings.begin(), wings.end(),
            [](const Wing& a, const Wing& b) { return a.angle < b.angle; });
  return wings;
}

// The two faces lie in one half-plane bounded by the edge p-q (exact predicates).
bool same_half_plane(const Mesh& mesh, int p, int q, int a, int b) {
  const Point pp = point(mesh.vertices[p]), pq = point(mesh.vertices[q]);
  const Point pa = point(mesh.vertices[a]), pb = point(mesh.vertices[b]);
  if (a == b) return true;
  return CGAL::orientation(pp, pq, pa, pb) == CGAL::COPLANAR &&
         CGAL::coplanar_orientation(pp, pq, pa, pb) == CGAL::POSITIVE;
}

// The wings sorted by angle, cut into runs that share a half-plane (cyclically: a run may wrap
// from the last wings to the first).
struct HalfPlaneRuns {
  std::vector<int> of_wing;  ///< per wing, the index of its run
  int count = 0;
};

HalfPlaneRuns half_plane_runs(const Mesh& mesh, int p, int q, const std::vector<Wing>& wings) {
  const int n = static_cast<int>(wings.size());
  HalfPlaneRuns runs{std::vector<int>(n, 0), 0};
  std::vector<int>& run = runs.of_wing;
  for (int i = 1; i < n; ++i) {
    run[i] = run[i - 1] + (same_half_plane(mesh, p, q, wings[i - 1].apex, wings[i].apex) ? 0 : 1);
  }
  runs.count = run[n - 1] + 1;
  if (runs.count > 1 && same_half_plane(mesh, p, q, wings[n - 1].apex, wings[0].apex)) {
    for (int i = n - 1; i >= 0 && run[i] == runs.count - 1; --i) run[i] = 0;
    --runs.count;
  }
  return runs;
}

// Pairs of faces (forward, backward) that bound one wedge of the solid around the edge, or
// nullopt when the faces do not pair up unambiguously.
std::optional<std::vector<std::pair<int, int>>> pair_wings(const Mesh& mesh,
                                                           const topology::EdgeTable& edges,
                                                           int edge) {
  const auto [p, q] = edges.ends(edge);
  const std::vector<Wing> wings = wings_around(mesh, edges, edge);
  const auto [run, run_count] = half_plane_runs(mesh, p, q, wings);
  if (run_count < 2) return std::nullopt;
  // The backward face of each run, which bounds the wedge between it and the run before.
  std::vector<int> backward(run_count, -1);
  for (std::size_t i = 0; i < wings.size(); ++i) {
    if (wings[i].forward) continue;
    if (backward[run[i]] >= 0) return std::nullopt;
    backward[run[i]] = static_cast<int>(i);
  }
  std::vector<std::pair<int, int>> pairs;
  std::vector<char> taken(wings.size(), 0);
  for (std::size_t i = 0; i < wings.size(); ++i) {
    if (!wings[i].forward) continue;
    const int below = backward[(run[i] + run_count - 1) % run_count];
    if (below < 0 || taken[below] != 0) return std::nullopt;
    taken[below] = 1;
    pairs.emplace_back(wings[i].face, wings[below].face);
  }
  if (2 * pairs.size() != wings.size()) return std::nullopt;
  return pairs;
}

}  // namespace

SeparatedParts separate_touching_parts(const Mesh& mesh) {
  const topology::EdgeTable edges = topology::build_edge_table(mesh);
  const int face_count = static_cast<int>(mesh.faces.size());
  std::vector<int> parent(face_count);
  std::iota(parent.begin(), parent.end(), 0);
  const auto join = [&parent](int a, int b) {
    const int ra = topology::find_root(parent, a);
    const int rb = topology::find_root(parent, b);
    parent[std::max(ra, rb)] = std::min(ra, rb);
  };
  SeparatedParts separated;
  for (int e = 0; e < edges.edge_count(); ++e) {
    const int start = edges.group_starts[e];
    if (edges.group_size(e) <= 2) {
      if (edges.group_size(e) == 2) join(edges.uses[start].face, edges.uses[start + 1].face);
      continue;
    }
    const auto pairs = pair_wings(mesh, edges, e);
    if (!pairs) {
      for (int u = start + 1; u < edges.group_starts[e + 1]; ++u)
        join(edges.uses[start].face, edges.uses[u].face);
      continue;
    }
    for (const auto& [a, b] : *pairs) join(a, b);
    ++separated.edges_separated;
  }
  // Each group of faces gets its own copy of every vertex it uses; the first group to use a
  // vertex keeps the original.
  separated.mesh.vertices = mesh.vertices;
  separated.mesh.faces = mesh.faces;
  std::vector<std::vector<std::pair<int, int>>> copies(mesh.vertices.size());  // (root, index)
  for (int f = 0; f < face_count; ++f) {
    const int root = topology::find_root(parent, f);
    for (int& v : separated.mesh.faces[f]) {
      auto& known = copies[v];
      const auto it = std::find_if(known.begin(), known.end(),
                                   [root](const auto& c) { return c.first == root; });
      if (it != known.end()) {
        v = it->second;
        continue;
      }
      int index = v;
      if (!known.empty()) {
        index = static_cast<int>(separated.mesh.vertices.size());
        separated.mesh.vertices.push_back(mesh.vertices[v]);
        ++separated.vertices_copied;
      }
      known.emplace_back(root, index);
      v = index;
    }
  }
  return separated;
}

}  // namespace hfb
