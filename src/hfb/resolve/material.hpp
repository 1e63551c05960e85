// Questions about the solid's material that overlap resolution asks: is there material on a
// given open rectangle (exact), and how much material lies in a box (an estimate).
#pragma once

#include <functional>
#include <memory>

#include "hfb/core/geometry.hpp"
#include "hfb/mesh/mesh.hpp"

namespace hfb {

/// Estimated volume of the solid, as a cumulative measure: `below(p)` is the material below
/// point p along every axis, in units of `unit_volume` model units cubed. A box's material is
/// the inclusion-exclusion of `below` over its corners, so the cells of an arrangement can
/// share their corners' values (measure.hpp).
struct MaterialVolume {
  std::function<double(const Vec3&)> below;
  double unit_volume = 1.0;  ///< model units cubed per unit of `below`

  /// Estimated material inside `box`, model units cubed; 0 for an empty box.
  double operator()(const Box& box) const {
    if (box.empty()) return 0.0;
    return corner_sum([&](int c) { return below(box.corner(c)); }) * unit_volume;
  }
};

class MaterialProbe {
 public:
  explicit MaterialProbe(const Mesh& solid);
  ~MaterialProbe();
  MaterialProbe(const MaterialProbe&) = delete;
  MaterialProbe& operator=(const MaterialProbe&) = delete;

  /// Exact up to degenerate touching: does the open rectangle {p[axis] = value, other axes
  /// strictly inside `rect`} meet the solid's interior? A surface triangle crossing or
  /// touching the rectangle counts (conservatively) as meeting it; triangles lying in its
  /// plane do not.
  [[nodiscard]] bool rectangle_meets_interior(int axis, double value, const Box& rect) const;

  /// Does the box's mid-plane across its thinnest side (the open rectangle of the box's other
  /// two sides, halfway along that one) meet the solid's interior, as
  /// rectangle_meets_interior? A box too thin for a volume estimate on a grid still holds
  /// material then.
  [[nodiscard]] bool mid_plane_meets_interior(const Box& box) const;

  /// Exact: is the point strictly inside the solid?
  [[nodiscard]] bool strictly_inside(const Vec3& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hfb
