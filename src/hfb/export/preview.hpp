// OUTDIR/preview.png (docs/report.md): an exploded view of the blocks, coloured by milling
// direction, drawn by a small software rasteriser (z-buffer, flat shading, outlines), so it
// needs no GPU or browser and is the same on every machine.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "hfb/blocks/blocks.hpp"

namespace hfb {

struct PreviewOptions {
  int width = 1200;           ///< pixels, [64, 8192]
  int height = 900;           ///< pixels, [64, 8192]
  double explode = 0.35;      ///< each block moves out by this fraction of its distance from the
                              ///< model's centre, [0, 5]
  int supersampling = 3;      ///< samples per pixel along each axis (antialiasing), [1, 4]
  double azimuth_deg = -60;   ///< view direction about +z (the report page's start view), degrees
  double elevation_deg = 30;  ///< view height above the xy plane, degrees, (-90, 90)
  /// Picture rows drawn together, in parallel with the other bands; the picture does not
  /// depend on it, the memory does (about 40 bytes per sample of a band). Pixels, [1, 8192].
  int band_height = 32;
};

/// An 8-bit RGB picture, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3
};

/// The blocks (milling frame) seen from above the milling frame's -y, +x side, with a legend of
/// the directions used. UsageError for options out of range.
Image render_preview(const std::vector<Block>& blocks, const PreviewOptions& options = {});

/// Writes `image` as PNG; IoError when it cannot.
void write_png(const Image& image, const std::filesystem::path& path);

}  // namespace hfb
