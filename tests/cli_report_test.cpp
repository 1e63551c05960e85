// OUTDIR/report.html and OUTDIR/preview.png from `hfblocks decompose` (docs/report.md): the
// page embeds the decomposition and one mesh per block, and works in a headless browser
// (viewer/test/report.test.mjs, Debian's Chromium with SwiftShader's WebGL).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/export/decompose_file.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/shapes/shapes.hpp"

#include "support/decimated.hpp"
#include "support/meshes.hpp"
#include "support/support.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

// A decomposed torus (it needs blocks of two directions) in a folder of the running test's
// own: ctest runs the tests of this file in parallel processes.
fs::path decomposed() {
  const fs::path dir = test::scratch_dir(
      std::string("cli-report-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  const test::CliResult generated =
      test::run_cli({"generate", "torus", "-o", (dir / "torus.obj").string()});
  EXPECT_EQ(generated.exit_code, 0) << generated.err;
  const test::CliResult run =
      test::run_cli({"decompose", (dir / "torus.obj").string(), "-o", (dir / "out").string(),
                     "--orientation", "none", "--quiet"});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  return dir / "out";
}

// The JSON inside <script type="application/json" id="hfb-data">.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"hfb-data\">";
  const std::size_t start = html.find(open);
  if (start == std::string::npos) return nullptr;
  const std::size_t end = html.find("</script>", start);
  return nlohmann::json::parse(html.substr(start + open.size(), end - start - open.size()));
}

TEST(CliReport, PageEmbedsTheDecompositionAndItsBlocks) {
  const fs::path outdir = decomposed();
  const nlohmann::json manifest =
      nlohmann::json::parse(test::read_file(outdir / "decomposition.json"));
  const std::string html = test::read_file(outdir / "report.html");
  ASSERT_FALSE(html.empty());
  const nlohmann::json data = page_data(html);
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["decomposition"], manifest);
  EXPECT_EQ(data["meshes"].size(), manifest["blocks"].size());
  EXPECT_GE(manifest["blocks"].size(), 2u);
  EXPECT_EQ(data["colours"].size(), 6u);
  EXPECT_NE(html.find("id=\"three-core\""), std::string::npos);
  EXPECT_NE(html.find("id=\"hfb-report\""), std::string::npos);
}

TEST(CliReport, PreviewIsAPng) {
  const std::string png = test::read_file(decomposed() / "preview.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 1200);  // IHDR width
  EXPECT_EQ(be32(20), 900);   // and height
}

TEST(CliReport, PageWorksInAHeadlessBrowser) {
  if (!test::in_path("node")) GTEST_SKIP() << "node is not installed (scripts/setup installs it)";
  const fs::path script = fs::path(HFB_SOURCE_DIR) / "viewer" / "test" / "report.test.mjs";
  const fs::path outdir = decomposed();
  const fs::path screenshot = outdir.parent_path() / "report-screenshot.png";
  const test::CliResult run = test::run_program(
      {"node", script.string(), outdir.string(), "--screenshot", screenshot.string()});
  if (run.exit_code == 77) GTEST_SKIP() << run.out;
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  std::cout << run.out;
}

// `mesh`, decomposed with 2 candidate sets from a changed copy whose source is `source`: the page
// says so and shows the deviation from the input.
void expect_page_shows_deviation(const Mesh& mesh, const std::string& name,
                                 const std::string& source) {
  const fs::path dir = test::scratch_dir("cli-report-" + name);
  const fs::path input = dir / (name + ".obj");
  write_mesh(mesh, input);
  const fs::path outdir = dir / "out";
  const test::CliResult run = test::run_cli(
      {"decompose", input.string(), "-o", outdir.string(), "--candidate-sets", "2", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const fs::path script = fs::path(HFB_SOURCE_DIR) / "viewer" / "test" / "report.test.mjs";
  const test::CliResult page = test::run_program({"node", script.string(), outdir.string()});
  if (page.exit_code == 77) GTEST_SKIP() << page.out;
  EXPECT_EQ(page.exit_code, 0) << page.out << page.err;
  EXPECT_NE(page.out.find("ok   the deviation from the input is shown: " + source),
            std::string::npos)
      << page.out;
}

// A blob with a sharp fold (bench case "turned 78") is decomposed from a blunted copy.
TEST(CliReport, ABluntedDecompositionShowsItsDeviation) {
  if (!test::in_path("node")) GTEST_SKIP() << "node is not installed (scripts/setup installs it)";
  expect_page_shows_deviation(test::folded_blob(), "blunted", "blunted");
}

// A thin blob whose fold blunting alone leaves is decomposed from a surface smoothed first
// (decompose_test: 2 Taubin iterations hold it), which the page names too.
TEST(CliReport, ADecompositionSmoothedFirstShowsIt) {
  if (!test::in_path("node")) GTEST_SKIP() << "node is not installed (scripts/setup installs it)";
  expect_page_shows_deviation(test::thin_blob(3664, "216,144,72"), "smoothed", "taubin");
}

// The noisy sphere with --simplify: the page shows the deviation and every trial, the kept one
// (a smoothed copy, 6 blocks against 7) marked.
TEST(CliReport, ASimplifiedDecompositionShowsItsTrials) {
  if (!test::in_path("node")) GTEST_SKIP() << "node is not installed (scripts/setup installs it)";
  const fs::path dir = test::scratch_dir("cli-report-simplified");
  const fs::path input = dir / "noisy.obj";
  write_mesh(shapes::noisy_sphere(), input);
  const fs::path outdir = dir / "out";
  const test::CliResult run =
      test::run_cli({"decompose", input.string(), "-o", outdir.string(), "--candidate-sets", "2",
                     "--simplify", "0.02", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const fs::path script = fs::path(HFB_SOURCE_DIR) / "viewer" / "test" / "report.test.mjs";
  const test::CliResult page = test::run_program({"node", script.string(), outdir.string()});
  if (page.exit_code == 77) GTEST_SKIP() << page.out;
  EXPECT_EQ(page.exit_code, 0) << page.out << page.err;
  EXPECT_NE(page.out.find("ok   the deviation from the input is shown: taubin"), std::string::npos)
      << page.out;
  EXPECT_NE(page.out.find("ok   the simplify trials are shown: 4 trials"), std::string::npos)
      << page.out;
}

// A blob whose fold only splitting its triangles first lets blunting hold: the page says so.
TEST(CliReport, ADecompositionSplitForTheFoldsShowsIt) {
  if (!test::in_path("node")) GTEST_SKIP() << "node is not installed (scripts/setup installs it)";
  expect_page_shows_deviation(test::coarse_eared_blob(), "split", "blunted");
}

// A decimated bumpy sphere whose crumples only remeshing holds, with blunting held to one round
// and neither smoothing nor splitting allowed (decompose_test): written as decompose writes it,
// the page says the surface was remeshed.
TEST(CliReport, ADecompositionRemeshedForTheFoldsShowsIt) {
  if (!test::in_path("node")) GTEST_SKIP() << "node is not installed (scripts/setup installs it)";
  const fs::path outdir = test::scratch_dir("cli-report-remeshed") / "out";
  decompose_to_folder(test::decimated_bumpy_sphere(), "crumpled.obj", outdir,
                      test::options_leaving_only_remeshing());
  const fs::path script = fs::path(HFB_SOURCE_DIR) / "viewer" / "test" / "report.test.mjs";
  const test::CliResult page = test::run_program({"node", script.string(), outdir.string()});
  if (page.exit_code == 77) GTEST_SKIP() << page.out;
  EXPECT_EQ(page.exit_code, 0) << page.out << page.err;
  EXPECT_NE(page.out.find("ok   the deviation from the input is shown: remeshed"),
            std::string::npos)
      << page.out;
}

}  // namespace
}  // namespace hfb
