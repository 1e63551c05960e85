#include "hfb/mesh/check.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>

#include "hfb/core/text.hpp"
#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/mesh/topology.hpp"

namespace hfb {
namespace {

using topology::EdgeTable;

// The distance of a face's corner from the line through its longest edge (0 for a face
// without area).
double height_over_longest_edge(const Mesh& mesh, const Triangle& t) {
  double longest = 0.0, twice_area = 0.0;
  for (int k = 0; k < 3; ++k) {
    const Vec3 edge = mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[t[k]];
    longest = std::max(longest, edge.norm());
    if (k == 0) twice_area = edge.cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
  }
  return longest > 0.0 ? twice_area / longest : 0.0;
}

ManifoldDefects defects_of(const EdgeTable& edges, const std::vector<bool>& pinched) {
  ManifoldDefects defects;
  for (int e = 0; e < edges.edge_count(); ++e) {
    if (edges.is_manifold_edge(e)) continue;
    const int size = edges.group_size(e);
    if (size == 1) {
      ++defects.boundary_edges;
    } else if (size > 2) {
      ++defects.non_manifold_edges;
    } else {
      ++defects.misoriented_edges;
    }
  }
  defects.non_manifold_vertices =
      static_cast<int>(std::count(pinched.begin(), pinched.end(), true));
  return defects;
}

std::optional<Vec3> first_defect_point(const Mesh& mesh, const EdgeTable& edges,
                                       const std::vector<bool>& pinched) {
  for (int e = 0; e < edges.edge_count(); ++e) {
    if (edges.is_manifold_edge(e)) continue;
    const auto [p, q] = edges.ends(e);
    return (mesh.vertices[p] + mesh.vertices[q]) / 2.0;
  }
  const auto vertex = std::find(pinched.begin(), pinched.end(), true);
  if (vertex == pinched.end()) return std::nullopt;
  return mesh.vertices[vertex - pinched.begin()];
}

// Each component's edges, and whether they all are manifold.
void count_component_edges(const EdgeTable& edges, const topology::Components& components,
                           SolidCheck& check, std::vector<bool>& component_closed) {
  for (int e = 0; e < edges.edge_count(); ++e) {
    const int component = components.of_face[edges.uses[edges.group_starts[e]].face];
    ++check.components[component].edges;
    if (!edges.is_manifold_edge(e)) component_closed[component] = false;
  }
}

void measure_components(const Mesh& mesh, const topology::Components& components,
                        SolidCheck& check) {
  const Vec3 origin = bounding_box(mesh).center();  // near the mesh, for accurate volumes
  std::vector<int> last_component(mesh.vertices.size(), -1);
  std::vector<int> order(mesh.faces.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return components.of_face[a] < components.of_face[b]; });
  for (int f : order) {
    const int c = components.of_face[f];
    if (c < 0) continue;
    ComponentCheck& component = check.components[c];
    ++component.faces;
    const Triangle& t = mesh.faces[f];
    for (int v : t) {
      component.box.extend(mesh.vertices[v]);
      if (last_component[v] != c) ++component.vertices;
      last_component[v] = c;
    }
    const Vec3 a = mesh.vertices[t[0]] - origin;
    component.signed_volume +=
        a.dot((mesh.vertices[t[1]] - origin).cross(mesh.vertices[t[2]] - origin)) / 6.0;
  }
}

void find_intersections(const Mesh& mesh, const topology::Components& components,
                        SolidCheck& check) {
  const std::optional<std::vector<std::pair<int, int>>> found = intersecting_faces(mesh);
  check.intersections_tested = found.has_value();
  if (!found) return;
  const std::vector<std::pair<int, int>>& pairs = *found;
  check.intersecting_face_pairs = static_cast<int>(pairs.size());
  for (const auto& [f, g] : pairs) {
    const int a = components.of_face[f];
    const int b = components.of_face[g];
    if (a == b) {
      ++check.intersecting_face_pairs_within_components;
    } else {
      check.intersecting_components.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  auto& list = check.intersecting_components;
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
}

cgal::InexactMesh component_mesh(const Mesh& mesh, const topology::Components& components, int c) {
  Mesh part;
  part.vertices = mesh.vertices;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (components.of_face[f] == c) part.faces.push_back(mesh.faces[f]);
  }
  remove_unreferenced_vertices(part);
  return cgal::to_surface_mesh<cgal::InexactMesh>(part);
}

/// The nested pairs and depths of the components; tested only when nothing intersects.
void find_nesting(const Mesh& mesh, const topology::Components& components, SolidCheck& check) {
  const std::vector<bool> closed(check.components.size(), true);
  const std::vector<int> depth = nesting_depths(mesh, components, closed, &check.nested_components);
  for (std::size_t c = 0; c < depth.size(); ++c) check.components[c].depth = depth[c];
}

std::string plural(int count, const std::string& singular, const std::string& plural_form) {
  return std::to_string(count) + " " + (count == 1 ? singular : plural_form);
}

std::string component_list(const std::vector<std::pair<int, int>>& pairs, const char* joiner) {
  std::string text;
  for (std::size_t i = 0; i < pairs.size() && i < 3; ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(pairs[i].first + 1) + joiner + std::to_string(pairs[i].second + 1);
  }
  if (pairs.size() > 3) text += ", ...";
  return text;
}

}  // namespace

std::vector<int> nesting_depths(const Mesh& mesh, const topology::Components& components,
                                const std::vector<bool>& closed,
                                std::vector<std::pair<int, int>>* nested) {
  const int count = components.count;
  std::vector<int> first_vertex(count, -1);
  std::vector<Box> box(count);
  for (int f = static_cast<int>(mesh.faces.size()) - 1; f >= 0; --f) {
    const int c = components.of_face[f];
    if (c < 0) continue;
    first_vertex[c] = mesh.faces[f][0];
    for (int v : mesh.faces[f]) box[c].extend(mesh.vertices[v]);
  }
  std::vector<int> depth(count, 0);
  std::vector<std::pair<int, int>> pairs;
  using Inside = CGAL::Side_of_triangle_mesh<cgal::InexactMesh, cgal::Epick>;
  for (int outer = 0; outer < count; ++outer) {
    if (!closed[outer]) continue;
    std::unique_ptr<cgal::InexactMesh> outer_mesh;
    std::unique_ptr<Inside> inside;
    for (int inner = 0; inner < count; ++inner) {
      if (inner == outer || !closed[inner] || !box[outer].contains(box[inner])) continue;
      if (!inside) {
        outer_mesh = std::make_unique<cgal::InexactMesh>(component_mesh(mesh, components, outer));
        inside = std::make_unique<Inside>(*outer_mesh);
      }
      const Vec3& p = mesh.vertices[first_vertex[inner]];
      if ((*inside)(cgal::Epick::Point_3(p.x(), p.y(), p.z())) == CGAL::ON_BOUNDED_SIDE) {
        pairs.emplace_back(inner, outer);
        ++depth[inner];
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  if (nested != nullptr) *nested = std::move(pairs);
  return depth;
}

std::optional<std::vector<std::pair<int, int>>> intersecting_faces(const Mesh& mesh) {
  cgal::InexactMesh sm;
  std::vector<cgal::InexactMesh::Vertex_index> vertex;
  vertex.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) vertex.push_back(sm.add_vertex({p.x(), p.y(), p.z()}));
  std::vector<int> mesh_face;  // Surface_mesh face index -> mesh face index
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Triangle& t = mesh.faces[f];
    if (topology::has_repeated_index(t)) continue;
    if (sm.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]) == cgal::InexactMesh::null_face()) {
      return std::nullopt;
    }
    mesh_face.push_back(f);
  }
  std::vector<std::pair<cgal::InexactMesh::Face_index, cgal::InexactMesh::Face_index>> found;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(found));
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [f, g] : found) {
    if (f == g) continue;  // a degenerate face, counted separately
    const int a = mesh_face[f.idx()];
    const int b = mesh_face[g.idx()];
    pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::optional<int> ComponentCheck::genus() const {
  if (!closed_manifold) return std::nullopt;
  return (2 - (vertices - edges + faces)) / 2;
}

int SolidCheck::misoriented_components() const {
  return static_cast<int>(std::count_if(components.begin(), components.end(),
                                        [](const ComponentCheck& c) { return c.misoriented(); }));
}

bool SolidCheck::usable() const {
  return faces > 0 && degenerate_faces == 0 && closed_manifold() && misoriented_components() == 0 &&
         intersections_tested && intersecting_face_pairs == 0;
}

ManifoldDefects count_manifold_defects(const Mesh& mesh) {
  const EdgeTable edges = topology::build_edge_table(mesh);
  return defects_of(edges, topology::pinched_vertices(mesh, edges));
}

bool is_closed_manifold(const Mesh& mesh) {
  return count_manifold_defects(mesh).none();
}

SolidCheck check_solid(const Mesh& mesh) {
  SolidCheck check;
  check.faces = static_cast<int>(mesh.faces.size());
  std::vector<bool> used(mesh.vertices.size(), false);
  for (int f = 0; f < check.faces; ++f) {
    for (int v : mesh.faces[f]) used[v] = true;
    if (topology::has_repeated_index(mesh.faces[f]) || topology::is_zero_area(mesh, f))
      ++check.degenerate_faces;
  }
  check.vertices = static_cast<int>(std::count(used.begin(), used.end(), true));

  const EdgeTable edges = topology::build_edge_table(mesh);
  const topology::Components components = topology::face_components(mesh, edges);
  check.components.resize(components.count);
  std::vector<bool> component_closed(components.count, true);
  count_component_edges(edges, components, check, component_closed);
  const std::vector<bool> pinched = topology::pinched_vertices(mesh, edges);
  static_cast<ManifoldDefects&>(check) = defects_of(edges, pinched);
  check.first_defect_at = first_defect_point(mesh, edges, pinched);
  for (int f = 0; f < check.faces; ++f) {
    const int c = components.of_face[f];
    if (c >= 0 &&
        (pinched[mesh.faces[f][0]] || pinched[mesh.faces[f][1]] || pinched[mesh.faces[f][2]])) {
      component_closed[c] = false;
    }
  }
  measure_components(mesh, components, check);
  for (int c = 0; c < components.count; ++c)
    check.components[c].closed_manifold = component_closed[c];

  if (check.faces > 0 && check.closed_manifold()) {
    find_intersections(mesh, components, check);
    if (check.intersections_tested && check.intersecting_face_pairs == 0 && components.count > 1) {
      find_nesting(mesh, components, check);
    }
  }
  return check;
}

std::string describe_problems(const SolidCheck& check) {
  if (check.faces == 0) return "no faces";
  std::vector<std::string> problems;
  if (!check.closed_manifold()) {
    std::vector<std::string> counts;
    if (check.boundary_edges > 0)
      counts.push_back(plural(check.boundary_edges, "boundary edge", "boundary edges"));
    if (check.non_manifold_edges > 0) {
      counts.push_back(plural(check.non_manifold_edges, "non-manifold edge", "non-manifold edges"));
    }
    if (check.non_manifold_vertices > 0) {
      counts.push_back(
          plural(check.non_manifold_vertices, "non-manifold vertex", "non-manifold vertices"));
    }
    if (check.misoriented_edges > 0) {
      counts.push_back(plural(check.misoriented_edges, "edge", "edges") +
                       " where neighbouring faces disagree in orientation");
    }
    std::vector<std::string> remedies;
    if (check.boundary_edges > 0) remedies.emplace_back("close the holes");
    if (check.non_manifold_edges > 0 || check.non_manifold_vertices > 0) {
      remedies.emplace_back(
          "separate or unite the parts that touch (parts that meet only along an edge or at a "
          "point, as voxels on a diagonal, must be joined by more or moved apart)");
    }
    if (check.misoriented_edges > 0) remedies.emplace_back("orient the faces consistently");
    std::string where;
    if (check.first_defect_at) {
      const Vec3& p = *check.first_defect_at;
      std::ostringstream text;
      text << " (the first at (" << p.x() << ", " << p.y() << ", " << p.z() << "))";
      where = text.str();
    }
    problems.push_back("not a closed 2-manifold: " + join(counts, ", ") + where + "; " +
                       join(remedies, ", ") + " or remesh");
  }
  if (check.closed_manifold() && !check.intersections_tested) {
    problems.emplace_back(
        "self-intersections could not be tested (CGAL's halfedge mesh rejected a face); "
        "please report this mesh");
  }
  if (check.degenerate_faces > 0) {
    problems.push_back(plural(check.degenerate_faces, "degenerate (zero-area) face",
                              "degenerate (zero-area) faces") +
                       " that cannot be removed without opening the mesh; remesh");
  }
  int inward = 0;
  std::vector<std::string> cavities;  // walls of cavities that face away from them
  for (int c = 0; c < static_cast<int>(check.components.size()); ++c) {
    if (!check.components[c].misoriented()) continue;
    if (check.components[c].cavity_wall()) {
      cavities.push_back(std::to_string(c + 1));
    } else {
      ++inward;
    }
  }
  if (inward > 0) {
    problems.push_back(plural(inward, "component is", "components are") +
                       " oriented inward (faces point into the solid); flip their faces");
  }
  if (cavities.size() == 1) {
    problems.push_back("component " + cavities[0] +
                       " lies inside another component but faces outward: flip its faces if it "
                       "is a cavity's wall (they must point into the cavity), or remove it if it "
                       "is a part left inside the solid");
  } else if (cavities.size() > 1) {
    problems.push_back("components " + join(cavities, ", ") +
                       " lie inside other components but face outward: flip their faces if they "
                       "are cavities' walls (they must point into the cavity), or remove them if "
                       "they are parts left inside the solid");
  }
  const auto within = check.intersecting_face_pairs;
  if (within > 0) {
    std::string text =
        "self-intersecting: " + plural(within, "pair", "pairs") + " of faces intersect";
    if (!check.intersecting_components.empty()) {
      text += " (components " + component_list(check.intersecting_components, " and ") +
              " intersect each other)";
    }
    problems.push_back(text + "; repair the mesh, e.g. with a boolean union of its parts");
  }
  return join(problems, "; ");
}

std::optional<Mesh> mend_rounding_noise(const Mesh& mesh) {
  double magnitude = 0.0;
  for (const Vec3& p : mesh.vertices) magnitude = std::max(magnitude, p.cwiseAbs().maxCoeff());
  const double ulp = magnitude * std::numeric_limits<double>::epsilon();
  std::optional<bool> usable_as_is;  // worked out when a flip is first considered
  for (double ulps : {1.0, 4.0, 16.0, 64.0, 256.0, 4096.0}) {
    const double tolerance = ulps * ulp;
    Mesh mended = mesh;
    const int welds = weld_close_vertices(mended, tolerance);
    remove_degenerate_faces(mended);
    remove_unreferenced_vertices(mended);
    if (welds > 0 && check_solid(mended).usable()) return mended;
    if (usable_as_is.value_or(false)) continue;  // thin faces that fold nothing stay
    const auto thin = [tolerance](const Mesh& m, const Triangle& t) {
      return height_over_longest_edge(m, t) <= tolerance;
    };
    if (std::none_of(mended.faces.begin(), mended.faces.end(),
                     [&](const Triangle& t) { return thin(mended, t); })) {
      continue;
    }
    if (!usable_as_is) usable_as_is = check_solid(mesh).usable();
    if (*usable_as_is) continue;
    if (flip_thin_faces(mended, thin) > 0 && check_solid(mended).usable()) return mended;
  }
  return std::nullopt;
}

}  // namespace hfb
