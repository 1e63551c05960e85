// Which triangles a box reproduces: those lying in the closed box, except a triangle lying in
// one of the box's face planes with its normal pointing into the box (its material is outside
// the box, so the block does not carry it).
#pragma once

#include <vector>

#include "hfb/core/box_tree.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// Exact: does `box` cover face f?
bool covers(const Mesh& mesh, int face, const Box& box);

/// Finds the faces a box covers, fast.
class CoverageIndex {
 public:
  explicit CoverageIndex(const Mesh& mesh);
  /// Covered faces in increasing order.
  [[nodiscard]] std::vector<int> covered_faces(const Box& box) const;
  /// Faces whose bounding box meets the closed box, in increasing order.
  [[nodiscard]] std::vector<int> faces_meeting(const Box& box) const;

 private:
  const Mesh* mesh_;
  std::vector<Box> face_boxes_;
  BoxTree tree_;
};

}  // namespace hfb
