#include "support/decimated.hpp"

#include <cmath>

#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_ratio_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb::test {

Mesh decimated_bumpy_sphere(double amplitude, double ratio) {
  Mesh bumpy = shapes::sphere({1.0, 5});
  const double k = 30.0;
  for (Vec3& v : bumpy.vertices) {
    const Vec3 n = v.normalized();
    v = n * (1.0 + amplitude * std::sin(k * n.x()) * std::sin(k * n.y()) * std::sin(k * n.z()));
  }
  auto surface = cgal::to_surface_mesh<cgal::InexactMesh>(bumpy);
  namespace SMS = CGAL::Surface_mesh_simplification;
  SMS::edge_collapse(surface, SMS::Count_ratio_stop_predicate<cgal::InexactMesh>(ratio));
  surface.collect_garbage();
  return apply_rotation(cgal::from_surface_mesh(surface), parse_rotation("30,40,50"));
}

DecomposeOptions options_leaving_only_remeshing() {
  DecomposeOptions options;
  options.candidate_sets = 2;
  options.blunt.rounds = 1;
  options.blunt.smooth_iterations.clear();
  options.blunt.refine_levels = 0;
  options.blunt.refined_max_deviation = 0.05;
  return options;
}

}  // namespace hfb::test
