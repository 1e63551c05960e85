#include "hfb/mesh/scan_repair.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/holes.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/mesh/topology.hpp"

namespace hfb {
namespace {

// Folds that decimation pinched off become tiny closed pockets once the cut frees them (the
// dragon decimated to 48,000 faces leaves three, of 0.001 to 0.007 % of its volume, facing in).
constexpr double pocket_fraction = 1e-3;

// Six times the volume each component encloses, signed (positive when its faces point out).
std::vector<double> component_volumes(const Mesh& mesh, const topology::Components& components) {
  std::vector<double> volume(components.count, 0.0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const int c = components.of_face[f];
    if (c < 0) continue;
    const Triangle& t = mesh.faces[f];
    volume[c] += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return volume;
}

// The vertices of the non-manifold and misoriented edges and the pinched vertices, and how many
// of each there are.
struct ManifoldSpots {
  std::vector<char> vertex;
  int edges = 0;
  int vertices = 0;
};

ManifoldSpots manifold_spots(const Mesh& mesh) {
  const topology::EdgeTable edges = topology::build_edge_table(mesh);
  ManifoldSpots spots{std::vector<char>(mesh.vertices.size(), 0)};
  for (int e = 0; e < edges.edge_count(); ++e) {
    if (edges.group_size(e) < 2 || edges.is_manifold_edge(e)) continue;
    ++spots.edges;
    const auto [a, b] = edges.ends(e);
    spots.vertex[a] = spots.vertex[b] = 1;
  }
  const std::vector<bool> pinched = topology::pinched_vertices(mesh, edges);
  for (std::size_t v = 0; v < pinched.size(); ++v) {
    if (!pinched[v] || spots.vertex[v] != 0) continue;
    ++spots.vertices;
    spots.vertex[v] = 1;
  }
  return spots;
}

// Removes the faces with a corner in `spot`, marking all their corners in `touched`.
int remove_faces_at(Mesh& mesh, const std::vector<char>& spot, std::vector<char>& touched) {
  const auto at_spot = [&](const Triangle& t) {
    return !topology::has_repeated_index(t) &&
           (spot[t[0]] != 0 || spot[t[1]] != 0 || spot[t[2]] != 0);
  };
  const std::size_t before = mesh.faces.size();
  for (const Triangle& t : mesh.faces) {
    if (at_spot(t)) touched[t[0]] = touched[t[1]] = touched[t[2]] = 1;
  }
  std::erase_if(mesh.faces, at_spot);
  return static_cast<int>(before - mesh.faces.size());
}

// Removes the components enclosing under `fraction` of the largest one's volume, of those with a
// vertex marked in `among` (all when it is empty), with the vertices only they use.
SpeckRemoval remove_small_components(Mesh& mesh, double fraction, const std::vector<char>& among) {
  assert(fraction >= 0.0 && fraction < 1.0);
  const topology::Components components =
      topology::face_components(mesh, topology::build_edge_table(mesh));
  if (components.count < 2) return {};
  std::vector<double> volume = component_volumes(mesh, components);
  for (double& v : volume) v = std::abs(v);
  const double largest = *std::max_element(volume.begin(), volume.end());
  std::vector<char> speck(volume.size());
  for (std::size_t c = 0; c < volume.size(); ++c) speck[c] = volume[c] < fraction * largest ? 1 : 0;
  if (!among.empty()) {
    std::vector<char> marked(volume.size(), 0);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const int c = components.of_face[f];
      const Triangle& t = mesh.faces[f];
      const auto in = [&](int v) { return v < static_cast<int>(among.size()) && among[v] != 0; };
      if (c >= 0 && (in(t[0]) || in(t[1]) || in(t[2]))) marked[c] = 1;
    }
    for (std::size_t c = 0; c < volume.size(); ++c) speck[c] = speck[c] != 0 && marked[c] != 0;
  }
  SpeckRemoval removal;
  removal.specks_removed = static_cast<int>(std::count(speck.begin(), speck.end(), 1));
  if (removal.specks_removed == 0) return removal;
  std::vector<Triangle> kept;
  kept.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const int c = components.of_face[f];
    if (c >= 0 && speck[c] != 0) {
      ++removal.faces_removed;
    } else {
      kept.push_back(mesh.faces[f]);
    }
  }
  mesh.faces = std::move(kept);
  remove_unreferenced_vertices(mesh);
  return removal;
}

}  // namespace

NonManifoldCut cut_out_non_manifold(Mesh& mesh, int rounds) {
  assert(rounds >= 1);
  NonManifoldCut cut;
  std::vector<char> touched(mesh.vertices.size(), 0);
  for (int round = 0; round < rounds; ++round) {
    const ManifoldSpots spots = manifold_spots(mesh);
    if (round == 0) {
      cut.edges = spots.edges;
      cut.vertices = spots.vertices;
    }
    if (spots.edges + spots.vertices == 0) break;
    cut.faces_removed += remove_faces_at(mesh, spots.vertex, touched);
  }
  if (cut.faces_removed > 0) {
    const HoleFilling filling =
        fill_holes(mesh, HolePatch::faired, [&](const std::vector<int>& loop) {
          return std::any_of(loop.begin(), loop.end(), [&](int v) { return touched[v] != 0; });
        });
    cut.holes_filled = filling.holes_filled;
    cut.faces_added = filling.faces_added;
    const SpeckRemoval pockets = remove_small_components(mesh, pocket_fraction, touched);
    cut.pockets_removed = pockets.specks_removed;
    cut.faces_removed += pockets.faces_removed;
    remove_unreferenced_vertices(mesh);
  }
  const ManifoldSpots left = manifold_spots(mesh);
  cut.complete = left.edges + left.vertices == 0;
  return cut;
}

SpeckRemoval remove_specks(Mesh& mesh, double fraction) {
  return remove_small_components(mesh, fraction, {});
}

bool remove_self_intersections(Mesh& mesh) {
  int skipped = 0;
  auto surface = cgal::to_surface_mesh<cgal::InexactMesh>(mesh, &skipped);
  if (skipped > 0) return false;
  try {
    namespace PMP = CGAL::Polygon_mesh_processing;
    if (!PMP::experimental::remove_self_intersections(surface,
                                                      CGAL::parameters::preserve_genus(false))) {
      return false;
    }
  } catch (const CGAL::Failure_exception&) {  // a precondition of its remeshing failed
    return false;
  }
  surface.collect_garbage();
  mesh = cgal::from_surface_mesh(surface);
  return true;
}

}  // namespace hfb
