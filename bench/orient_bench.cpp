// Orientation stage (paper 4.1) on every shared model: objective before and after, rotation
// angle and time. Usage: orient_bench [models folder] (default: $HFB_MODELS_DIR, else
// ../shared/models next to the repository). Without the models only a generated sphere is
// measured. Prints a Markdown table.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "hfb/core/error.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/orient/orient.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/shapes/shapes.hpp"

#include "bench_support.hpp"

namespace fs = std::filesystem;

namespace {

using hfb::bench::models_dir;
using hfb::bench::read_model;

// One table row: median wall and CPU time of three runs, the result of the last.
void measure(const std::string& name, const hfb::Mesh& mesh) {
  std::vector<double> seconds, cpu_seconds;
  hfb::OrientationResult result;
  for (int run = 0; run < 3; ++run) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    result = hfb::orient(mesh);
    cpu_seconds.push_back(static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  std::sort(cpu_seconds.begin(), cpu_seconds.end());
  std::string others;
  for (std::size_t k = 1; k < result.candidates.size(); ++k) {
    std::array<char, 16> value{};
    std::snprintf(value.data(), value.size(), "%s%.4f", k > 1 ? " " : "",
                  result.candidates[k].objective);
    others += value.data();
  }
  std::printf("| %s | %zu | %.6f | %.6f | %.2g | %.2f | %s | %d / %d | %.3f | %.3f |\n",
              name.c_str(), mesh.faces.size(), result.objective_before, result.objective_after,
              (result.objective_before - result.objective_after) / result.objective_before,
              hfb::rotation_angle(result.rotation) * 180.0 / std::numbers::pi,
              others.empty() ? "-" : others.c_str(), result.binned_evaluations,
              result.exact_evaluations, seconds[1], cpu_seconds[1]);
}

}  // namespace

int main(int argc, char** argv) {
  std::printf(
      "| model | faces | objective before | after | relative gain | angle (deg) | other "
      "candidates | evaluations binned / exact | wall (s) | CPU, all threads (s) |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  measure("generated sphere", hfb::shapes::sphere({.subdivisions = 6}));
  const std::optional<fs::path> dir = models_dir(argc > 1 ? argv[1] : nullptr);
  if (!dir) {
    std::printf("\nshared models folder not found: skipped (give it as the first argument)\n");
    return 0;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(*dir)) {
    if (entry.path().extension() == ".obj") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const std::optional<hfb::Mesh> mesh = read_model(file);
    if (!mesh) {
      std::printf("| %s | unreadable | | | | | | | | |\n", file.filename().c_str());
      continue;
    }
    measure(file.filename().string(), *mesh);
  }
  return 0;
}
