// A block's height map for CAM software: a top view of the block in its fabrication pose
// (milling direction +Z, base on z = 0, millimetres), one height per pixel, written as a 16-bit
// grayscale PNG with a JSON sidecar that says how to read it (docs/fabrication.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct HeightMap {
  int width = 0;                       ///< pixels along the pose's X
  int height = 0;                      ///< pixels along the pose's Y
  double millimetres_per_pixel = 1.0;  ///< > 0
  double top_mm = 0.0;                 ///< the height that maps to white (the stock's Z)
  /// Row-major, row 0 at the largest y (an image seen from above, +X right, +Y up): the
  /// highest point of the block on the vertical line through the pixel's centre, mm above the
  /// base; 0 where that line misses the block.
  std::vector<double> heights_mm;

  [[nodiscard]] double at(int column, int row) const { return heights_mm[row * width + column]; }
};

/// Samples `laid` (a block in its fabrication pose, mm, x, y, z >= 0) at `pixels_per_mm`
/// (> 0) over the stock's footprint [0, stock X] x [0, stock Y]: the top of the block on the
/// vertical line through each pixel centre, found exactly by intersecting that line with every
/// upward-facing triangle. Throws UsageError when the image would exceed 40 million pixels.
HeightMap height_map(const Mesh& laid, const Vec3& stock_mm, double pixels_per_mm);

/// Writes `map` as a 16-bit grayscale PNG: value = round(65535 * height / top_mm).
void write_height_png(const HeightMap& map, const std::filesystem::path& path);

/// The sidecar that explains the PNG named `image`: scale, height range, origin and what the
/// values mean.
nlohmann::json height_map_sidecar(const HeightMap& map, const std::string& image);

}  // namespace hfb
