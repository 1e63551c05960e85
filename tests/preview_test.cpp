// preview.png's rasteriser: the blocks appear in their direction's colour, the picture is the
// same every time, and the exploded view moves the blocks apart.
#include "hfb/export/preview.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "hfb/core/error.hpp"
#include "hfb/export/direction_colours.hpp"

#include "support/meshes.hpp"

namespace hfb {
namespace {

using test::cube;

std::vector<Block> two_blocks() {
  Block lower;
  lower.mesh = cube(Vec3(0, 0, 0), 1.0);
  lower.direction = Direction::pos_z;
  Block upper;
  upper.mesh = cube(Vec3(0, 0, 1), 1.0);
  upper.direction = Direction::neg_x;
  return {lower, upper};
}

// Pixels whose hue matches `colour` (shading scales all channels alike), within a tolerance.
int pixels_like(const Image& image, Rgb colour) {
  int count = 0;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    const double r = image.rgb[i], g = image.rgb[i + 1], b = image.rgb[i + 2];
    if (r + g + b < 60) continue;
    const double scale = (r + g + b) / (colour.r + colour.g + colour.b);
    if (std::abs(r - scale * colour.r) < 6 && std::abs(g - scale * colour.g) < 6 &&
        std::abs(b - scale * colour.b) < 6) {
      ++count;
    }
  }
  return count;
}

TEST(Preview, BlocksShowInTheirDirectionsColours) {
  PreviewOptions options;
  options.width = 320;
  options.height = 240;
  const Image image = render_preview(two_blocks(), options);
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  ASSERT_EQ(image.rgb.size(), 320u * 240u * 3u);
  const int total = image.width * image.height;
  EXPECT_GT(pixels_like(image, colour_of(Direction::pos_z)), total / 50);
  EXPECT_GT(pixels_like(image, colour_of(Direction::neg_x)), total / 50);
  EXPECT_LT(pixels_like(image, colour_of(Direction::pos_y)), total / 500);  // no +y block
  EXPECT_GT(pixels_like(image, {255, 255, 255}), total / 4);                // background
}

TEST(Preview, IsDeterministicAndExplodes) {
  PreviewOptions options;
  options.width = 200;
  options.height = 150;
  const Image first = render_preview(two_blocks(), options);
  EXPECT_EQ(first.rgb, render_preview(two_blocks(), options).rgb);
  options.explode = 0.0;
  const Image assembled = render_preview(two_blocks(), options);
  EXPECT_NE(first.rgb, assembled.rgb);
}

TEST(Preview, IsTheSameDrawnInBandsOfAnyHeightWhateverTheThreads) {
  PreviewOptions options;
  options.width = 200;
  options.height = 150;
  options.band_height = options.height;  // one band: drawn at once
  const Image whole = render_preview(two_blocks(), options);
  for (int rows : {1, 7, 32}) {
    options.band_height = rows;
    for (int threads : {1, 2}) {
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      EXPECT_EQ(render_preview(two_blocks(), options).rgb, whole.rgb) << rows << " " << threads;
    }
  }
}

TEST(Preview, RefusesSizesOutOfRange) {
  PreviewOptions options;
  options.width = 10;
  EXPECT_THROW(render_preview(two_blocks(), options), UsageError);
  options.width = 200;
  options.band_height = 0;
  EXPECT_THROW(render_preview(two_blocks(), options), UsageError);
}

}  // namespace
}  // namespace hfb
