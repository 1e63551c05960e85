// Topological checks of block meshes: components, closedness, manifoldness, orientation and
// self-intersection. Counted directly on the indexed faces so that defective meshes, which
// a halfedge structure cannot hold, are measured rather than rejected.
#include <algorithm>
#include <optional>
#include <unordered_map>

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include "hfb/core/disjoint_sets.hpp"
#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/validate/checks.hpp"

namespace hfb {
namespace {

struct PointHash {
  std::size_t operator()(const Vec3& p) const {
    std::size_t h = 0;
    for (int i = 0; i < 3; ++i) h = h * 1000003u ^ std::hash<double>()(p[i]);
    return h;
  }
};
struct PointEqual {
  bool operator()(const Vec3& a, const Vec3& b) const { return a == b; }
};

/// Faces with a repeated vertex or exactly collinear corners.
int count_degenerate_faces(const Mesh& mesh) {
  int count = 0;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (topology::has_repeated_index(mesh.faces[f]) || topology::is_zero_area(mesh, f)) ++count;
  }
  return count;
}

/// nullopt when the halfedge structure cannot take the mesh (then it is not checked).
std::optional<int> count_self_intersecting_pairs(const Mesh& mesh) {
  int skipped = 0;
  const auto sm = cgal::to_surface_mesh<cgal::InexactMesh>(mesh, &skipped);
  if (skipped > 0) return std::nullopt;
  using Face = cgal::InexactMesh::Face_index;
  std::vector<std::pair<Face, Face>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));
  // Degenerate faces come as (f, f); they are counted separately.
  return static_cast<int>(
      std::count_if(pairs.begin(), pairs.end(), [](const auto& p) { return p.first != p.second; }));
}

/// Faces grouped by connectivity through shared vertex indices; groups ordered by their
/// first face, faces ascending.
std::vector<std::vector<int>> vertex_connected_faces(const Mesh& mesh) {
  DisjointSets sets(mesh.vertices.size());
  for (const Triangle& t : mesh.faces) {
    sets.unite(t[0], t[1]);
    sets.unite(t[0], t[2]);
  }
  std::vector<int> group_of_root(mesh.vertices.size(), -1);
  std::vector<std::vector<int>> groups;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const int root = sets.find(mesh.faces[f][0]);
    if (group_of_root[root] < 0) {
      group_of_root[root] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[group_of_root[root]].push_back(f);
  }
  return groups;
}

/// The faces `faces` of `mesh` with only the vertices they use.
Mesh sub_mesh(const Mesh& mesh, const std::vector<int>& faces) {
  Mesh out;
  std::vector<int> local(mesh.vertices.size(), -1);
  out.faces.reserve(faces.size());
  for (int f : faces) {
    Triangle t{};
    for (int k = 0; k < 3; ++k) {
      int& index = local[mesh.faces[f][k]];
      if (index < 0) {
        index = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[mesh.faces[f][k]]);
      }
      t[k] = index;
    }
    out.faces.push_back(t);
  }
  return out;
}

bool is_closed(const Mesh& mesh) {
  return count_manifold_defects(mesh).boundary_edges == 0;
}

}  // namespace

Mesh merge_coincident_vertices(const Mesh& mesh) {
  Mesh out;
  std::unordered_map<Vec3, int, PointHash, PointEqual> index_of;
  out.faces.reserve(mesh.faces.size());
  for (const Triangle& t : mesh.faces) {
    Triangle merged{};
    for (int k = 0; k < 3; ++k) {
      Vec3 p = mesh.vertices[t[k]];
      p = p + Vec3::Zero();  // -0.0 + 0.0 == +0.0: one key for both zeros
      const auto [it, inserted] = index_of.try_emplace(p, static_cast<int>(out.vertices.size()));
      if (inserted) out.vertices.push_back(p);
      merged[k] = it->second;
    }
    out.faces.push_back(merged);
  }
  return out;
}

std::vector<Mesh> split_components(const Mesh& mesh) {
  // Closed pieces with their own vertices stay blocks of their own, even where they touch
  // others; the rest (soups, open sheets) is merged at coincident vertices and split again.
  std::vector<std::pair<int, Mesh>> parts;  // (first face in `mesh`, component)
  std::vector<int> loose_faces;
  for (const std::vector<int>& group : vertex_connected_faces(mesh)) {
    Mesh part = merge_coincident_vertices(sub_mesh(mesh, group));
    if (is_closed(part)) {
      parts.emplace_back(group.front(), std::move(part));
    } else {
      loose_faces.insert(loose_faces.end(), group.begin(), group.end());
    }
  }
  std::sort(loose_faces.begin(), loose_faces.end());
  const Mesh loose = merge_coincident_vertices(sub_mesh(mesh, loose_faces));
  for (const std::vector<int>& group : vertex_connected_faces(loose)) {
    parts.emplace_back(loose_faces[group.front()], sub_mesh(loose, group));
  }
  std::sort(parts.begin(), parts.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Mesh> components;
  components.reserve(parts.size());
  for (auto& part : parts) components.push_back(std::move(part.second));
  return components;
}

TopologyReport check_topology(const Mesh& input) {
  const Mesh mesh = merge_coincident_vertices(input);
  TopologyReport report;
  report.vertices = static_cast<int>(mesh.vertices.size());
  report.faces = static_cast<int>(mesh.faces.size());
  static_cast<ManifoldDefects&>(report) = count_manifold_defects(mesh);
  report.degenerate_faces = count_degenerate_faces(mesh);
  report.volume = signed_volume(mesh);
  // Faces with a repeated vertex take no part in the edges counted above; they are left out
  // of the self-intersection test too (they are reported as degenerate).
  Mesh proper = mesh;
  std::erase_if(proper.faces, topology::has_repeated_index);
  if (report.closed() && report.manifold() && report.consistently_oriented() &&
      !proper.faces.empty()) {
    const std::optional<int> pairs = count_self_intersecting_pairs(proper);
    report.self_intersection_checked = pairs.has_value();
    report.self_intersecting_pairs = pairs.value_or(0);
  }
  return report;
}

}  // namespace hfb
