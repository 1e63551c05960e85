#include "hfb/mesh/remesh.hpp"

#include <string>

#include <CGAL/Polygon_mesh_processing/remesh.h>

#include "hfb/core/error.hpp"
#include "hfb/mesh/cgal_mesh.hpp"

namespace hfb {

void check_options(const RemeshOptions& options) {
  if (!(options.edge_length_scale > 0.0 && options.edge_length_scale <= 10.0)) {
    throw UsageError("remeshing edge length scale " + std::to_string(options.edge_length_scale) +
                     " must be in (0, 10] (a multiple of the mean edge length)");
  }
  if (options.iterations < 1 || options.iterations > 20) {
    throw UsageError("remeshing iterations " + std::to_string(options.iterations) +
                     " must be in [1, 20]");
  }
}

Mesh remesh_isotropic(const Mesh& mesh, const RemeshOptions& options) {
  check_options(options);
  if (mesh.faces.empty()) return mesh;
  auto surface = cgal::to_surface_mesh<cgal::InexactMesh>(mesh);
  CGAL::Polygon_mesh_processing::isotropic_remeshing(
      faces(surface), options.edge_length_scale * mean_edge_length(mesh), surface,
      CGAL::parameters::number_of_iterations(options.iterations));
  surface.collect_garbage();
  return cgal::from_surface_mesh(surface);
}

}  // namespace hfb
