// Scanline help for the software rasterisers (the preview and the height maps): which part of
// a row a triangle can cover, so that only those pixels are tested.
#pragma once

#include <utility>

#include "hfb/core/geometry.hpp"

namespace hfb {

/// The interval of x where the line at height `y` crosses the triangle abc (its x and y
/// coordinates; z is ignored), `y` first clamped to the triangle's y range, so never empty.
/// In floating point: callers widen it by a pixel on each side and test each pixel exactly.
std::pair<double, double> row_interval(const Vec3& a, const Vec3& b, const Vec3& c, double y);

}  // namespace hfb
