// The region a block is cut from: its box minus the boxes processed before it, an orthogonal
// polyhedron described by the cells of the arrangement of the boxes' planes.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "hfb/core/geometry.hpp"

namespace hfb {

class Region {
 public:
  /// `box` minus the union of `removed` (boxes that do not overlap it may be included).
  Region(const Box& box, const std::vector<Box>& removed);
  /// The union of `cells` (boxes with disjoint interiors, at least one), on the grid of all
  /// their planes; nullopt when that grid would have more than `max_cells` cells.
  static std::optional<Region> union_of(const std::vector<Box>& cells, std::size_t max_cells);

  [[nodiscard]] const Box& box() const { return box_; }
  [[nodiscard]] bool empty() const;
  /// The region is the whole box (nothing removed from it).
  [[nodiscard]] bool is_box() const;
  /// Disjoint boxes whose union is the region (cells merged greedily, deterministic).
  [[nodiscard]] std::vector<Box> box_partition() const;
  /// The same for the cells of the region whose flag in `selected` (one per cell, x fastest,
  /// as cell_index) is set.
  [[nodiscard]] std::vector<Box> box_partition(const std::vector<char>& selected) const;
  /// Index of cell (i, j, k) in per-cell arrays: x fastest.
  [[nodiscard]] std::size_t cell_index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * cell_count(1) + j) * cell_count(0) + i;
  }
  [[nodiscard]] std::size_t cell_total() const { return in_.size(); }
  /// The planes of the cell grid per axis, sorted: the box's two faces and the faces of the
  /// removed boxes strictly inside it.
  [[nodiscard]] const std::array<std::vector<double>, 3>& planes() const { return planes_; }
  /// Cells along `axis`: cell i spans [planes()[axis][i], planes()[axis][i + 1]].
  [[nodiscard]] int cell_count(int axis) const {
    return static_cast<int>(planes_[axis].size()) - 1;
  }
  /// Whether cell (i, j, k) belongs to the region; false for indices outside the grid.
  [[nodiscard]] bool inside(int i, int j, int k) const;

 private:
  Region() = default;

  Box box_;
  std::array<std::vector<double>, 3> planes_;
  std::vector<char> in_;  ///< per cell, x fastest
};

}  // namespace hfb
