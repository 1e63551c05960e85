// The spiky cube: a cube whose face grids leave out the square bases of pyramids, each
// pyramid side a triangular grid that shares its base vertices with the face grid and its
// slanted edges with the neighbouring sides.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "hfb/shapes/lattice_surface.hpp"
#include "hfb/shapes/option_checks.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb::shapes {
namespace {

using detail::LatticePoint;
using detail::LatticeSurface;

// One spike: its base corners counter-clockwise seen from outside, m lattice steps apart,
// and its apex.
struct Spike {
  std::array<LatticePoint, 4> corners;
  int steps = 0;
  Vec3 apex;
};

// Vertices of a corner-to-apex edge: the corner, m - 1 points between, the apex.
std::vector<int> slanted_edge(LatticeSurface& surface, const LatticePoint& corner, int apex,
                              const Vec3& apex_position, int steps) {
  std::vector<int> edge = {surface.vertex(corner)};
  const Vec3 start = surface.position(corner);
  for (int j = 1; j < steps; ++j) {
    edge.push_back(surface.add_free_vertex(start + (apex_position - start) * j / steps));
  }
  edge.push_back(apex);
  return edge;
}

// Side (b0, b1, apex) as the triangular grid P(i, j) = b0 + i/m (b1 - b0) + j/m (apex - b0),
// i + j <= m, reusing the base row from the lattice and the slanted edges given.
void add_side(LatticeSurface& surface, const LatticePoint& b0, const LatticePoint& b1, int m,
              const std::vector<int>& left, const std::vector<int>& right, const Vec3& apex) {
  std::vector<std::vector<int>> grid(m + 1);
  const Vec3 p0 = surface.position(b0);
  const Vec3 p1 = surface.position(b1);
  for (int j = 0; j <= m; ++j) {
    grid[j].resize(m + 1 - j);
    for (int i = 0; i + j <= m; ++i) {
      if (j == 0) {
        LatticePoint p{};
        for (int a = 0; a < 3; ++a) p[a] = b0[a] + (b1[a] - b0[a]) / m * i;
        grid[j][i] = surface.vertex(p);
      } else if (i == 0) {
        grid[j][i] = left[j];
      } else if (i + j == m) {
        grid[j][i] = right[j];
      } else {
        grid[j][i] = surface.add_free_vertex(p0 + (p1 - p0) * i / m + (apex - p0) * j / m);
      }
    }
  }
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i + j < m; ++i) {
      surface.add_triangle(grid[j][i], grid[j][i + 1], grid[j + 1][i]);
      if (i + j + 1 < m) surface.add_triangle(grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]);
    }
  }
}

void add_spike(LatticeSurface& surface, const Spike& spike) {
  const int apex = surface.add_free_vertex(spike.apex);
  std::array<std::vector<int>, 4> edges;
  for (int k = 0; k < 4; ++k) {
    edges[k] = slanted_edge(surface, spike.corners[k], apex, spike.apex, spike.steps);
  }
  for (int k = 0; k < 4; ++k) {
    const int next = (k + 1) % 4;
    add_side(surface, spike.corners[k], spike.corners[next], spike.steps, edges[k], edges[next],
             spike.apex);
  }
}

// One cube side refined: per tile a margin, the spike base and a margin, the bases all with
// the same number of steps so that every pyramid side has the same base subdivision.
detail::RefinedAxis cube_axis(const SpikyCubeOptions& o) {
  const double tile = o.size / o.spikes;
  const double margin = 0.5 * (1.0 - o.spike_base) * tile;
  const double cell = o.size / o.resolution;
  const int margin_steps = std::max(1, static_cast<int>(std::lround(margin / cell)));
  const int base_steps = std::max(1, static_cast<int>(std::lround(o.spike_base * tile / cell)));
  std::vector<double> coarse;
  std::vector<int> steps;
  for (int k = 0; k < o.spikes; ++k) {
    const double start = -0.5 * o.size + k * tile;
    coarse.insert(coarse.end(), {start, start + margin, start + margin + o.spike_base * tile});
    steps.insert(steps.end(), {margin_steps, base_steps, margin_steps});
  }
  coarse.push_back(0.5 * o.size);
  return detail::refine_axis(coarse, steps);
}

}  // namespace

Mesh spiky_cube(const SpikyCubeOptions& o) {
  detail::require_positive("spiky-cube", "size", o.size);
  detail::require_in("spiky-cube", "spikes", o.spikes, 1, 50);
  detail::require_positive("spiky-cube", "spike_height", o.spike_height);
  detail::require(o.spike_base > 0.0 && o.spike_base < 1.0, "spiky-cube", "spike_base",
                  o.spike_base, "in (0, 1) (a fraction of the tile side)");
  detail::require_in("spiky-cube", "resolution", o.resolution, 1, 1000);

  const detail::RefinedAxis axis = cube_axis(o);
  const int last = static_cast<int>(axis.fine.size()) - 1;
  std::vector<char> in_base(last, 0);  // per fine interval: inside some spike base
  for (int k = 0; k < o.spikes; ++k) {
    for (int i = axis.start[3 * k + 1]; i < axis.start[3 * k + 2]; ++i) in_base[i] = 1;
  }
  LatticeSurface surface({axis.fine, axis.fine, axis.fine});

  for (int normal = 0; normal < 3; ++normal) {
    for (int sign : {-1, 1}) {
      const int plane = sign > 0 ? last : 0;
      surface.add_rectangle(normal, sign, plane, {0, last}, {0, last},
                            [&](int u, int v) { return in_base[u] && in_base[v]; });
      for (int ku = 0; ku < o.spikes; ++ku) {
        for (int kv = 0; kv < o.spikes; ++kv) {
          const int u0 = axis.start[3 * ku + 1];
          const int u1 = axis.start[3 * ku + 2];
          const int v0 = axis.start[3 * kv + 1];
          const int v1 = axis.start[3 * kv + 2];
          Spike spike;
          spike.steps = u1 - u0;
          spike.corners = {
              detail::on_plane(normal, plane, u0, v0), detail::on_plane(normal, plane, u1, v0),
              detail::on_plane(normal, plane, u1, v1), detail::on_plane(normal, plane, u0, v1)};
          if (sign < 0)
            std::swap(spike.corners[1], spike.corners[3]);  // counter-clockwise from -axis
          spike.apex =
              0.5 * (surface.position(spike.corners[0]) + surface.position(spike.corners[2]));
          spike.apex[normal] += sign * o.spike_height;
          add_spike(surface, spike);
        }
      }
    }
  }
  return surface.take();
}

}  // namespace hfb::shapes
