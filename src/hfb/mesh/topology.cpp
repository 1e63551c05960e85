#include "hfb/mesh/topology.hpp"

#include <algorithm>
#include <numeric>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace hfb::topology {
namespace {

int corner_of(const Triangle& t, int vertex) {
  return t[0] == vertex ? 0 : (t[1] == vertex ? 1 : 2);
}

}  // namespace

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

bool has_repeated_index(const Triangle& t) {
  return t[0] == t[1] || t[1] == t[2] || t[2] == t[0];
}

bool is_zero_area(const Mesh& mesh, int face) {
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  const Triangle& t = mesh.faces[face];
  const auto point = [&mesh](int v) {
    const Vec3& p = mesh.vertices[v];
    return Point(p.x(), p.y(), p.z());
  };
  return CGAL::collinear(point(t[0]), point(t[1]), point(t[2]));
}

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

bool EdgeTable::is_manifold_edge(int edge) const {
  const int start = group_starts[edge];
  return group_size(edge) == 2 && uses[start].forward != uses[start + 1].forward;
}

std::pair<int, int> EdgeTable::ends(int edge) const {
  const std::uint64_t key = uses[group_starts[edge]].key;
  return {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffU)};
}

EdgeTable build_edge_table(const Mesh& mesh) {
  EdgeTable table;
  table.uses.reserve(3 * mesh.faces.size());
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Triangle& t = mesh.faces[f];
    if (has_repeated_index(t)) continue;
    for (int i = 0; i < 3; ++i) {
      const int a = t[i];
      const int b = t[(i + 1) % 3];
      table.uses.push_back({edge_key(a, b), f, a < b});
    }
  }
  std::sort(table.uses.begin(), table.uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });
  for (int i = 0; i < static_cast<int>(table.uses.size()); ++i) {
    if (i == 0 || table.uses[i].key != table.uses[i - 1].key) table.group_starts.push_back(i);
  }
  table.group_starts.push_back(static_cast<int>(table.uses.size()));
  return table;
}

Components face_components(const Mesh& mesh, const EdgeTable& edges) {
  const int face_count = static_cast<int>(mesh.faces.size());
  std::vector<int> parent(face_count);
  std::iota(parent.begin(), parent.end(), 0);
  for (int e = 0; e < edges.edge_count(); ++e) {
    int root = find_root(parent, edges.uses[edges.group_starts[e]].face);
    for (int u = edges.group_starts[e] + 1; u < edges.group_starts[e + 1]; ++u) {
      const int other = find_root(parent, edges.uses[u].face);
      parent[std::max(root, other)] = std::min(root, other);
      root = std::min(root, other);
    }
  }
  Components components;
  components.of_face.assign(face_count, -1);
  std::vector<int> label(face_count, -1);
  for (int f = 0; f < face_count; ++f) {
    if (has_repeated_index(mesh.faces[f])) continue;
    const int root = find_root(parent, f);
    if (label[root] < 0) label[root] = components.count++;
    components.of_face[f] = label[root];
  }
  return components;
}

std::vector<bool> pinched_vertices(const Mesh& mesh, const EdgeTable& edges) {
  std::vector<int> corner_parent(3 * mesh.faces.size());
  std::iota(corner_parent.begin(), corner_parent.end(), 0);
  for (int e = 0; e < edges.edge_count(); ++e) {
    if (edges.group_size(e) != 2) continue;
    const EdgeUse& a = edges.uses[edges.group_starts[e]];
    const EdgeUse& b = edges.uses[edges.group_starts[e] + 1];
    const auto [p, q] = edges.ends(e);
    for (const int v : {p, q}) {
      const int ca = find_root(corner_parent, 3 * a.face + corner_of(mesh.faces[a.face], v));
      const int cb = find_root(corner_parent, 3 * b.face + corner_of(mesh.faces[b.face], v));
      corner_parent[std::max(ca, cb)] = std::min(ca, cb);
    }
  }
  std::vector<int> fan(mesh.vertices.size(), -1);
  std::vector<bool> non_manifold(mesh.vertices.size(), false);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (has_repeated_index(mesh.faces[f])) continue;
    for (int i = 0; i < 3; ++i) {
      const int v = mesh.faces[f][i];
      const int root = find_root(corner_parent, 3 * f + i);
      if (fan[v] < 0) fan[v] = root;
      if (fan[v] != root) non_manifold[v] = true;
    }
  }
  return non_manifold;
}

}  // namespace hfb::topology
