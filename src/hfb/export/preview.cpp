#include "hfb/export/preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include <png.h>

#include "hfb/core/error.hpp"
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
  for (const Box& box : boxes) offsets.push_back(factor * (0.5 * (box.lo + box.hi) - centre));
  return offsets;
}

// The supersampled frame: colour, depth and which block each sample shows (-1: none).
struct Frame {
  int width = 0, height = 0;
  std::vector<Rgb> colour;
  std::vector<double> depth;
  std::vector<int> block;

  Frame(int w, int h)
      : width(w),
        height(h),
        colour(static_cast<std::size_t>(w) * h, background),
        depth(colour.size(), -std::numeric_limits<double>::infinity()),
        block(colour.size(), -1) {}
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

// Fills one triangle with the z-buffer test; samples at pixel centres.
void fill_triangle(Frame& frame, const std::array<Vec3, 3>& p, Rgb colour, int block) {
  const double area = edge(p[0], p[1], p[2].x(), p[2].y());
  if (area == 0.0) return;
  const int x_lo =
      std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
  const int x_hi = std::min(frame.width - 1,
                            static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
  const int y_lo =
      std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
  const int y_hi = std::min(frame.height - 1,
                            static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
  for (int y = y_lo; y <= y_hi; ++y) {
    for (int x = x_lo; x <= x_hi; ++x) {
      const double sx = x + 0.5, sy = y + 0.5;
      const double w0 = edge(p[1], p[2], sx, sy) / area;
      const double w1 = edge(p[2], p[0], sx, sy) / area;
      const double w2 = 1.0 - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      const double depth = w0 * p[0].z() + w1 * p[1].z() + w2 * p[2].z();
      const std::size_t at = static_cast<std::size_t>(y) * frame.width + x;
      if (depth <= frame.depth[at]) continue;
      frame.depth[at] = depth;
      frame.colour[at] = colour;
      frame.block[at] = block;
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
void draw_block(Frame& frame, const Block& b, int index, const Vec3& offset,
                const Projection& proj) {
  const View& v = proj.view;
  const Vec3 light = (-0.4 * v.right + 1.0 * v.up + 1.5 * v.toward).normalized();
  const double variation = 1.0 + (((index * 5) % 7) - 3) * 0.03;
  for (std::size_t f = 0; f < b.mesh.faces.size(); ++f) {
    const Vec3 normal = area_vector(b.mesh, static_cast<int>(f));
    if (normal.dot(v.toward) <= 0.0) continue;  // closed meshes: back faces are hidden
    const Vec3 n = normal.normalized();
    const double intensity = variation * (0.45 + 0.6 * std::max(0.0, n.dot(light)));
    std::array<Vec3, 3> corners;
    for (int k = 0; k < 3; ++k) corners[k] = proj(b.mesh.vertices[b.mesh.faces[f][k]] + offset);
    fill_triangle(frame, corners, shade(colour_of(b.direction), intensity), index);
  }
}

// Dark lines where one block meets another or the background, `width` samples wide.
void draw_outlines(Frame& frame, int width) {
  const std::vector<int> block = frame.block;
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      const int here = block[static_cast<std::size_t>(y) * frame.width + x];
      bool boundary = false;
      for (int d = 1; d <= width && !boundary; ++d) {
        if (x + d < frame.width && block[static_cast<std::size_t>(y) * frame.width + x + d] != here)
          boundary = true;
        if (y + d < frame.height &&
            block[static_cast<std::size_t>(y + d) * frame.width + x] != here)
          boundary = true;
      }
      if (boundary) frame.colour[static_cast<std::size_t>(y) * frame.width + x] = outline;
    }
  }
}

Image downsample(const Frame& frame, int factor) {
  Image image{frame.width / factor, frame.height / factor, {}};
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        for (int dx = 0; dx < factor; ++dx) {
          const Rgb c = frame.colour[static_cast<std::size_t>(y * factor + dy) * frame.width +
                                     x * factor + dx];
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
  return image;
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
  Frame frame(options.width * ss, options.height * ss);
  const std::vector<Vec3> offsets = explode_offsets(blocks, options.explode);
  const Projection projection =
      fit(blocks, offsets, make_view(options), frame.width, (options.height - legend_height) * ss);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    draw_block(frame, blocks[i], static_cast<int>(i), offsets[i], projection);
  }
  draw_outlines(frame, ss);
  Image image = downsample(frame, ss);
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
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, &image.rgb[static_cast<std::size_t>(y) * image.width * 3]);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0) throw fail();
}

}  // namespace hfb
