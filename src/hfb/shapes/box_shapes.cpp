// Shapes made of axis-aligned boxes: each is a CellLayout whose boundary is meshed on one
// shared lattice, so that coplanar and adjacent faces conform.
#include <algorithm>
#include <functional>

#include "hfb/shapes/lattice_surface.hpp"
#include "hfb/shapes/option_checks.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb::shapes {
namespace {

using detail::CellLayout;
using detail::require;
using detail::require_in;
using detail::require_positive;

CellLayout make_layout(std::array<std::vector<double>, 3> coordinates,
                       const std::function<bool(int x, int y, int z)>& filled) {
  CellLayout layout{std::move(coordinates), {}};
  for (int z = 0; z < layout.cells(2); ++z) {
    for (int y = 0; y < layout.cells(1); ++y) {
      for (int x = 0; x < layout.cells(0); ++x) layout.filled.push_back(filled(x, y, z) ? 1 : 0);
    }
  }
  return layout;
}

// Meshes the layout with cells of (longest extent) / resolution.
Mesh mesh_layout(const CellLayout& layout, int resolution) {
  double longest = 0.0;
  for (const auto& axis : layout.coordinates)
    longest = std::max(longest, axis.back() - axis.front());
  return detail::cell_union_surface(layout, longest / resolution);
}

}  // namespace

Mesh box(const BoxOptions& o) {
  require_positive("box", "size_x", o.size_x);
  require_positive("box", "size_y", o.size_y);
  require_positive("box", "size_z", o.size_z);
  require_in("box", "resolution", o.resolution, 1, 1000);
  const CellLayout layout = make_layout({{{0.0, o.size_x}, {0.0, o.size_y}, {0.0, o.size_z}}},
                                        [](int, int, int) { return true; });
  return mesh_layout(layout, o.resolution);
}

Mesh l_shape(const LShapeOptions& o) {
  require_positive("l-shape", "width", o.width);
  require_positive("l-shape", "height", o.height);
  require_positive("l-shape", "depth", o.depth);
  require(o.thickness > 0.0 && o.thickness < std::min(o.width, o.height), "l-shape", "thickness",
          o.thickness, "in (0, min(width, height)) model units");
  require_in("l-shape", "resolution", o.resolution, 1, 1000);
  // Cells (x, z): the foot is row z = 0, the upright column x = 0.
  const CellLayout layout =
      make_layout({{{0.0, o.thickness, o.width}, {0.0, o.depth}, {0.0, o.thickness, o.height}}},
                  [](int x, int, int z) { return x == 0 || z == 0; });
  return mesh_layout(layout, o.resolution);
}

Mesh hollow_box(const HollowBoxOptions& o) {
  require_positive("hollow-box", "size", o.size);
  require(o.wall > 0.0 && o.wall < 0.5 * o.size, "hollow-box", "wall", o.wall,
          "in (0, size / 2) model units");
  require_in("hollow-box", "resolution", o.resolution, 1, 1000);
  const std::vector<double> axis = {0.0, o.wall, o.size - o.wall, o.size};
  // The middle cell of the 3 x 3 x 3 layout is the cavity.
  const CellLayout layout = make_layout(
      {{axis, axis, axis}}, [](int x, int y, int z) { return x != 1 || y != 1 || z != 1; });
  return mesh_layout(layout, o.resolution);
}

Mesh stairs(const StairsOptions& o) {
  require_in("stairs", "steps", o.steps, 1, 1000);
  require_positive("stairs", "tread", o.tread);
  require_positive("stairs", "rise", o.rise);
  require_positive("stairs", "depth", o.depth);
  require_in("stairs", "resolution", o.resolution, 1, 1000);
  std::vector<double> x;
  std::vector<double> z;
  for (int i = 0; i <= o.steps; ++i) {
    x.push_back(i * o.tread);
    z.push_back(i * o.rise);
  }
  // Column x holds steps 0..x stacked: cell (x, z) is filled below the step's top.
  const CellLayout layout =
      make_layout({{x, {0.0, o.depth}, z}}, [](int cx, int, int cz) { return cz <= cx; });
  return mesh_layout(layout, o.resolution);
}

Mesh mushroom(const MushroomOptions& o) {
  require_positive("mushroom", "cap_width", o.cap_width);
  require(o.stem_width > 0.0 && o.stem_width < o.cap_width, "mushroom", "stem_width", o.stem_width,
          "in (0, cap_width) model units");
  require_positive("mushroom", "stem_height", o.stem_height);
  require_positive("mushroom", "cap_height", o.cap_height);
  require(o.dome_height >= 0.0 && o.dome_height <= 1e6, "mushroom", "dome_height", o.dome_height,
          "in [0, 1e6] model units");
  require_in("mushroom", "resolution", o.resolution, 1, 1000);
  const std::vector<double> across = {-0.5 * o.cap_width, -0.5 * o.stem_width, 0.5 * o.stem_width,
                                      0.5 * o.cap_width};
  const double top = o.stem_height + o.cap_height;
  // Layer z = 0 is the stem (the middle cell only), layer z = 1 the cap.
  const CellLayout layout =
      make_layout({{across, across, {0.0, o.stem_height, top}}},
                  [](int x, int y, int z) { return z == 1 || (x == 1 && y == 1); });
  Mesh mesh = mesh_layout(layout, o.resolution);
  // The dome lifts the cap's top grid as a height field over it, keeping its rim (and so the
  // cap's sides) in place. Comparing exactly is right: lattice coordinates are copies of the
  // coarse ones.
  for (Vec3& v : mesh.vertices) {
    if (v.z() != top) continue;
    const double u = 2.0 * v.x() / o.cap_width;
    const double w = 2.0 * v.y() / o.cap_width;
    v.z() += o.dome_height * (1.0 - u * u) * (1.0 - w * w);
  }
  return mesh;
}

Mesh holed_slab(const HoledSlabOptions& o) {
  require_in("holed-slab", "holes", o.holes, 1, 100);
  require_positive("holed-slab", "hole_size", o.hole_size);
  require(o.width > o.holes * o.hole_size && o.width <= 1e6, "holed-slab", "width", o.width,
          "greater than holes * hole_size and at most 1e6 model units");
  require(o.depth > o.hole_size && o.depth <= 1e6, "holed-slab", "depth", o.depth,
          "greater than hole_size and at most 1e6 model units");
  require_positive("holed-slab", "thickness", o.thickness);
  require_in("holed-slab", "resolution", o.resolution, 1, 1000);
  // Along x: gap, hole, gap, hole, ..., gap, with equal gaps.
  const double gap = (o.width - o.holes * o.hole_size) / (o.holes + 1);
  std::vector<double> x = {0.0};
  for (int i = 0; i < o.holes; ++i) {
    x.push_back((i + 1) * gap + i * o.hole_size);
    x.push_back((i + 1) * (gap + o.hole_size));
  }
  x.push_back(o.width);
  const std::vector<double> y = {0.0, 0.5 * (o.depth - o.hole_size), 0.5 * (o.depth + o.hole_size),
                                 o.depth};
  const CellLayout layout = make_layout({{x, y, {0.0, o.thickness}}},
                                        [](int cx, int cy, int) { return cx % 2 == 0 || cy != 1; });
  return mesh_layout(layout, o.resolution);
}

}  // namespace hfb::shapes
