#include "hfb/field/grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

#include "hfb/core/error.hpp"

namespace hfb {

Grid::Grid(const Vec3& origin, double spacing, int cells)
    : origin_(origin), spacing_(spacing), cells_(cells) {
  assert(spacing > 0.0 && cells >= 1);
}

std::size_t Grid::node_count() const {
  const auto n = static_cast<std::size_t>(nodes());
  return n * n * n;
}

Vec3 Grid::node_position(int i, int j, int k) const {
  return {coordinate(0, i), coordinate(1, j), coordinate(2, k)};
}

Vec3 Grid::to_grid(const Vec3& model_point) const {
  return (model_point - origin_) / spacing_;
}

Vec3 Grid::to_model(const Vec3& grid_point) const {
  return {coordinate(0, grid_point.x()), coordinate(1, grid_point.y()),
          coordinate(2, grid_point.z())};
}

std::array<int, 3> Grid::cell_of(const Vec3& model_point) const {
  const Vec3 g = to_grid(model_point);
  std::array<int, 3> cell{};
  for (int axis = 0; axis < 3; ++axis) {
    cell[axis] = static_cast<int>(std::clamp(std::floor(g[axis]), 0.0, cells_ - 1.0));
  }
  return cell;
}

Box Grid::cell_box(int i, int j, int k) const {
  return {node_position(i, j, k), node_position(i + 1, j + 1, k + 1)};
}

Grid make_grid(const Mesh& mesh, const GridOptions& options) {
  if (!(options.spacing_scale > 0.0 && options.spacing_scale <= 100.0)) {
    throw UsageError("grid spacing scale must be in (0, 100], got " +
                     std::to_string(options.spacing_scale));
  }
  if (options.padding_cells < 2 || options.padding_cells > 20) {
    throw UsageError("grid padding must be 2..20 cells, got " +
                     std::to_string(options.padding_cells));
  }
  if (options.max_cells < 8 || options.max_cells > 2000) {
    throw UsageError("grid cell limit must be 8..2000 per axis, got " +
                     std::to_string(options.max_cells));
  }
  const Box bounds = bounding_box(mesh);
  const double side = bounds.extent().maxCoeff();
  const int inner_limit = options.max_cells - 2 * options.padding_cells;
  double spacing = mean_edge_length(mesh) * options.spacing_scale;
  if (bounds.empty() || !(spacing > 0.0)) {
    throw InputError("cannot build a grid over an empty mesh or one whose edges all have length 0");
  }
  double inner = std::max(1.0, std::ceil(side / spacing));
  if (inner > inner_limit && options.coarsen_to_fit) {
    // The smallest spacing that fits, rounded up until ceil(side / spacing) does.
    spacing = side / inner_limit;
    while (std::ceil(side / spacing) > inner_limit)
      spacing = std::nextafter(spacing, std::numeric_limits<double>::infinity());
    inner = std::ceil(side / spacing);
  }
  const double cells = inner + 2.0 * options.padding_cells;
  if (cells > options.max_cells) {
    std::ostringstream message;
    message << "the field grid would need " << cells << " cells per axis (bounding cube " << side
            << " / spacing " << spacing << "), more than the limit of " << options.max_cells
            << "; use a grid spacing of at least " << options.spacing_scale * inner / inner_limit
            << " mean edge lengths (--grid-spacing), or leave it at its default, which coarsens "
               "the grid to fit";
    throw UsageError(message.str());
  }
  const Vec3 origin = bounds.center() - Vec3::Constant(0.5 * cells * spacing);
  return {origin, spacing, static_cast<int>(cells)};
}

}  // namespace hfb
