// Internal to the mesh checks and repairs: edge incidence and face components of an indexed
// triangle mesh that may be open, non-manifold or inconsistently oriented.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "hfb/mesh/mesh.hpp"

namespace hfb::topology {

/// Root of x in a union-find forest (parent[root] == root), halving paths on the way.
int find_root(std::vector<int>& parent, int x);

/// True when the triangle names a vertex twice.
bool has_repeated_index(const Triangle& t);
/// True when the three points are exactly collinear (exact predicate), coincident ones included.
bool is_zero_area(const Mesh& mesh, int face);

/// One face's use of an undirected edge.
struct EdgeUse {
  std::uint64_t key = 0;  ///< (smaller vertex << 32) | larger vertex
  int face = 0;
  bool forward = false;  ///< the face runs from the smaller to the larger vertex
};

/// Every edge use of the faces without repeated indices, sorted by key then face;
/// `group_starts` delimits the uses of each edge (one more entry than edges).
struct EdgeTable {
  std::vector<EdgeUse> uses;
  std::vector<int> group_starts;

  [[nodiscard]] int edge_count() const { return static_cast<int>(group_starts.size()) - 1; }
  [[nodiscard]] int group_size(int edge) const {
    return group_starts[edge + 1] - group_starts[edge];
  }
  /// Exactly two faces that run along the edge in opposite directions.
  [[nodiscard]] bool is_manifold_edge(int edge) const;
  /// The edge's two vertices, the smaller index first.
  [[nodiscard]] std::pair<int, int> ends(int edge) const;
};

EdgeTable build_edge_table(const Mesh& mesh);
std::uint64_t edge_key(int a, int b);

/// Vertices whose incident faces, linked through edges with exactly two faces, form more than one
/// fan (a pinch, or two holes meeting at a corner), indexed by vertex.
std::vector<bool> pinched_vertices(const Mesh& mesh, const EdgeTable& edges);

/// Faces grouped by shared edges. Components are numbered in the order of their first face;
/// faces with a repeated index belong to none (-1).
struct Components {
  std::vector<int> of_face;
  int count = 0;
};

Components face_components(const Mesh& mesh, const EdgeTable& edges);

}  // namespace hfb::topology
