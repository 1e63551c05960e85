// The regular grid the direction fields live on (paper 4.2.1): a cube around the mesh's
// bounding box, padded by a few cells, with cells about one mean edge length wide.
#pragma once

#include <array>
#include <cstddef>

#include "hfb/core/geometry.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct GridOptions {
  /// Grid spacing as a multiple of the mesh's mean edge length (the paper: 1). Range (0, 100].
  double spacing_scale = 1.0;
  /// Empty cells around the bounding cube, per side (2..20). 3 keeps the interpolation
  /// stencil (two nodes either way) of every node near the mesh inside the grid.
  int padding_cells = 3;
  /// Largest number of cells per axis allowed (8..2000); the fields take about 60 bytes per
  /// node, so 400 cells cost about 4 GB.
  int max_cells = 400;
  /// When the spacing would need more than max_cells cells per axis: true, the spacing is
  /// raised until the grid fits (a mesh far finer than its shape, as a dense scan, whose mean
  /// edge length says nothing of its features); false, the build fails and says what fits.
  bool coarsen_to_fit = true;
};

/// A cube of n x n x n cells of width h; node (i, j, k), 0 <= i, j, k <= n, sits at
/// origin + h (i, j, k). Coordinates measured in cells from the origin are "grid coordinates".
class Grid {
 public:
  Grid() = default;
  /// Checked: spacing > 0, cells >= 1.
  Grid(const Vec3& origin, double spacing, int cells);

  [[nodiscard]] const Vec3& origin() const { return origin_; }
  [[nodiscard]] double spacing() const { return spacing_; }
  [[nodiscard]] int cells() const { return cells_; }      ///< per axis
  [[nodiscard]] int nodes() const { return cells_ + 1; }  ///< per axis
  [[nodiscard]] std::size_t node_count() const;
  /// Nodes are stored x fastest, then y, then z.
  [[nodiscard]] std::size_t node_index(int i, int j, int k) const {
    const auto n = static_cast<std::size_t>(nodes());
    return (static_cast<std::size_t>(k) * n + static_cast<std::size_t>(j)) * n +
           static_cast<std::size_t>(i);
  }
  /// Model coordinate of grid coordinate `t` on `axis` (t need not be an integer). Every
  /// stage computes node and cell positions through this, so they agree to the last bit.
  [[nodiscard]] double coordinate(int axis, double t) const { return origin_[axis] + spacing_ * t; }
  [[nodiscard]] Vec3 node_position(int i, int j, int k) const;
  [[nodiscard]] Vec3 to_grid(const Vec3& model_point) const;
  [[nodiscard]] Vec3 to_model(const Vec3& grid_point) const;
  /// The cell holding the point, clamped to the grid.
  [[nodiscard]] std::array<int, 3> cell_of(const Vec3& model_point) const;
  /// Closed box of cell (i, j, k).
  [[nodiscard]] Box cell_box(int i, int j, int k) const;

 private:
  Vec3 origin_ = Vec3::Zero();
  double spacing_ = 1.0;
  int cells_ = 1;
};

/// The paper's grid for `mesh`: spacing = mean edge length x spacing_scale over the bounding
/// cube, centred on the bounding box, raised to fit max_cells when coarsen_to_fit. Throws
/// UsageError when the options are out of range or the grid would exceed max_cells.
Grid make_grid(const Mesh& mesh, const GridOptions& options);

}  // namespace hfb
