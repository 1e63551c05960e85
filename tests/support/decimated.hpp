// A scan-like test mesh: a fine, bumpy surface decimated without regard to its shape.
#pragma once

#include "hfb/decompose.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb::test {

/// An icosphere of radius 1 (5 subdivisions, 20480 faces) with bumps of `amplitude` (model
/// units) along its normals, 1 + amplitude * sin(k x) sin(k y) sin(k z) with k = 30, decimated
/// to `ratio` of its edges by CGAL's edge collapse (Lindstrom-Turk), then turned by 30, 40, 50
/// degrees. The bumps are about two of the decimated triangles wide: the decimation crumples
/// them, as decimated scans are crumpled, into faces folded against their neighbours that
/// remeshing smooths away.
Mesh decimated_bumpy_sphere(double amplitude = 0.08, double ratio = 0.03);

/// Options under which only remeshing holds decimated_bumpy_sphere's folds: 2 candidate sets,
/// blunting held to one round, neither smoothing nor splitting, and the deviation limit raised
/// to 5 % (its crumples are about 3 % of the diagonal high).
DecomposeOptions options_leaving_only_remeshing();

}  // namespace hfb::test
