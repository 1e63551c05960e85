// 1-to-4 subdivision of selected triangles, kept conforming: neighbours of split triangles
// are split 1-to-2 (or 1-to-4 when two or three of their edges are split), so the mesh stays
// a closed 2-manifold. Used where a triangle is larger than the local feature size and its
// own bounding box is no valid seed (paper, end of 4.5).
#pragma once

#include <vector>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct RefineResult {
  Mesh mesh;
  int split_faces = 0;     ///< input faces split 1-to-4 (selected or promoted)
  int bisected_faces = 0;  ///< input faces split 1-to-2 to stay conforming
};

/// Splits the faces in `selected` 1-to-4 at edge midpoints.
RefineResult refine_faces(const Mesh& mesh, const std::vector<int>& selected);

}  // namespace hfb
