// Box growth (paper 4.2.1) on every shared model, with the paper's height limit from
// paper.csv: the exact method and the paper's method (pruned), side by side. Usage:
//   grow_bench [models folder] [model name ...]
// (folder default: $HFB_MODELS_DIR, else ../shared/models next to the repository; names
// default: every row of paper.csv; a row with a smoothed copy, which the paper's results were
// computed on, is measured on both). Models are used as stored (no orientation step). Prints a
// Markdown table; peak memory is the process's so far, so run one model per process to read
// it per model.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <vector>

#include "hfb/core/error.hpp"
#include "hfb/field/field_set.hpp"
#include "hfb/grow/grow.hpp"
#include "hfb/mesh/load.hpp"

#include "bench_support.hpp"

namespace fs = std::filesystem;

namespace {

using hfb::bench::models_dir;
using hfb::bench::read_model;

struct ModelRow {
  std::string name;
  std::string file;
  std::optional<double> max_height;  ///< fraction of the bounding-box diagonal
};

// paper.csv: model,file,smooth_file,max_height_diag_fraction,... A smoothed copy becomes a
// row of its own, "<model>-smooth".
std::vector<ModelRow> read_table(const fs::path& path) {
  std::vector<ModelRow> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (cells.size() < 4) continue;
    ModelRow row{cells[0], cells[1], std::nullopt};
    if (!cells[3].empty()) row.max_height = std::stod(cells[3]);
    rows.push_back(row);
    if (!cells[2].empty()) rows.push_back({cells[0] + "-smooth", cells[2], row.max_height});
  }
  return rows;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// Mean over the boxes of the surface fraction each covers.
double mean_covered_fraction(const hfb::Candidates& candidates) {
  const hfb::Mesh& mesh = candidates.mesh;
  const double total = hfb::surface_area(mesh);
  double sum = 0.0;
  for (const std::vector<int>& faces : candidates.covered_faces) {
    for (int f : faces) sum += hfb::face_area(mesh, f);
  }
  return candidates.boxes.empty() ? 0.0 : sum / total / candidates.boxes.size();
}

void print_row(const ModelRow& row, const char* method, const hfb::Mesh& mesh,
               const hfb::Grid& grid, int deep_nodes, double field_seconds, double grow_seconds,
               const hfb::Candidates& candidates) {
  const hfb::GrowStats& stats = candidates.stats;
  std::printf("| %s | %zu | %s | %s | %d | %d | %d | %zu | %.4f | %.2f | %.2f | %.0f | %.3f |\n",
              row.name.c_str(), mesh.faces.size(),
              row.max_height ? std::to_string(*row.max_height).substr(0, 5).c_str() : "-", method,
              grid.nodes(), deep_nodes, stats.seeds, candidates.boxes.size(),
              mean_covered_fraction(candidates), field_seconds, grow_seconds, peak_memory_mib(),
              stats.seeds > 0 ? static_cast<double>(stats.shrunk_boxes) / stats.seeds : 0.0);
  std::fflush(stdout);
}

void measure(const ModelRow& row, const hfb::Mesh& mesh) {
  hfb::FieldOptions field_options;
  if (row.max_height) {
    field_options.max_height =
        hfb::MaxHeight{*row.max_height, hfb::MaxHeight::Unit::diagonal_fraction};
  }
  // The exact method needs only the grid (its step) and, under a height limit, the deep points.
  auto start = std::chrono::steady_clock::now();
  const hfb::Grid grid = hfb::make_grid(mesh, field_options.grid);
  hfb::DeepNodes depth;
  if (row.max_height) {
    depth = hfb::find_deep_nodes(mesh, grid, field_options.max_height->in_model_units(mesh));
  }
  const double depth_seconds = seconds_since(start);
  hfb::GrowOptions options;
  options.exact.min_step = grid.spacing();
  start = std::chrono::steady_clock::now();
  const hfb::Candidates exact = hfb::grow_candidates(mesh, options, depth.points);
  print_row(row, "exact", mesh, grid, depth.count, depth_seconds, seconds_since(start), exact);

  start = std::chrono::steady_clock::now();
  const hfb::FieldSet fields = hfb::build_fields(mesh, field_options);
  const double field_seconds = seconds_since(start);
  options.method = hfb::GrowthMethod::paper;
  start = std::chrono::steady_clock::now();
  const hfb::Candidates paper = hfb::grow_candidates(mesh, options, fields.deep_points, &fields);
  print_row(row, "paper", mesh, fields.grid, fields.stats.deep_nodes, field_seconds,
            seconds_since(start), paper);
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<fs::path> dir = models_dir(argc > 1 ? argv[1] : nullptr);
  if (!dir || !fs::is_regular_file(*dir / "paper.csv")) {
    std::printf(
        "shared models folder (with paper.csv) not found: skipped (give it as the first "
        "argument)\n");
    return 0;
  }
  const std::vector<std::string> wanted(argv + std::min(argc, 2), argv + argc);
  std::printf(
      "| model | faces | max height (diag) | growth | grid nodes per axis | deep nodes | seeds | "
      "boxes | mean "
      "covered area per box (surface fraction) | fields (s) | growth (s) | peak memory (MiB) | "
      "shrunk by the exact check |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const ModelRow& row : read_table(*dir / "paper.csv")) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), row.name) == wanted.end()) {
      continue;
    }
    const std::optional<hfb::Mesh> mesh = read_model(*dir / row.file);
    if (!mesh) {
      std::printf("| %s | unreadable: %s |\n", row.name.c_str(), row.file.c_str());
      continue;
    }
    try {
      measure(row, *mesh);
    } catch (const hfb::Error& error) {
      std::printf("| %s | %zu | failed: %s |\n", row.name.c_str(), mesh->faces.size(),
                  error.what());
    }
  }
  return 0;
}
