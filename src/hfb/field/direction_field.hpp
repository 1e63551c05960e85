// One scalar field per milling direction (paper 4.2.1, Fig. 5, Appendix A). Node values are
// the paper's: "infinite" next to triangles facing against the direction, -1 where the cells
// hold only triangles the direction may mill, 0 elsewhere. Between the nodes the field is the
// tricubic interpolant of Lekien and Marsden with central-difference derivatives, which is
// the tensor product of 1D Catmull-Rom cubics. The energy of a box is the integral of the
// field over it, in closed form with its gradient, in O(1) from a 3D prefix sum.
//
// "Infinite" is a large finite value (`forbidden_value`, in units of the -1 reward), as in
// the reference: a true infinity cannot be interpolated (Catmull-Rom weights are negative
// outside the central cell, so neighbouring cells would hold inf - inf) and would give no
// gradient to push a box out of a forbidden region. The field only steers the growth: a box's
// validity is decided by the exact obstacle test afterwards, never by its energy.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hfb/field/grid.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// What a node stands for in one direction's field.
enum class NodeLabel : std::int8_t {
  allowed = -1,   ///< a vertex of a cell holding only triangles the direction may mill
  empty = 0,      ///< no triangle in any incident cell
  forbidden = 1,  ///< "infinite": next to a triangle facing against the direction, or deep
};

class DirectionField {
 public:
  /// Derivatives with respect to (lo.x, lo.y, lo.z, hi.x, hi.y, hi.z).
  using Gradient = Eigen::Matrix<double, 6, 1>;

  DirectionField() = default;
  /// `labels` in Grid::node_index order. Forbidden nodes take `forbidden_value` (1..10^6, an
  /// integer so that the prefix sums, and the node sums every energy is made of, are exact).
  DirectionField(const Grid& grid, const std::vector<NodeLabel>& labels, int forbidden_value);

  [[nodiscard]] const Grid& grid() const { return grid_; }
  [[nodiscard]] int forbidden_value() const { return forbidden_value_; }
  /// Value of node (i, j, k): -1, 0 or forbidden_value; 0 outside the grid.
  [[nodiscard]] double node_value(int i, int j, int k) const;
  /// The interpolant at a point given in grid coordinates.
  [[nodiscard]] double value_at(const Vec3& grid_point) const;
  /// E(box) = integral of the interpolant over [lo, hi] (grid coordinates; lo <= hi), in
  /// node-value x cell volumes. Boxes may reach outside the grid, where the field is 0.
  [[nodiscard]] double energy(const Vec3& lo, const Vec3& hi) const;
  /// The same, with the derivatives of E with respect to the six box coordinates (grid units).
  double energy(const Vec3& lo, const Vec3& hi, Gradient& gradient) const;

 private:
  struct Axis;
  // P(l) = sum of node values over indices <= l per axis, with l clamped to [-1, nodes - 1].
  [[nodiscard]] std::int64_t prefix(int i, int j, int k) const;
  [[nodiscard]] double integrate(const Vec3& lo, const Vec3& hi, Gradient* gradient) const;

  Grid grid_;
  int forbidden_value_ = 0;
  int side_ = 0;  ///< prefix entries per axis: nodes + 1 (a leading zero layer)
  std::vector<std::int64_t> prefix_;
};

/// The six fields of `mesh` on `grid` (indexed by Direction). A triangle belongs to every cell
/// its closed set meets (exact test). It is forbidden for d when faces_against(d,
/// overhang_degrees) holds, else allowed. A node is allowed when an incident cell holds only
/// allowed triangles (the paper's tie rule: the lowest value wins), else forbidden when an
/// incident cell holds a forbidden triangle, else empty. `deep_nodes` (empty, or one flag per
/// node) are forbidden in every field, whatever their cells hold.
std::array<DirectionField, 6> build_direction_fields(const Mesh& mesh, const Grid& grid,
                                                     double overhang_degrees, int forbidden_value,
                                                     const std::vector<char>& deep_nodes);

}  // namespace hfb
