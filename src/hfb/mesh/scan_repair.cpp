#include "hfb/mesh/scan_repair.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/mesh/topology.hpp"

namespace hfb {
namespace {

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

}  // namespace

SpeckRemoval remove_specks(Mesh& mesh, double fraction) {
  assert(fraction >= 0.0 && fraction < 1.0);
  const topology::Components components =
      topology::face_components(mesh, topology::build_edge_table(mesh));
  if (components.count < 2) return {};
  std::vector<double> volume = component_volumes(mesh, components);
  for (double& v : volume) v = std::abs(v);
  const double largest = *std::max_element(volume.begin(), volume.end());
  std::vector<char> speck(volume.size());
  for (std::size_t c = 0; c < volume.size(); ++c) speck[c] = volume[c] < fraction * largest ? 1 : 0;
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
