#include "hfb/shapes/lattice_surface.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace hfb::shapes::detail {
namespace {

constexpr int lattice_bits = 21;  // per axis, so that a point packs into 64 bits

std::uint64_t pack(const LatticePoint& p) {
  return (static_cast<std::uint64_t>(p[0]) << (2 * lattice_bits)) |
         (static_cast<std::uint64_t>(p[1]) << lattice_bits) | static_cast<std::uint64_t>(p[2]);
}

}  // namespace

LatticePoint on_plane(int axis, int plane, int u, int v) {
  LatticePoint p{};
  p[axis] = plane;
  p[(axis + 1) % 3] = u;
  p[(axis + 2) % 3] = v;
  return p;
}

RefinedAxis refine_axis(const std::vector<double>& coarse, const std::vector<int>& steps) {
  assert(coarse.size() >= 2 && steps.size() + 1 == coarse.size());
  RefinedAxis axis;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double length = coarse[i + 1] - coarse[i];
    assert(length > 0.0 && steps[i] >= 1);
    axis.start.push_back(static_cast<int>(axis.fine.size()));
    for (int t = 0; t < steps[i]; ++t) axis.fine.push_back(coarse[i] + length * t / steps[i]);
  }
  axis.start.push_back(static_cast<int>(axis.fine.size()));
  axis.fine.push_back(coarse.back());
  return axis;
}

RefinedAxis refine_axis(const std::vector<double>& coarse, double cell_size) {
  assert(cell_size > 0.0);
  std::vector<int> steps;
  for (std::size_t i = 0; i + 1 < coarse.size(); ++i) {
    const double length = coarse[i + 1] - coarse[i];
    steps.push_back(std::max(1, static_cast<int>(std::lround(length / cell_size))));
  }
  return refine_axis(coarse, steps);
}

LatticeSurface::LatticeSurface(std::array<std::vector<double>, 3> coordinates)
    : coordinates_(std::move(coordinates)) {
  assert(std::all_of(coordinates_.begin(), coordinates_.end(), [](const auto& axis) {
    return axis.size() < (std::size_t{1} << lattice_bits);
  }));
}

int LatticeSurface::vertex(const LatticePoint& p) {
  const auto [it, inserted] = index_.try_emplace(pack(p), static_cast<int>(mesh_.vertices.size()));
  if (inserted) mesh_.vertices.push_back(position(p));
  return it->second;
}

int LatticeSurface::add_free_vertex(const Vec3& position) {
  mesh_.vertices.push_back(position);
  return static_cast<int>(mesh_.vertices.size()) - 1;
}

void LatticeSurface::add_rectangle(int axis, int sign, int plane, std::array<int, 2> u_range,
                                   std::array<int, 2> v_range,
                                   const std::function<bool(int u, int v)>& skip) {
  for (int v = v_range[0]; v < v_range[1]; ++v) {
    for (int u = u_range[0]; u < u_range[1]; ++u) {
      if (skip && skip(u, v)) continue;
      const int c00 = vertex(on_plane(axis, plane, u, v));
      const int c10 = vertex(on_plane(axis, plane, u + 1, v));
      const int c11 = vertex(on_plane(axis, plane, u + 1, v + 1));
      const int c01 = vertex(on_plane(axis, plane, u, v + 1));
      // (u, v, axis) is right-handed, so u-then-v order is counter-clockwise seen from +axis.
      if (sign > 0) {
        add_triangle(c00, c10, c11);
        add_triangle(c00, c11, c01);
      } else {
        add_triangle(c00, c11, c10);
        add_triangle(c00, c01, c11);
      }
    }
  }
}

bool CellLayout::is_filled(std::array<int, 3> cell) const {
  for (int a = 0; a < 3; ++a) {
    if (cell[a] < 0 || cell[a] >= cells(a)) return false;
  }
  return filled[(cell[2] * cells(1) + cell[1]) * cells(0) + cell[0]] != 0;
}

Mesh cell_union_surface(const CellLayout& layout, double cell_size) {
  assert(static_cast<int>(layout.filled.size()) ==
         layout.cells(0) * layout.cells(1) * layout.cells(2));
  std::array<RefinedAxis, 3> axes;
  for (int a = 0; a < 3; ++a) axes[a] = refine_axis(layout.coordinates[a], cell_size);
  LatticeSurface surface({axes[0].fine, axes[1].fine, axes[2].fine});

  std::array<int, 3> cell{};
  for (cell[2] = 0; cell[2] < layout.cells(2); ++cell[2]) {
    for (cell[1] = 0; cell[1] < layout.cells(1); ++cell[1]) {
      for (cell[0] = 0; cell[0] < layout.cells(0); ++cell[0]) {
        if (!layout.is_filled(cell)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int sign : {-1, 1}) {
            std::array<int, 3> neighbour = cell;
            neighbour[axis] += sign;
            if (layout.is_filled(neighbour)) continue;
            const int u = (axis + 1) % 3;
            const int v = (axis + 2) % 3;
            surface.add_rectangle(axis, sign, axes[axis].start[cell[axis] + (sign > 0 ? 1 : 0)],
                                  {axes[u].start[cell[u]], axes[u].start[cell[u] + 1]},
                                  {axes[v].start[cell[v]], axes[v].start[cell[v] + 1]});
          }
        }
      }
    }
  }
  return surface.take();
}

}  // namespace hfb::shapes::detail
