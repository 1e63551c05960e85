// The region a block is cut from: its box minus the boxes processed before it, an orthogonal
// polyhedron described by the cells of the arrangement of the boxes' planes.
#pragma once

#include <array>
#include <vector>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

class Region {
 public:
  /// `box` minus the union of `removed` (boxes that do not overlap it may be included).
  Region(const Box& box, const std::vector<Box>& removed);

  [[nodiscard]] const Box& box() const { return box_; }
  [[nodiscard]] bool empty() const;
  /// The region is the whole box (nothing removed from it).
  [[nodiscard]] bool is_box() const;
  /// Its boundary as a closed triangle mesh (outward), or nullopt-like empty mesh when the
  /// region is empty. `manifold` is set to false when cells touch along an edge or at a vertex
  /// only, which a halfedge mesh cannot represent.
  [[nodiscard]] Mesh boundary(bool& manifold) const;
  /// Disjoint boxes whose union is the region (cells merged greedily, deterministic).
  [[nodiscard]] std::vector<Box> box_partition() const;
  /// The planes the region's boundary lies in, per axis (sorted).
  [[nodiscard]] const std::array<std::vector<double>, 3>& planes() const { return planes_; }

 private:
  [[nodiscard]] bool inside(int i, int j, int k) const;
  [[nodiscard]] int cell_count(int axis) const {
    return static_cast<int>(planes_[axis].size()) - 1;
  }

  Box box_;
  std::array<std::vector<double>, 3> planes_;
  std::vector<char> in_;  ///< per cell, x fastest
};

}  // namespace hfb
