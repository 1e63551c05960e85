// Blunting sharp folds (beyond the paper). At an edge between a face and one that overhangs
// it, with no milling axis that sees both, no strict block can hold the edge: any axis-aligned
// cut that keeps the edge inside one block gives that block an overhang. Smoothing the few
// vertices around such an edge rounds it until an axis sees both sides; the decomposition then
// runs on that copy and restores the details where the blocks allow, as with smoothing
// (docs/smooth.md, "Blunting sharp folds").
#pragma once

#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// Round r (from 0) moves the vertices of the faces still folded and blunt_rings(r) rings
/// around them by blunt_steps(r) umbrella steps. The steps double each round: smoothing a
/// crease's own vertices against their fixed neighbours is what rounds it, and a wider ring
/// moves the crease along without rounding it; every third round adds a ring, for the folds
/// whose neighbours must give way too.
struct BluntOptions {
  /// Rounds of blunting and trying again; [0, 10], default 6. 0: never blunt (a model with
  /// such a fold is refused, InputError).
  int rounds = 6;
  /// Vertex rings around the fold's faces that move in the first round, besides their own
  /// vertices; [0, 10], default 0.
  int rings = 0;
  /// Umbrella steps v += (mean of its neighbours - v) / 2 in the first round; [1, 100],
  /// default 5.
  int steps = 5;
  /// When the rounds do not round the folds of a surface nobody smoothed, it is smoothed as a
  /// whole by this many Taubin iterations (SmoothOptions' factors; each count in [1, 1000],
  /// tried in turn, at most 5) and its folds blunted again: thin sheets such as a scanned
  /// bunny's ears, whose triangles span their thickness, are thinned by blunting alone instead
  /// of rounded. Empty: refuse the model instead. Default {2, 10}.
  std::vector<int> smooth_iterations = {2, 10};
  /// When neither holds the folds, the triangles around them (a ring of faces beyond the
  /// folds' own) are split 1-to-4 this many times, each time around the same places, and the
  /// folds of the finer surface are blunted again, for `refined_rounds` rounds. The split
  /// leaves the solid as it is; blunting a crease between large triangles tilts them into new
  /// folds or through the surface, finer ones round it where it is (a union of parts meeting
  /// at a narrow angle, the claws of a decimated scan). [0, 3], default 2; 0: never.
  int refine_levels = 2;
  /// Rounds of blunting on the refined surface; [1, 10], default 10.
  int refined_rounds = 10;
  /// The blocks of the refined (or remeshed) surface are kept only when their surface, restored,
  /// lies within this fraction of the bounding-box diagonal of the input everywhere (Faithfulness::
  /// deviation.max_relative): many rounds on a few coarse triangles can move them far, and
  /// valid blocks of a different shape are no answer. Blocks of blunting alone (or after
  /// smoothing the surface) farther than this are kept only when neither smoothing first, the
  /// split, the remeshing nor another frame gives closer ones; the closest of them then. Without
  /// a smoothing the user asked for. (0, 1], default 0.02.
  double refined_max_deviation = 0.02;
  /// When the split does not hold them either, the whole surface is remeshed isotropically
  /// (mesh/remesh.hpp: this many iterations, edges of the mean length) and its folds blunted
  /// for `refined_rounds` rounds. A decimated scan is crumpled at the scale of its triangles
  /// (faces folded back onto their neighbours) where the surface it samples is smooth, and
  /// blunting such triangles moves them far; remeshed, only the surface's own folds are left.
  /// The result is held to `refined_max_deviation` from the input. [0, 20], default 3; 0: never.
  int remesh_iterations = 3;
};

/// Rings moved in round r: rings + r / 3.
int blunt_rings(const BluntOptions& options, int round);
/// Umbrella steps in round r: steps * 2^r.
int blunt_steps(const BluntOptions& options, int round);

/// Throws UsageError naming the first option outside its range.
void check_options(const BluntOptions& options);

/// The vertices of the faces whose bounding box, widened by `margin` (model units), holds one of
/// `points`, and `rings` rings of edge neighbours around them.
std::vector<char> vertices_near(const Mesh& mesh, const std::vector<Vec3>& points, double margin,
                                int rings);

/// `mesh` with the vertices `moving` marks smoothed by `steps` umbrella steps of factor 1/2,
/// the others fixed: same faces, same vertex order.
Mesh blunt(const Mesh& mesh, const std::vector<char>& moving, int steps);

}  // namespace hfb
