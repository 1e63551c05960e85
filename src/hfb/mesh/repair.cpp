#include "hfb/mesh/repair.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>
#include <map>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include "hfb/mesh/check.hpp"
#include "hfb/mesh/topology.hpp"

namespace hfb {
namespace {

/// Keeps the vertices with keep[v], in order, and renumbers the faces (which must use kept
/// or remapped vertices only). `remap` may send a vertex to an earlier kept one.
void compact_vertices(Mesh& mesh, const std::vector<bool>& keep, std::vector<int> remap) {
  std::vector<int> new_index(mesh.vertices.size(), -1);
  std::vector<Vec3> kept;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!keep[v]) continue;
    new_index[v] = static_cast<int>(kept.size());
    kept.push_back(mesh.vertices[v]);
  }
  for (Triangle& t : mesh.faces) {
    for (int& v : t) v = new_index[remap[v]];
  }
  mesh.vertices = std::move(kept);
}

std::vector<int> identity(std::size_t size) {
  std::vector<int> ids(size);
  std::iota(ids.begin(), ids.end(), 0);
  return ids;
}

/// Of the candidate faces, those whose directed edges cancel within the set: removing them
/// takes both faces off every edge it touches.
std::vector<int> self_cancelling(const Mesh& mesh, std::vector<int> candidates) {
  for (;;) {
    std::map<std::uint64_t, int> balance;
    for (int f : candidates) {
      const Triangle& t = mesh.faces[f];
      for (int i = 0; i < 3; ++i) {
        const int a = t[i];
        const int b = t[(i + 1) % 3];
        balance[topology::edge_key(a, b)] += a < b ? 1 : -1;
      }
    }
    std::vector<int> kept;
    for (int f : candidates) {
      const Triangle& t = mesh.faces[f];
      bool cancels = true;
      for (int i = 0; i < 3; ++i)
        cancels = cancels && balance[topology::edge_key(t[i], t[(i + 1) % 3])] == 0;
      if (cancels) kept.push_back(f);
    }
    if (kept.size() == candidates.size()) return kept;
    candidates = std::move(kept);
  }
}

// Removes the faces `remove` marks, keeping the others in order. Returns how many.
int remove_faces(Mesh& mesh, const std::vector<bool>& remove) {
  std::vector<Triangle> kept;
  kept.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!remove[f]) kept.push_back(mesh.faces[f]);
  }
  const auto removed = static_cast<int>(mesh.faces.size() - kept.size());
  mesh.faces = std::move(kept);
  return removed;
}

}  // namespace

bool RepairReport::nothing_fixed() const {
  return polygons_triangulated == 0 && unreferenced_vertices_removed == 0 &&
         duplicate_vertices_merged == 0 && degenerate_faces_removed == 0 &&
         opposite_faces_removed == 0 && components_flipped == 0 && parts_united == 0 &&
         holes_filled == 0 && self_intersections_removed == 0 && specks_removed == 0 &&
         non_manifold_cut == 0;
}

int remove_unreferenced_vertices(Mesh& mesh) {
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const Triangle& t : mesh.faces) {
    for (int v : t) used[v] = true;
  }
  const auto removed = static_cast<int>(std::count(used.begin(), used.end(), false));
  if (removed > 0) compact_vertices(mesh, used, identity(mesh.vertices.size()));
  return removed;
}

int merge_duplicate_vertices(Mesh& mesh) {
  assert(std::all_of(mesh.vertices.begin(), mesh.vertices.end(),
                     [](const Vec3& p) { return p.allFinite(); }));
  std::vector<int> order = identity(mesh.vertices.size());
  const auto less = [&mesh](int a, int b) {
    const Vec3& p = mesh.vertices[a];
    const Vec3& q = mesh.vertices[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> remap = identity(mesh.vertices.size());
  std::vector<bool> keep(mesh.vertices.size(), true);
  int merged = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const int v = order[i];
    const int previous = order[i - 1];
    if (mesh.vertices[v] != mesh.vertices[previous]) continue;
    remap[v] = remap[previous];  // the first of the equal run, the smallest index
    keep[v] = false;
    ++merged;
  }
  if (merged > 0) compact_vertices(mesh, keep, remap);
  return merged;
}

std::vector<int> close_vertex_chains(const Mesh& mesh, double tolerance) {
  assert(tolerance >= 0.0);
  std::vector<int> by_x = identity(mesh.vertices.size());
  std::sort(by_x.begin(), by_x.end(),
            [&](int a, int b) { return mesh.vertices[a].x() < mesh.vertices[b].x(); });
  std::vector<int> root = identity(mesh.vertices.size());
  const auto find = [&](int v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  };
  for (std::size_t i = 0; i < by_x.size(); ++i) {
    const Vec3& p = mesh.vertices[by_x[i]];
    for (std::size_t j = i + 1; j < by_x.size() && mesh.vertices[by_x[j]].x() - p.x() <= tolerance;
         ++j) {
      if ((mesh.vertices[by_x[j]] - p).cwiseAbs().maxCoeff() > tolerance) continue;
      const int a = find(by_x[i]), b = find(by_x[j]);
      root[std::max(a, b)] = std::min(a, b);  // the lowest index stays the root
    }
  }
  for (int v = 0; v < static_cast<int>(root.size()); ++v) root[v] = find(v);
  return root;
}

int weld_close_vertices(Mesh& mesh, double tolerance) {
  const std::vector<int> chain = close_vertex_chains(mesh, tolerance);
  std::vector<bool> keep(mesh.vertices.size());
  int merged = 0;
  for (int v = 0; v < static_cast<int>(chain.size()); ++v) {
    keep[v] = chain[v] == v;
    merged += keep[v] ? 0 : 1;
  }
  if (merged > 0) compact_vertices(mesh, keep, chain);
  return merged;
}

int snap_close_coordinates(std::vector<Mesh>& meshes, double tolerance) {
  assert(tolerance >= 0.0);
  struct Coordinate {
    double* value;
    double original;
  };
  int changed = 0;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<Coordinate> all;
    for (Mesh& mesh : meshes) {
      for (Vec3& p : mesh.vertices) all.push_back({&p[axis], p[axis]});
    }
    std::sort(all.begin(), all.end(),
              [](const Coordinate& a, const Coordinate& b) { return a.original < b.original; });
    double run_start = 0.0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (i == 0 || all[i].original - run_start > tolerance) {
        run_start = all[i].original;
      } else if (all[i].original != run_start) {
        *all[i].value = run_start;
        ++changed;
      }
    }
  }
  return changed;
}

int flip_thin_faces(Mesh& mesh, const std::function<bool(const Mesh&, const Triangle&)>& thin,
                    const std::function<void(int, int)>& flipped) {
  std::unordered_map<std::uint64_t, int> face_of;  // directed edge (from, to) -> face
  const auto directed = [](int from, int to) {
    return (static_cast<std::uint64_t>(from) << 32) | static_cast<std::uint32_t>(to);
  };
  const auto index_face = [&](int f) {
    for (int k = 0; k < 3; ++k) face_of[directed(mesh.faces[f][k], mesh.faces[f][(k + 1) % 3])] = f;
  };
  const auto unindex_face = [&](int f) {
    for (int k = 0; k < 3; ++k)
      face_of.erase(directed(mesh.faces[f][k], mesh.faces[f][(k + 1) % 3]));
  };
  const auto length = [&](const Triangle& t, int k) {
    return (mesh.vertices[t[k]] - mesh.vertices[t[(k + 1) % 3]]).squaredNorm();
  };
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) index_face(f);
  int flips = 0;
  for (bool progress = true; progress;) {
    progress = false;
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
      const Triangle t = mesh.faces[f];
      if (!thin(mesh, t)) continue;
      int k = 0;  // the longest edge, A-B
      for (int q = 1; q < 3; ++q) k = length(t, q) > length(t, k) ? q : k;
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      const auto across = face_of.find(directed(b, a));
      if (across == face_of.end()) continue;
      const int g = across->second;
      const Triangle& n = mesh.faces[g];
      const int d = n[0] != a && n[0] != b ? n[0] : (n[1] != a && n[1] != b ? n[1] : n[2]);
      if (d == c || face_of.contains(directed(c, d)) || face_of.contains(directed(d, c))) continue;
      const Triangle first = {a, d, c}, second = {d, b, c};
      if (thin(mesh, first) || thin(mesh, second)) continue;
      unindex_face(f);
      unindex_face(g);
      mesh.faces[f] = first;
      mesh.faces[g] = second;
      index_face(f);
      index_face(g);
      if (flipped) flipped(f, g);
      ++flips;
      progress = true;
    }
  }
  return flips;
}

int snap_close_coordinates(Mesh& mesh, double tolerance) {
  std::vector<Mesh> one{std::move(mesh)};
  const int changed = snap_close_coordinates(one, tolerance);
  mesh = std::move(one.front());
  return changed;
}

std::vector<int> cancelling_zero_area_faces(const Mesh& mesh) {
  std::vector<int> zero_area;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (!topology::has_repeated_index(mesh.faces[f]) && topology::is_zero_area(mesh, f))
      zero_area.push_back(f);
  }
  return self_cancelling(mesh, zero_area);
}

int remove_degenerate_faces(Mesh& mesh) {
  std::vector<bool> remove(mesh.faces.size(), false);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f)
    remove[f] = topology::has_repeated_index(mesh.faces[f]);
  for (int f : cancelling_zero_area_faces(mesh)) remove[f] = true;
  return remove_faces(mesh, remove);
}

int remove_opposite_faces(Mesh& mesh) {
  // Each face as its vertices in ascending order and the parity of the permutation that sorts
  // them (its orientation relative to that order), sorted so that a face and its reverses meet.
  struct Sorted {
    std::array<int, 3> vertices;
    int way;
    int face;
    bool operator<(const Sorted& o) const {
      return std::tie(vertices, way, face) < std::tie(o.vertices, o.way, o.face);
    }
  };
  std::vector<Sorted> sorted;
  sorted.reserve(mesh.faces.size());
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Triangle& t = mesh.faces[f];
    const int first = static_cast<int>(std::min_element(t.begin(), t.end()) - t.begin());
    const int b = t[(first + 1) % 3];
    const int c = t[(first + 2) % 3];
    sorted.push_back({{t[first], std::min(b, c), std::max(b, c)}, b < c ? 0 : 1, f});
  }
  std::sort(sorted.begin(), sorted.end());
  std::vector<bool> remove(mesh.faces.size(), false);
  for (std::size_t start = 0, end = 0; start < sorted.size(); start = end) {
    std::size_t split = start;  // the first face of the group that runs the other way
    for (end = start; end < sorted.size() && sorted[end].vertices == sorted[start].vertices; ++end)
      split += sorted[end].way == 0 ? 1 : 0;
    const std::size_t pairs = std::min(split - start, end - split);
    for (std::size_t i = 0; i < pairs; ++i)
      remove[sorted[start + i].face] = remove[sorted[split + i].face] = true;
  }
  return remove_faces(mesh, remove);
}

int orient_outward(Mesh& mesh) {
  const topology::EdgeTable edges = topology::build_edge_table(mesh);
  const topology::Components components = topology::face_components(mesh, edges);
  std::vector<bool> closed(components.count, true);
  for (int e = 0; e < edges.edge_count(); ++e) {
    if (!edges.is_manifold_edge(e))
      closed[components.of_face[edges.uses[edges.group_starts[e]].face]] = false;
  }
  const Vec3 origin = bounding_box(mesh).center();
  std::vector<double> volume(components.count, 0.0);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const int c = components.of_face[f];
    if (c < 0) continue;
    const Triangle& t = mesh.faces[f];
    const Vec3 a = mesh.vertices[t[0]] - origin;
    volume[c] += a.dot((mesh.vertices[t[1]] - origin).cross(mesh.vertices[t[2]] - origin));
  }
  const std::vector<int> depth = nesting_depths(mesh, components, closed);
  std::vector<bool> flip(components.count, false);
  for (int c = 0; c < components.count; ++c) {
    flip[c] = closed[c] && volume[c] < 0.0 && depth[c] % 2 == 0;
  }
  const auto flipped = static_cast<int>(std::count(flip.begin(), flip.end(), true));
  if (flipped == 0) return 0;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const int c = components.of_face[f];
    if (c >= 0 && flip[c]) std::swap(mesh.faces[f][1], mesh.faces[f][2]);
  }
  return flipped;
}

RepairReport repair_solid(Mesh& mesh, RepairMode mode) {
  RepairReport report;
  report.unreferenced_vertices_removed = remove_unreferenced_vertices(mesh);
  report.duplicate_vertices_merged = merge_duplicate_vertices(mesh);
  if (mode == RepairMode::strict) return report;
  report.degenerate_faces_removed = remove_degenerate_faces(mesh);
  report.opposite_faces_removed = remove_opposite_faces(mesh);
  report.unreferenced_vertices_removed += remove_unreferenced_vertices(mesh);
  report.components_flipped = orient_outward(mesh);
  return report;
}

}  // namespace hfb
