#include "hfb/export/preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include <png.h>
#include <tbb/parallel_for.h>

#include "hfb/core/error.hpp"
#include "hfb/core/raster.hpp"
#include "hfb/export/direction_colours.hpp"

namespace hfb {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr Rgb background{255, 255, 255};
constexpr Rgb outline{40, 40, 40};

void check_options(const PreviewOptions& o) {
  const auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!in(o.width, 64, 8192) || !in(o.height, 64, 8192)) {
    throw UsageError("preview size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     " pixels: each side must be in [64, 8192]");
  }
  if (!in(o.explode, 0.0, 5.0)) throw UsageError("preview explode factor must be in [0, 5]");
  if (!in(o.supersampling, 1, 4)) throw UsageError("preview supersampling must be in [1, 4]");
  if (!in(o.band_height, 1, 8192)) throw UsageError("preview band height must be in [1, 8192]");
  if (!(std::abs(o.elevation_deg) < 90.0)) {
    throw UsageError("preview elevation must be in (-90, 90) degrees");
  }
}

// Orthographic view: screen x along `right`, screen y along `up`, depth along `toward` (from
// the model towards the viewer, so larger is nearer).
struct View {
  Vec3 right, up, toward;
};

View make_view(const PreviewOptions& o) {
  const double a = o.azimuth_deg * pi / 180.0;
  const double e = o.elevation_deg * pi / 180.0;
  View v;
  v.toward = Vec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  v.right = Vec3::UnitZ().cross(v.toward).normalized();
  v.up = v.toward.cross(v.right);
  return v;
}

// Each block's shift in the exploded view: its box centre's offset from the model's centre.
std::vector<Vec3> explode_offsets(const std::vector<Block>& blocks, double factor) {
  Box all;
  std::vector<Box> boxes;
  for (const Block& b : blocks) {
    boxes.push_back(bounding_box(b.mesh));
    all.extend(boxes.back());
  }
  const Vec3 centre = 0.5 * (all.lo + all.hi);
  std::vector<Vec3> offsets;
  offsets.reserve(boxes.size());
  for (const Box& box : boxes) offsets.push_back(factor * (0.5 * (box.lo + box.hi) - centre));
  return offsets;
}

// A band of sample rows of the supersampled frame, `first_row` to first_row + rows - 1 of
// `frame_height`: colour, depth and which block each sample shows (-1: none).
struct Frame {
  int width = 0, first_row = 0, rows = 0, frame_height = 0;
  std::vector<Rgb> colour;
  std::vector<double> depth;
  std::vector<int> block;

  Frame(int w, int first, int count, int total)
      : width(w),
        first_row(first),
        rows(count),
        frame_height(total),
        colour(static_cast<std::size_t>(w) * count, background),
        depth(colour.size(), -std::numeric_limits<double>::infinity()),
        block(colour.size(), -1) {}

  // Index of the sample at column x of frame row y (held by this band).
  [[nodiscard]] std::size_t at(int x, int y) const {
    return static_cast<std::size_t>(y - first_row) * width + x;
  }
};

// Model coordinates to frame pixels: fits the exploded model into the frame above the legend.
struct Projection {
  View view;
  double scale = 1.0, u0 = 0.0, v0 = 0.0, x0 = 0.0, y0 = 0.0;

  [[nodiscard]] Vec3 operator()(const Vec3& p) const {
    return {x0 + (p.dot(view.right) - u0) * scale, y0 - (p.dot(view.up) - v0) * scale,
            p.dot(view.toward)};
  }
};

Projection fit(const std::vector<Block>& blocks, const std::vector<Vec3>& offsets, const View& view,
               int width, int drawing_height) {
  double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, v_lo = u_lo, v_hi = -u_lo;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (const Vec3& p : blocks[i].mesh.vertices) {
      const Vec3 q = p + offsets[i];
      u_lo = std::min(u_lo, q.dot(view.right));
      u_hi = std::max(u_hi, q.dot(view.right));
      v_lo = std::min(v_lo, q.dot(view.up));
      v_hi = std::max(v_hi, q.dot(view.up));
    }
  }
  Projection p{view};
  if (!(u_hi > u_lo) || !(v_hi > v_lo)) return p;
  const double margin = 0.05;
  p.scale = std::min(width * (1 - 2 * margin) / (u_hi - u_lo),
                     drawing_height * (1 - 2 * margin) / (v_hi - v_lo));
  p.u0 = 0.5 * (u_lo + u_hi);
  p.v0 = 0.5 * (v_lo + v_hi);
  p.x0 = 0.5 * width;
  p.y0 = 0.5 * drawing_height;
  return p;
}

double edge(const Vec3& a, const Vec3& b, double x, double y) {
  return (b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x());
}

// A face to draw: its corners in frame coordinates, its shaded colour and its block.
struct Shaded {
  std::array<Vec3, 3> p;
  Rgb colour;
  int block = 0;
};

// The columns of sample row `y` the triangle can cover, within [x_lo, x_hi] (a column more on
// each side: the exact test per sample decides at the edges).
std::pair<int, int> row_span(const std::array<Vec3, 3>& p, int y, int x_lo, int x_hi) {
  const auto [first, last] = row_interval(p[0], p[1], p[2], y + 0.5);
  return {std::max(x_lo, static_cast<int>(std::floor(first)) - 1),
          std::min(x_hi, static_cast<int>(std::ceil(last)) + 1)};
}

// Fills the rows of one triangle the band holds, with the z-buffer test; samples at pixel
// centres.
void fill_triangle(Frame& frame, const Shaded& t) {
  const std::array<Vec3, 3>& p = t.p;
  const double area = edge(p[0], p[1], p[2].x(), p[2].y());
  if (area == 0.0) return;
  const int x_lo =
      std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
  const int x_hi = std::min(frame.width - 1,
                            static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
  const int y_lo = std::max(frame.first_row,
                            static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
  const int y_hi = std::min(frame.first_row + frame.rows - 1,
                            static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
  for (int y = y_lo; y <= y_hi; ++y) {
    const auto [span_lo, span_hi] = row_span(p, y, x_lo, x_hi);
    for (int x = span_lo; x <= span_hi; ++x) {
      const double sx = x + 0.5, sy = y + 0.5;
      const double w0 = edge(p[1], p[2], sx, sy) / area;
      const double w1 = edge(p[2], p[0], sx, sy) / area;
      const double w2 = 1.0 - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      const double depth = w0 * p[0].z() + w1 * p[1].z() + w2 * p[2].z();
      const std::size_t at = frame.at(x, y);
      if (depth <= frame.depth[at]) continue;
      frame.depth[at] = depth;
      frame.colour[at] = t.colour;
      frame.block[at] = t.block;
    }
  }
}

Rgb shade(Rgb base, double intensity) {
  const auto channel = [&](std::uint8_t c) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(c * intensity), 0L, 255L));
  };
  return {channel(base.r), channel(base.g), channel(base.b)};
}

// Flat shading: a light from the viewer's upper left plus an ambient part. Neighbouring blocks
// of one direction differ a little in lightness, as on the report page.
void shade_block(std::vector<Shaded>& out, const Block& b, int index, const Vec3& offset,
                 const Projection& proj) {
  const View& v = proj.view;
  const Vec3 light = (-0.4 * v.right + 1.0 * v.up + 1.5 * v.toward).normalized();
  const double variation = 1.0 + (((index * 5) % 7) - 3) * 0.03;
  for (std::size_t f = 0; f < b.mesh.faces.size(); ++f) {
    const Vec3 normal = area_vector(b.mesh, static_cast<int>(f));
    if (normal.dot(v.toward) <= 0.0) continue;  // closed meshes: back faces are hidden
    const Vec3 n = normal.normalized();
    const double intensity = variation * (0.45 + 0.6 * std::max(0.0, n.dot(light)));
    Shaded t{{}, shade(colour_of(b.direction), intensity), index};
    for (int k = 0; k < 3; ++k) t.p[k] = proj(b.mesh.vertices[b.mesh.faces[f][k]] + offset);
    out.push_back(t);
  }
}

// Dark lines where one block meets another or the background, `width` samples wide, on the
// band's first `own_rows` rows (the rows below them are what they compare with).
void draw_outlines(Frame& frame, int width, int own_rows) {
  const auto block = [&](int x, int y) { return frame.block[frame.at(x, y)]; };
  for (int y = frame.first_row; y < frame.first_row + own_rows; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      const int here = block(x, y);
      for (int d = 1; d <= width; ++d) {
        if ((x + d < frame.width && block(x + d, y) != here) ||
            (y + d < frame.frame_height && block(x, y + d) != here)) {
          frame.colour[frame.at(x, y)] = outline;
          break;
        }
      }
    }
  }
}

// Averages the samples of the band's first `own_rows` rows into the image rows they make.
void downsample(const Frame& frame, int factor, int own_rows, Image& image) {
  for (int y = frame.first_row / factor; y < (frame.first_row + own_rows) / factor; ++y) {
    for (int x = 0; x < image.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        for (int dx = 0; dx < factor; ++dx) {
          const Rgb c = frame.colour[frame.at(x * factor + dx, y * factor + dy)];
          sum[0] += c.r;
          sum[1] += c.g;
          sum[2] += c.b;
        }
      }
      for (int k = 0; k < 3; ++k) {
        image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3 + k] =
            static_cast<std::uint8_t>((sum[k] + factor * factor / 2) / (factor * factor));
      }
    }
  }
}

// The faces each band of `band_rows` sample rows (and the `extra` rows below it) may draw on,
// in drawing order.
std::vector<std::vector<int>> faces_per_band(const std::vector<Shaded>& faces, int band_rows,
                                             int extra, int frame_height) {
  std::vector<std::vector<int>> bands((frame_height + band_rows - 1) / band_rows);
  const int last = static_cast<int>(bands.size()) - 1;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
    const std::array<Vec3, 3>& p = faces[f].p;
    const double lo = std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}));
    const double hi = std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}));
    if (hi < 0 || lo >= frame_height) continue;
    const int first = std::clamp(static_cast<int>((lo - extra) / band_rows), 0, last);
    const int final = std::clamp(static_cast<int>(hi / band_rows), 0, last);
    for (int b = first; b <= final; ++b) bands[b].push_back(f);
  }
  return bands;
}

// A 5x7 pixel font for the legend's labels ("+z 12"): one bit per pixel, high bit left.
using Glyph = std::array<std::uint8_t, 7>;
const std::map<char, Glyph>& font() {
  static const std::map<char, Glyph> glyphs = {
      {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
      {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
      {'x', {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11}},
      {'y', {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
      {'z', {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F}},
      {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
      {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
      {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
      {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
      {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
      {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
      {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
      {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
  };
  return glyphs;
}

void fill_rect(Image& image, int x0, int y0, int w, int h, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(image.height, y0 + h); ++y) {
    for (int x = std::max(0, x0); x < std::min(image.width, x0 + w); ++x) {
      std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  }
}

// Draws `text` with its top left at (x, y), each font pixel `scale` pixels wide; returns the x
// after it. Characters outside the font leave a space.
int draw_text(Image& image, int x, int y, const std::string& text, int scale) {
  for (char c : text) {
    const auto glyph = font().find(c);
    if (glyph != font().end()) {
      for (int row = 0; row < 7; ++row) {
        for (int column = 0; column < 5; ++column) {
          if (glyph->second[row] & (0x10 >> column)) {
            fill_rect(image, x + column * scale, y + row * scale, scale, scale, outline);
          }
        }
      }
    }
    x += 6 * scale;
  }
  return x;
}

// One entry per direction used: a swatch and "+z 12" (direction and block count).
void draw_legend(Image& image, const std::vector<Block>& blocks, int top, int scale) {
  std::array<int, 6> counts{};
  for (const Block& b : blocks) ++counts[static_cast<int>(b.direction)];
  int x = 4 * scale;
  for (Direction d : all_directions) {
    const int count = counts[static_cast<int>(d)];
    if (count == 0) continue;
    const int size = 9 * scale;
    fill_rect(image, x - scale / 2, top - scale / 2, size + scale, size + scale, outline);
    fill_rect(image, x, top, size, size, colour_of(d));
    x = draw_text(image, x + size + 3 * scale, top + scale, std::string(to_string(d)), scale);
    x = draw_text(image, x + 2 * scale, top + scale, std::to_string(count), scale) + 6 * scale;
  }
}

}  // namespace

Image render_preview(const std::vector<Block>& blocks, const PreviewOptions& options) {
  check_options(options);
  const int ss = options.supersampling;
  const int scale = std::max(1, options.height / 300);  // legend pixels per font pixel
  const int legend_height = 13 * scale;
  const int width = options.width * ss, height = options.height * ss;
  const std::vector<Vec3> offsets = explode_offsets(blocks, options.explode);
  const Projection projection =
      fit(blocks, offsets, make_view(options), width, (options.height - legend_height) * ss);
  std::vector<Shaded> faces;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    shade_block(faces, blocks[i], static_cast<int>(i), offsets[i], projection);
  }
  // Bands of rows drawn in parallel, each with the rows its outlines look at below it: the
  // picture is the same as drawn at once, in a fraction of the memory.
  Image image{options.width, options.height, {}};
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  const int band_rows = options.band_height * ss;
  const std::vector<std::vector<int>> bands = faces_per_band(faces, band_rows, ss, height);
  tbb::parallel_for(0, static_cast<int>(bands.size()), [&](int b) {
    const int first = b * band_rows;
    const int own = std::min(band_rows, height - first);
    Frame frame(width, first, std::min(own + ss, height - first), height);
    for (int f : bands[b]) fill_triangle(frame, faces[f]);
    draw_outlines(frame, ss, own);
    downsample(frame, ss, own, image);
  });
  draw_legend(image, blocks, options.height - legend_height, scale);
  return image;
}

void write_png(const Image& image, const std::filesystem::path& path) {
  const auto fail = [&] { return IoError("cannot write '" + path.string() + "' as PNG"); };
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) throw fail();
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw fail();
  }
  // libpng reports errors by longjmp; no C++ object with a destructor lives in this frame
  // between here and the end of the writing.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw fail();
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Unfiltered rows: under half the time of libpng's adaptive filters, and the flat colours of
  // the picture compress well enough without them (cube spike 175 KB instead of 115 KB).
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, &image.rgb[static_cast<std::size_t>(y) * image.width * 3]);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0) throw fail();
}

}  // namespace hfb
