#include "hfb/mesh/unite.hpp"

// GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's self-intersection test that
// corefinement instantiates with Epeck.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cassert>
#include <exception>
#include <numeric>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/mesh/topology.hpp"

namespace hfb {
namespace {

// The faces of each component, as a mesh of their own vertices (in a closed 2-manifold every
// vertex belongs to one component).
std::vector<Mesh> split_components(const Mesh& mesh, const topology::Components& components) {
  std::vector<Mesh> parts(components.count);
  std::vector<int> local(mesh.vertices.size(), -1);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    Mesh& part = parts[components.of_face[f]];
    Triangle t = mesh.faces[f];
    for (int& v : t) {
      if (local[v] < 0) {
        local[v] = static_cast<int>(part.vertices.size());
        part.vertices.push_back(mesh.vertices[v]);
      }
      v = local[v];
    }
    part.faces.push_back(t);
  }
  return parts;
}

// Groups of components joined by intersecting pairs: per component, the lowest index of its
// group.
std::vector<int> intersecting_groups(const SolidCheck& check) {
  std::vector<int> parent(check.components.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [a, b] : check.intersecting_components) {
    const int ra = topology::find_root(parent, a);
    const int rb = topology::find_root(parent, b);
    parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  for (int c = 0; c < static_cast<int>(parent.size()); ++c)
    parent[c] = topology::find_root(parent, c);
  return parent;
}

// A union's volume lies between its largest part's and the parts' sum (model units^3; a
// relative slack of 1e-9 for the rounding).
bool plausible_volume(const Mesh& united, const std::vector<const Mesh*>& parts) {
  double largest = 0.0, sum = 0.0;
  for (const Mesh* part : parts) {
    const double v = signed_volume(*part);
    largest = std::max(largest, v);
    sum += v;
  }
  const double v = signed_volume(united);
  return v >= largest * (1.0 - 1e-9) && v <= sum * (1.0 + 1e-9);
}

void append(Mesh& to, const Mesh& part) {
  const auto offset = static_cast<int>(to.vertices.size());
  to.vertices.insert(to.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const Triangle& t : part.faces)
    to.faces.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

}  // namespace

// The union of two parts, or nullopt when CGAL cannot make it a 2-manifold or refuses them.
std::optional<cgal::ExactMesh> united_pair(cgal::ExactMesh& a, cgal::ExactMesh& b) {
  cgal::ExactMesh united;
  try {
    if (!CGAL::Polygon_mesh_processing::corefine_and_compute_union(a, b, united))
      return std::nullopt;
  } catch (const std::exception&) {  // CGAL's precondition failures on degenerate input
    return std::nullopt;
  }
  return united;
}

// United in pairs, then pairs of those, and so on: each face takes part in about
// log2(parts) unions, where uniting one part at a time would corefine the whole each time. Two
// neighbours in the list may touch along an edge only (two voxels on a diagonal), which no
// 2-manifold holds though the whole union may: such a pair is not united on that level, and
// each of them goes on to be paired with another. A level that unites nothing ends the search.
std::optional<Mesh> exact_union(const std::vector<const Mesh*>& parts) {
  std::vector<cgal::ExactMesh> level;
  level.reserve(parts.size());
  for (const Mesh* part : parts) level.push_back(cgal::to_surface_mesh<cgal::ExactMesh>(*part));
  while (level.size() > 1) {
    std::vector<cgal::ExactMesh> next;
    std::size_t i = 0;
    while (i < level.size()) {
      std::optional<cgal::ExactMesh> united;
      if (i + 1 < level.size()) united = united_pair(level[i], level[i + 1]);
      next.push_back(united ? std::move(*united) : std::move(level[i]));
      i += united ? 2 : 1;
    }
    if (next.size() == level.size()) return std::nullopt;
    level = std::move(next);
  }
  return cgal::from_surface_mesh(level.front());
}

bool parts_can_be_united(const SolidCheck& check) {
  if (check.faces == 0 || check.degenerate_faces > 0 || !check.closed_manifold() ||
      !check.intersections_tested || check.intersecting_face_pairs == 0 ||
      check.intersecting_face_pairs_within_components > 0) {
    return false;
  }
  return std::all_of(check.intersecting_components.begin(), check.intersecting_components.end(),
                     [&](const std::pair<int, int>& pair) {
                       return check.components[pair.first].signed_volume > 0.0 &&
                              check.components[pair.second].signed_volume > 0.0;
                     });
}

std::optional<UnitedParts> unite_intersecting_parts(const Mesh& mesh, const SolidCheck& check) {
  assert(parts_can_be_united(check));
  const topology::EdgeTable edges = topology::build_edge_table(mesh);
  const topology::Components components = topology::face_components(mesh, edges);
  assert(components.count == static_cast<int>(check.components.size()));
  const std::vector<Mesh> parts = split_components(mesh, components);
  const std::vector<int> group = intersecting_groups(check);

  std::vector<std::vector<const Mesh*>> groups(components.count);
  for (int c = 0; c < components.count; ++c) groups[group[c]].push_back(&parts[c]);

  UnitedParts united;
  for (const std::vector<const Mesh*>& members : groups) {
    if (members.empty()) continue;
    if (members.size() == 1) {
      append(united.mesh, *members.front());
      continue;
    }
    std::optional<Mesh> boundary = exact_union(members);
    if (!boundary || !plausible_volume(*boundary, members)) return std::nullopt;
    append(united.mesh, *boundary);
    united.parts_united += static_cast<int>(members.size());
    ++united.unions;
  }
  remove_degenerate_faces(united.mesh);
  remove_unreferenced_vertices(united.mesh);
  united.check = check_solid(united.mesh);
  if (united.check.usable()) return united;
  std::optional<Mesh> mended = mend_rounding_noise(united.mesh);
  if (!mended) return std::nullopt;
  united.mesh = std::move(*mended);
  united.check = check_solid(united.mesh);
  return united;
}

}  // namespace hfb
