// A box whose covered faces lie on several separate pieces of the surface becomes several
// blocks, yet the minimal covering would count it once. Splitting such candidates into one box
// per piece makes the covering count blocks, not boxes (the reference split boxes the same way).
#pragma once

#include <vector>

#include "hfb/core/geometry.hpp"
#include "hfb/grow/coverage.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// Faces sharing an edge with each face (closed manifold meshes: three per face).
std::vector<std::array<int, 3>> face_neighbours(const Mesh& mesh);

/// The covered faces of a box milled along `d`, grouped by the connected pieces of the surface
/// inside the box (faces meeting its open interior, joined across shared edges), and for each
/// group the box narrowed across the milling axis to the group's faces. Along the milling axis
/// the box keeps its extent, so each block keeps its base. One group: the box as it is.
struct Patch {
  Box box;
  std::vector<int> covered;  ///< covered faces of the narrowed box, increasing
};
std::vector<Patch> split_into_patches(const Mesh& mesh,
                                      const std::vector<std::array<int, 3>>& neighbours,
                                      const CoverageIndex& coverage, const Box& box, Direction d,
                                      const std::vector<int>& covered);

}  // namespace hfb
