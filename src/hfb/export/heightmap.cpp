#include "hfb/export/heightmap.hpp"

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>
#include <png.h>

#include "hfb/core/error.hpp"
#include "hfb/core/raster.hpp"

namespace hfb {
namespace {

constexpr double max_pixels = 40e6;

// Barycentric weights below -slack still count as inside, so that a pixel centre on an edge
// shared by two triangles is never lost to rounding (fraction of the triangle's size).
constexpr double edge_slack = 1e-12;

// Raises the heights under one upward-facing triangle to the triangle's height at each pixel
// centre inside its projection.
void raise_under(const Vec3& a, const Vec3& b, const Vec3& c, HeightMap& map) {
  const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  if (area <= 0.0) return;  // facing down or vertical: never the top of a vertical line
  const double h = map.millimetres_per_pixel;
  const auto column_of = [&](double x) { return x / h - 0.5; };
  const auto row_of = [&](double y) { return map.height - 0.5 - y / h; };
  const int c0 =
      std::max(0, static_cast<int>(std::floor(column_of(std::min({a.x(), b.x(), c.x()})))));
  const int c1 = std::min(map.width - 1,
                          static_cast<int>(std::ceil(column_of(std::max({a.x(), b.x(), c.x()})))));
  const int r0 = std::max(0, static_cast<int>(std::floor(row_of(std::max({a.y(), b.y(), c.y()})))));
  const int r1 = std::min(map.height - 1,
                          static_cast<int>(std::ceil(row_of(std::min({a.y(), b.y(), c.y()})))));
  for (int row = r0; row <= r1; ++row) {
    const double y = (map.height - row - 0.5) * h;
    // Only the columns the triangle can cover on this row, a column more on each side.
    const auto [first, last] = row_interval(a, b, c, y);
    const int from = std::max(c0, static_cast<int>(std::floor(column_of(first))) - 1);
    const int to = std::min(c1, static_cast<int>(std::ceil(column_of(last))) + 1);
    for (int column = from; column <= to; ++column) {
      const double x = (column + 0.5) * h;
      const double wa = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / area;
      const double wb = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / area;
      const double wc = 1.0 - wa - wb;
      if (wa < -edge_slack || wb < -edge_slack || wc < -edge_slack) continue;
      double& top = map.heights_mm[row * map.width + column];
      top = std::max(top, wa * a.z() + wb * b.z() + wc * c.z());
    }
  }
}

struct PngWriter {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::FILE* file = nullptr;
  ~PngWriter() {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    if (file) std::fclose(file);
  }
};

}  // namespace

HeightMap height_map(const Mesh& laid, const Vec3& stock_mm, double pixels_per_mm) {
  if (!(pixels_per_mm > 0.0)) throw UsageError("the height-map resolution must be > 0 pixels/mm");
  const double width = std::max(1.0, std::ceil(stock_mm.x() * pixels_per_mm));
  const double height = std::max(1.0, std::ceil(stock_mm.y() * pixels_per_mm));
  if (width * height > max_pixels) {
    char message[256];
    std::snprintf(message, sizeof message,
                  "a height map of %.0f x %.0f pixels (%.1f x %.1f mm at %g pixels/mm) exceeds "
                  "40 million pixels: give a smaller --heightmap-resolution",
                  width, height, stock_mm.x(), stock_mm.y(), pixels_per_mm);
    throw UsageError(message);
  }
  HeightMap map;
  map.width = static_cast<int>(width);
  map.height = static_cast<int>(height);
  map.millimetres_per_pixel = 1.0 / pixels_per_mm;
  map.top_mm = stock_mm.z();
  map.heights_mm.assign(static_cast<std::size_t>(map.width) * map.height, 0.0);
  for (const Triangle& f : laid.faces) {
    raise_under(laid.vertices[f[0]], laid.vertices[f[1]], laid.vertices[f[2]], map);
  }
  return map;
}

void write_height_png(const HeightMap& map, const std::filesystem::path& path) {
  PngWriter writer;
  const auto fail = [&] { return IoError("cannot write the height map '" + path.string() + "'"); };
  writer.file = std::fopen(path.c_str(), "wb");
  if (!writer.file) throw fail();
  writer.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!writer.png) throw fail();
  writer.info = png_create_info_struct(writer.png);
  if (!writer.info) throw fail();
  // PNG samples are big-endian: the high byte first.
  std::vector<png_byte> row(2 * static_cast<std::size_t>(map.width));
  if (setjmp(png_jmpbuf(writer.png))) throw fail();
  png_init_io(writer.png, writer.file);
  png_set_IHDR(writer.png, writer.info, map.width, map.height, 16, PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  const auto per_metre = static_cast<png_uint_32>(std::lround(1000.0 / map.millimetres_per_pixel));
  png_set_pHYs(writer.png, writer.info, per_metre, per_metre, PNG_RESOLUTION_METER);
  // zlib level 2, not its default 6: cube-spike's export 0.43 -> 0.32 s, its height maps 15 %
  // larger (1.88 -> 2.16 MB). Each row as its difference from the row above ("up"), not
  // libpng's choice per row: its largest map 0.037 -> 0.024 s and 608 -> 572 KB.
  png_set_compression_level(writer.png, 2);
  png_set_filter(writer.png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_write_info(writer.png, writer.info);
  const double scale = map.top_mm > 0.0 ? 65535.0 / map.top_mm : 0.0;
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const auto value =
          static_cast<unsigned>(std::lround(std::clamp(map.at(c, r) * scale, 0.0, 65535.0)));
      row[2 * c] = static_cast<png_byte>(value >> 8);
      row[2 * c + 1] = static_cast<png_byte>(value & 0xff);
    }
    png_write_row(writer.png, row.data());
  }
  png_write_end(writer.png, nullptr);
  if (std::fflush(writer.file) != 0) throw fail();
}

nlohmann::json height_map_sidecar(const HeightMap& map, const std::string& image) {
  return {
      {"format", "hfblocks-height-map"},
      {"version", 1},
      {"image", image},
      {"width_pixels", map.width},
      {"height_pixels", map.height},
      {"bit_depth", 16},
      {"millimetres_per_pixel", map.millimetres_per_pixel},
      {"height_range_mm", {0.0, map.top_mm}},
      {"height_mm", "value / 65535 * height_range_mm[1]"},
      {"white", "65535: the top of the stock, height_range_mm[1] above the base"},
      {"black", "0: the base plane (z = 0 of the fabrication pose)"},
      {"outside_block", "0 (black): no material above the base"},
      {"view", "from above, looking down the milling direction (-Z of the fabrication pose)"},
      {"origin",
       "the image's lower-left corner is (0, 0) of the fabrication pose (the block's STL); "
       "columns run along +X, rows upwards along +Y (row 0 is the top row)"},
      {"sample_point_mm",
       "pixel (column c, row r) is the height at x = (c + 0.5) * millimetres_per_pixel, "
       "y = (height_pixels - r - 0.5) * millimetres_per_pixel"},
  };
}

}  // namespace hfb
