// Internal to the shapes stage: conforming surfaces on a rectilinear lattice. Vertices are
// identified by their integer lattice position, so faces built independently share vertices
// exactly (no T-junctions, no duplicate points), and a union of boxes whose corners lie on
// the lattice gets a watertight boundary.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "hfb/mesh/mesh.hpp"

namespace hfb::shapes::detail {

using LatticePoint = std::array<int, 3>;

/// Coordinates of a refined axis: each interval [coarse[i], coarse[i + 1]] is split into
/// steps[i] equal steps; `start[i]` is the fine index of coarse[i].
struct RefinedAxis {
  std::vector<double> fine;
  std::vector<int> start;
};
RefinedAxis refine_axis(const std::vector<double>& coarse, const std::vector<int>& steps);
/// The same with steps of about `cell_size` (at least one per interval).
RefinedAxis refine_axis(const std::vector<double>& coarse, double cell_size);

/// The lattice point at (u, v) in the plane `plane` normal to `axis`, u and v being the next
/// two axes in cyclic order (so that (u, v, axis) is right-handed).
LatticePoint on_plane(int axis, int plane, int u, int v);

class LatticeSurface {
 public:
  explicit LatticeSurface(std::array<std::vector<double>, 3> coordinates);

  /// Index of the vertex at lattice point p, created on first use.
  int vertex(const LatticePoint& p);
  /// A vertex off the lattice (spike interiors and apexes).
  int add_free_vertex(const Vec3& position);
  void add_triangle(int a, int b, int c) { mesh_.faces.push_back({a, b, c}); }

  /// Adds the lattice quads of the rectangle [u_begin, u_end) x [v_begin, v_end) in the plane
  /// `plane` normal to `axis`, facing `sign` (+1 or -1), in on_plane's (u, v). Quads whose (u, v)
  /// lattice corner satisfies `skip` are left out.
  void add_rectangle(int axis, int sign, int plane, std::array<int, 2> u_range,
                     std::array<int, 2> v_range,
                     const std::function<bool(int u, int v)>& skip = nullptr);

  [[nodiscard]] Vec3 position(const LatticePoint& p) const {
    return {coordinates_[0][p[0]], coordinates_[1][p[1]], coordinates_[2][p[2]]};
  }
  Mesh take() { return std::move(mesh_); }

 private:
  std::array<std::vector<double>, 3> coordinates_;
  std::unordered_map<std::uint64_t, int> index_;
  Mesh mesh_;
};

/// A union of cells of a rectilinear grid: cell (i, j, k) spans
/// [x[i], x[i+1]] x [y[j], y[j+1]] x [z[k], z[k+1]]. The filled cells must meet only in
/// whole faces (no two filled cells may share just an edge or a corner), so that the
/// boundary is a 2-manifold.
struct CellLayout {
  std::array<std::vector<double>, 3> coordinates;  ///< strictly increasing, per axis
  std::vector<char> filled;                        ///< x fastest, then y, then z

  [[nodiscard]] int cells(int axis) const { return static_cast<int>(coordinates[axis].size()) - 1; }
  [[nodiscard]] bool is_filled(std::array<int, 3> cell) const;
};

/// The boundary of the filled cells, every face a grid of triangulated quads of about
/// `cell_size` (model units), outward oriented.
Mesh cell_union_surface(const CellLayout& layout, double cell_size);

}  // namespace hfb::shapes::detail
