#include "hfb/export/decomposition_writer.hpp"

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "hfb/core/error.hpp"
#include "hfb/core/staged_output.hpp"
#include "hfb/export/fabrication.hpp"
#include "hfb/export/json_values.hpp"
#include "hfb/export/preview.hpp"
#include "hfb/export/report.hpp"
#include "hfb/mesh/info.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/validate/decomposition_format.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

using nlohmann::json;

json box_json(const Box& b) {
  return {{"lo", vector_json(b.lo)}, {"hi", vector_json(b.hi)}};
}

json matrix_json(const Eigen::Matrix3d& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

// Blocks are neighbours when their boxes (milling frame) touch along a face: the boxes meet
// and their intersection is flat in at most one axis.
std::vector<std::vector<int>> neighbours(const std::vector<Block>& blocks) {
  std::vector<Box> boxes;
  boxes.reserve(blocks.size());
  for (const Block& b : blocks) boxes.push_back(bounding_box(b.mesh));
  std::vector<std::vector<int>> result(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (std::size_t j = i + 1; j < blocks.size(); ++j) {
      if (!boxes[i].intersects(boxes[j])) continue;
      const Vec3 contact = boxes[i].intersection(boxes[j]).extent();
      if ((contact.array() > 0.0).count() >= 2) {
        result[i].push_back(static_cast<int>(j));
        result[j].push_back(static_cast<int>(i));
      }
    }
  }
  return result;
}

json options_json(const DecomposeOptions& o) {
  json options = {
      {"unit", std::string(to_string(o.unit))},
      {"orientation", o.orientation == OrientationMode::automatic ? "auto"
                      : o.orientation == OrientationMode::none    ? "none"
                                                                  : "given"},
      {"orientations", o.orientations},
      {"grid_spacing_scale", o.field.grid.spacing_scale},
      {"overhang_degrees", o.field.overhang_degrees},
      {"growth", o.grow.method == GrowthMethod::paper ? "paper" : "exact"},
      {"pruning", o.grow.pruning},
      {"random_seed", o.grow.random_seed},
      {"candidate_sets", o.candidate_sets},
      {"converged_sets", o.converged_sets},
      {"cut_sets", o.cut_sets},
      {"merged_sets", o.merged_sets},
      {"snap_distances_grid_units", o.snap_distances},
      {"reseed_below", o.grow.reseed_below},
      {"merge_blocks", o.merge_blocks},
      {"split_below", o.split_below},
      {"cover_time_limit_seconds", o.cover.time_limit_seconds},
      {"angle_tolerance_degrees", o.validate.angle_tolerance_deg},
  };
  if (o.field.max_height) {
    options["max_height"] = {{"value", o.field.max_height->value},
                             {"unit", o.field.max_height->unit == MaxHeight::Unit::diagonal_fraction
                                          ? "diagonal fraction"
                                          : "model units"}};
  }
  if (o.chamber_mm) options["chamber_mm"] = vector_json(*o.chamber_mm);
  if (o.smooth.iterations > 0) {
    options["smooth"] = {
        {"iterations", o.smooth.iterations}, {"lambda", o.smooth.lambda}, {"mu", o.smooth.mu}};
  }
  if (o.simplify.max_deviation > 0.0) {
    options["simplify"] = {{"max_deviation", o.simplify.max_deviation},
                           {"scales", o.simplify.scales},
                           {"lambda", o.simplify.lambda},
                           {"mu", o.simplify.mu}};
  }
  options["blunt"] = {{"rounds", o.blunt.rounds},
                      {"rings", o.blunt.rings},
                      {"steps", o.blunt.steps},
                      {"smooth_iterations", o.blunt.smooth_iterations},
                      {"refine_levels", o.blunt.refine_levels},
                      {"refined_rounds", o.blunt.refined_rounds},
                      {"refined_max_deviation", o.blunt.refined_max_deviation},
                      {"remesh_iterations", o.blunt.remesh_iterations}};
  return options;
}

json blocks_json(const Decomposition& d) {
  const int count = static_cast<int>(d.blocks.blocks.size());
  const auto adjacent = neighbours(d.blocks.blocks);
  json blocks = json::array();
  for (int i = 0; i < count; ++i) {
    const Block& b = d.blocks.blocks[i];
    blocks.push_back({{"file", "blocks/" + block_file_name(i, count)},
                      {"direction", std::string(to_string(b.direction))},
                      {"base", b.base},
                      {"box", box_json(b.box)},
                      {"bounds", box_json(bounding_box(b.mesh))},
                      {"volume", b.volume},
                      {"order", b.order},
                      {"source_box", b.source},
                      {"merged_orders", b.merged_orders},
                      {"faces", b.mesh.faces.size()},
                      {"neighbours", adjacent[i]}});
  }
  return blocks;
}

json figures_json(const Decomposition& d) {
  json figures = {
      {"faces", d.candidates.mesh.faces.size()},
      {"refined_faces", d.candidates.stats.refined_faces},
      {"candidate_boxes", d.candidates.boxes.size()},
      {"shrunk_boxes", d.candidates.stats.shrunk_boxes},
      {"concave_contacts", d.candidates.stats.concave_contacts},
      {"cleared_boxes", d.candidates.stats.cleared_boxes},
      {"chosen_boxes", d.chosen.size()},
      {"cover_status", to_string(d.cover.status)},
      {"cover_lower_bound", d.cover.lower_bound},
      {"cover_time_limited", d.cover.time_limited},
      {"conflict_edges", d.resolve.stats.conflict_edges},
      {"cycles", d.resolve.stats.cycles},
      {"splits", d.resolve.stats.splits},
      {"blocks", d.blocks.blocks.size()},
      {"empty_regions", d.blocks.stats.empty_regions},
      {"inner_pieces", d.blocks.stats.inner_pieces},
      {"inner_volume", d.blocks.stats.inner_volume},
      {"films", d.blocks.stats.films},
      {"partitioned_regions", d.blocks.stats.partitioned_regions},
      {"unpinched_cells", d.blocks.stats.unpinched_cells},
      {"merged_pairs", d.blocks.stats.merged},
      {"orientation_objective_before", d.objective_before},
      {"orientation_objective_after", d.objective_after},
  };
  if (d.validation) {
    figures["smallest_block_volume"] = d.validation->smallest_block_volume;
    figures["smallest_block_relative"] = d.validation->smallest_block_relative;
    figures["total_block_relative"] = d.validation->total_block_relative;
  }
  return figures;
}

json candidate_sets_json(const Decomposition& d) {
  json sets = json::array();
  for (std::size_t i = 0; i < d.candidate_set_trials.size(); ++i) {
    const CandidateSetTrial& t = d.candidate_set_trials[i];
    json set = {{"seed", t.seed},
                {"candidate_boxes", t.candidate_boxes},
                {"chosen_boxes", t.chosen_boxes},
                {"cover_status", to_string(t.cover_status)},
                {"cover_time_limited", t.cover_time_limited},
                {"promised_blocks", t.promised_blocks},
                {"snap_distance", t.snap_distance},
                {"cut", t.cut},
                {"cut_blocks", t.cut_blocks},
                {"merged", t.merged},
                {"blocks", t.blocks},
                {"smallest_block_relative", t.smallest_block_relative},
                {"validated", t.validated},
                {"chosen", static_cast<int>(i) == d.chosen_candidate_set}};
    if (t.validated) set["valid"] = t.valid;  // absent: not validated
    if (t.same_as >= 0) set["same_as"] = t.same_as;
    sets.push_back(set);
  }
  return sets;
}

json orientation_trials_json(const Decomposition& d) {
  json trials = json::array();
  for (std::size_t i = 0; i < d.orientation_trials.size(); ++i) {
    const OrientationTrial& t = d.orientation_trials[i];
    json trial = {{"rotation", matrix_json(t.rotation)},
                  {"objective", t.objective},
                  {"completed", t.completed},
                  {"valid", t.valid},
                  {"blunted", t.blunted},
                  {"deviation", t.deviation},
                  {"fallback", t.fallback},
                  {"blocks", t.blocks},
                  {"smallest_block_relative", t.smallest_block_relative},
                  {"seconds", t.seconds},
                  {"chosen", static_cast<int>(i) == d.chosen_trial}};
    if (!t.error.empty()) trial["error"] = t.error;
    trials.push_back(trial);
  }
  return trials;
}

json simplify_trials_json(const Decomposition& d) {
  json trials = json::array();
  for (std::size_t i = 0; i < d.simplify_trials.size(); ++i) {
    const SimplifyTrial& t = d.simplify_trials[i];
    json trial = {
        {"scale", t.scale},         {"iterations", t.iterations},
        {"completed", t.completed}, {"valid", t.valid},
        {"blocks", t.blocks},       {"deviation", t.deviation},
        {"seconds", t.seconds},     {"chosen", static_cast<int>(i) == d.chosen_simplify_trial}};
    if (!t.error.empty()) trial["error"] = t.error;
    trials.push_back(trial);
  }
  return trials;
}

json deviation_json(const Deviation& deviation) {
  return {{"mean_relative", deviation.mean_relative},
          {"max_relative", deviation.max_relative},
          {"diagonal", deviation.diagonal}};
}

// Paper 4.5: what smoothing cost and what restoration gave back.
json faithfulness_json(const Faithfulness& f) {
  const Blunting& b = f.blunting;
  return {{"smoothed_mesh", f.source},
          {"blunting",
           {{"rounds", b.rounds},
            {"folded_faces", b.folded_faces},
            {"moved_vertices", b.moved_vertices},
            {"largest_move", b.largest_move},
            {"smooth_iterations", b.smooth_iterations},
            {"refined_faces", b.refined_faces},
            {"remeshed_faces", b.remeshed_faces}}},
          {"smoothed_blocks", f.smoothed_blocks},
          {"restored", f.restored},
          {"restore_rounds", f.rounds},
          {"vertices", f.restore.vertices},
          {"not_fully_restored_vertices", f.restore.not_fully_restored},
          {"not_fully_restored_fraction", f.restore.not_restored_fraction()},
          {"frozen_vertices", f.restore.frozen_vertices},
          {"intersecting_face_pairs_pulled_back", f.restore.intersecting_pairs},
          {"laplacian_energy_smoothed", f.restore.energy_smoothed},
          {"laplacian_energy_restored", f.restore.energy_restored},
          {"deviation", deviation_json(f.deviation)},
          {"smoothed_deviation", deviation_json(f.smoothed_deviation)}};
}

void write_json(const json& content, const fs::path& path) {
  std::ofstream file(path);
  file << content.dump(2) << '\n';
  if (!file) throw IoError("cannot write '" + path.string() + "'");
}

}  // namespace

std::string block_file_name(int index, int block_count) {
  char name[32];
  std::snprintf(name, sizeof name, "block-%0*d.obj", block_count > 100 ? 3 : 2, index);
  return name;
}

json decomposition_json(const Decomposition& d, const DecomposeOptions& options,
                        const std::string& input) {
  json timings = json::object();
  double total = 0.0;
  for (const StageTiming& t : d.timings) {
    timings[t.stage] = t.seconds;
    total += t.seconds;
  }
  timings["total"] = total;
  json result = {{"format", "hfblocks-decomposition"},
                 {"version", 1},
                 {"generator", "hfblocks 0.1.0"},
                 {"input", input},
                 {"input_repairs", to_json(d.input_repairs)},
                 {"unit", std::string(to_string(options.unit))},
                 {"rotation", matrix_json(d.rotation)},
                 {"options", options_json(options)},
                 {"blocks", blocks_json(d)},
                 {"figures", figures_json(d)},
                 {"orientation_candidates", orientation_trials_json(d)},
                 {"candidate_sets", candidate_sets_json(d)},
                 {"timings_seconds", timings}};
  if (!d.simplify_trials.empty()) result["simplify_trials"] = simplify_trials_json(d);
  if (d.faithfulness) result["faithfulness"] = faithfulness_json(*d.faithfulness);
  if (d.validation) result["validation"] = json::parse(to_json(*d.validation));
  return result;
}

std::vector<std::string> write_decomposition(const Decomposition& d,
                                             const DecomposeOptions& options,
                                             const std::string& input, const fs::path& outdir,
                                             const std::vector<fs::path>& protected_inputs) {
  StagedDirectory staged(outdir, protected_inputs);
  const fs::path blocks = staged.path() / "blocks";
  fs::create_directories(blocks);
  const int count = static_cast<int>(d.input_frame_blocks.size());
  tbb::parallel_for(0, count, [&](int i) {
    write_mesh(d.input_frame_blocks[i], blocks / block_file_name(i, count));
  });
  // With smoothing the blocks are cut from the restored surface, not the input: it is the
  // solid to validate them against (hfblocks validate OUTDIR/restored.obj OUTDIR).
  if (d.faithfulness) write_mesh(d.solid, staged.path() / restored_file_name);
  json manifest = decomposition_json(d, options, input);
  std::vector<std::string> warnings;
  tbb::parallel_invoke(
      [&] { warnings = write_fabrication(d, options, staged.path(), manifest); },
      [&] { write_png(render_preview(d.blocks.blocks), staged.path() / "preview.png"); });
  write_json(manifest, staged.path() / decomposition_file_name);
  write_report(d, manifest, staged.path() / "report.html");
  staged.commit();
  return warnings;
}

void write_candidate_boxes(const Decomposition& d, const fs::path& outdir,
                           const std::vector<fs::path>& protected_inputs) {
  StagedDirectory staged(outdir, protected_inputs);
  json boxes = json::array();
  std::ofstream obj(staged.path() / "boxes.obj");
  obj.precision(17);
  int vertex = 1;
  for (std::size_t i = 0; i < d.candidates.boxes.size(); ++i) {
    const CandidateBox& c = d.candidates.boxes[i];
    boxes.push_back({{"box", box_json(c.box)},
                     {"direction", std::string(to_string(c.direction))},
                     {"seed_face", c.seed_face},
                     {"shrunk", c.shrunk},
                     {"covered_faces", d.candidates.covered_faces[i].size()}});
    obj << "g box-" << i << "-" << to_string(c.direction) << '\n';
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p(corner & 1 ? c.box.hi.x() : c.box.lo.x(),
                   corner & 2 ? c.box.hi.y() : c.box.lo.y(),
                   corner & 4 ? c.box.hi.z() : c.box.lo.z());
      const Vec3 q = d.rotation.transpose() * p;
      obj << "v " << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
    }
    for (const auto& [a, b] : {std::pair{0, 1},
                               {2, 3},
                               {4, 5},
                               {6, 7},
                               {0, 2},
                               {1, 3},
                               {4, 6},
                               {5, 7},
                               {0, 4},
                               {1, 5},
                               {2, 6},
                               {3, 7}}) {
      obj << "l " << vertex + a << ' ' << vertex + b << '\n';
    }
    vertex += 8;
  }
  if (!obj) throw IoError("cannot write '" + (outdir / "boxes.obj").string() + "'");
  obj.close();
  write_json({{"format", "hfblocks-boxes"},
              {"version", 1},
              {"rotation", matrix_json(d.rotation)},
              {"boxes", boxes}},
             staged.path() / "boxes.json");
  staged.commit();
}

}  // namespace hfb
