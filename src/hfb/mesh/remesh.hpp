// Isotropic remeshing: the same surface over new, evenly shaped triangles. Decimated scans
// are crumpled at the scale of their triangles (slivers and faces folded against their
// neighbours) where the surface they sample is smooth; such folds no milling axis sees both
// sides of, and blunting them moves the big triangles around them far. Remeshed, only the
// surface's own sharp features are left folded.
#pragma once

#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct RemeshOptions {
  /// Target edge length, a multiple of the mesh's mean edge length; (0, 10], default 1 (about
  /// as many triangles as before; a finer target leaves about as many folds on a scan).
  double edge_length_scale = 1.0;
  /// Rounds of splitting, collapsing, flipping and relaxing (CGAL isotropic_remeshing);
  /// [1, 20], default 3.
  int iterations = 3;
};

/// Throws UsageError naming the first option outside its range.
void check_options(const RemeshOptions& options);

/// `mesh` (closed, 2-manifold) remeshed: edges split and collapsed towards the target length,
/// flipped towards valence 6, vertices relaxed tangentially and projected back onto `mesh`
/// (CGAL Polygon_mesh_processing::isotropic_remeshing). Deterministic. Nothing is checked: the
/// result may cross itself where two sheets of the surface lie closer than the target length,
/// which check_solid reports.
Mesh remesh_isotropic(const Mesh& mesh, const RemeshOptions& options = {});

}  // namespace hfb
