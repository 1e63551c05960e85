#include "hfb/export/decompose_file.hpp"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "hfb/core/error.hpp"
#include "hfb/core/text.hpp"
#include "hfb/core/units.hpp"
#include "hfb/export/decomposition_writer.hpp"
#include "hfb/export/fabrication.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/smooth/laplacian.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

Decomposition decompose_and_write(const Mesh& mesh, const std::string& input_label,
                                  const fs::path& outdir, const DecomposeOptions& options,
                                  const Progress& progress, WorkCounter* counter,
                                  const std::vector<fs::path>& protected_inputs,
                                  const Mesh* smoothed, const RepairReport& input_repairs = {}) {
  Decomposition d = decompose(mesh, options, progress, counter, smoothed);
  d.input_repairs = input_repairs;
  if (options.stop_after_boxes) {
    write_candidate_boxes(d, outdir, protected_inputs);
  } else {
    const auto start = std::chrono::steady_clock::now();
    if (progress) progress("export", "", 0.0);
    d.warnings = write_decomposition(d, options, input_label, outdir, protected_inputs);
    for (std::string warning : {covering_time_warning(d, options), simplify_warning(d, options),
                                blunting_warning(d, options), simplify_hint(d, options)}) {
      if (!warning.empty()) d.warnings.push_back(std::move(warning));
    }
    const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - start;
    if (progress) {
      progress("export",
               std::to_string(d.blocks.blocks.size()) +
                   " blocks with fabrication files, assembly.3mf and assembly.glb",
               seconds.count());
    }
  }
  return d;
}

std::string union_note(const LoadedMesh& loaded) {
  if (loaded.report.parts_united == 0) return {};
  return std::to_string(loaded.report.parts_united) +
         " closed parts of the input touch or pass through each other: they were replaced by their "
         "exact "
         "union, and the blocks are those of the united solid (`hfblocks info` shows it; "
         "unite them yourself to choose otherwise)";
}

std::string hole_note(const LoadedMesh& loaded) {
  if (loaded.report.holes_filled == 0) return {};
  return std::to_string(loaded.report.holes_filled) + " hole(s) of the input were closed by " +
         std::to_string(loaded.report.hole_faces_added) +
         " triangles on their boundaries (--fill-holes): the blocks are those of the closed "
         "solid, whose patches the input does not have (`hfblocks info --fill-holes` shows it; "
         "validate with --fill-holes too)";
}

std::string scan_note(const LoadedMesh& loaded) {
  const RepairReport& r = loaded.report;
  std::vector<std::string> done;
  if (r.non_manifold_cut > 0) {
    done.push_back(std::to_string(r.non_manifold_cut) +
                   " non-manifold edge(s) and vertices cut out of the input (" +
                   std::to_string(r.cut_faces_removed) + " faces) and closed again (" +
                   std::to_string(r.cut_faces_added) + " faces)");
  }
  if (r.specks_removed > 0) {
    done.push_back(std::to_string(r.specks_removed) + " speck(s) of the input (" +
                   std::to_string(r.speck_faces_removed) + " faces) removed");
  }
  if (r.self_intersections_removed > 0) {
    done.push_back(std::to_string(r.self_intersections_removed) +
                   " self-intersection(s) remeshed apart");
  }
  if (done.empty()) return {};
  return join(done, ", ") +
         " (--repair-scan): the blocks are those of the repaired solid (`hfblocks info "
         "--repair-scan` shows it; validate with --repair-scan too)";
}

// Whether the user chose the smoothing (--smooth, --simplify or a smoothed mesh given): then its
// deviation is theirs, and no hint at simplifying is due.
bool smoothed_by_request(const Decomposition& d, const DecomposeOptions& options) {
  return options.smooth.iterations > 0 || options.simplify.max_deviation > 0.0 ||
         (d.faithfulness && d.faithfulness->source.rfind("given", 0) == 0);
}

}  // namespace

std::string covering_time_warning(const Decomposition& d, const DecomposeOptions& options) {
  const auto limited =
      std::count_if(d.candidate_set_trials.begin(), d.candidate_set_trials.end(),
                    [](const CandidateSetTrial& t) { return t.cover_time_limited; });
  if (limited == 0) return {};
  std::ostringstream text;
  text << limited << " of " << d.candidate_set_trials.size()
       << " candidate sets' coverings stopped at the time limit (--cover-time-limit "
       << options.cover.time_limit_seconds
       << " s, shared by the sets): another run, or another machine, may give other blocks; a "
          "larger limit lets more of them finish (decomposition.json: cover_time_limited)";
  return text.str();
}

std::string blunting_warning(const Decomposition& d, const DecomposeOptions& options) {
  if (!d.faithfulness || !d.faithfulness->blunting.applied()) return {};
  const Blunting& b = d.faithfulness->blunting;
  const Deviation& deviation = d.faithfulness->deviation;
  const double mm = millimetres_per_unit(options.unit);
  std::ostringstream text;
  text << b.folded_faces
       << " triangle(s) lay on sharp folds no milling axis sees both sides of, which no strict "
          "block can hold: ";
  if (b.smooth_iterations > 0) {
    text << "the whole surface was smoothed first (" << b.smooth_iterations
         << " Taubin iterations, as --smooth " << b.smooth_iterations
         << " would), since blunting them alone did not hold them; ";
  }
  if (b.refined_faces > 0) {
    text << "the triangles around them were split 1-to-4 first (" << b.refined_faces
         << " triangles more, the same solid), since blunting the input's triangles did not "
            "hold them; ";
  }
  if (b.remeshed_faces > 0) {
    text << "the surface was remeshed isotropically first (" << b.remeshed_faces
         << " evenly shaped triangles), since neither blunting, smoothing nor splitting its "
            "triangles held them; ";
  }
  if (b.rounds > 0) {
    text << b.moved_vertices << " vertices around them were blunted (moved by up to "
         << b.largest_move * mm << " mm, " << b.rounds << " round(s)); ";
  }
  text << "the details were restored where the blocks allow; the blocks' surface "
          "(restored.obj) deviates from the input by up to "
       << deviation.max_relative * deviation.diagonal * mm << " mm (" << deviation.max_relative
       << " of the diagonal; decomposition.json: faithfulness); ";
  if (!smoothed_by_request(d, options) &&
      deviation.max_relative > options.blunt.refined_max_deviation) {
    text << "that is over --max-deviation " << options.blunt.refined_max_deviation
         << ": neither smoothing, splitting or remeshing the surface first nor another "
            "orientation gave closer blocks; ";
  }
  text << "--no-blunt refuses such a model instead";
  return text.str();
}

std::string simplify_warning(const Decomposition& d, const DecomposeOptions& options) {
  if (d.simplify_trials.empty() || d.simplify_trials[d.chosen_simplify_trial].iterations == 0) {
    return {};
  }
  const SimplifyTrial& kept = d.simplify_trials[d.chosen_simplify_trial];
  const SimplifyTrial& as_is = d.simplify_trials.front();
  const Deviation& deviation = d.faithfulness->deviation;
  std::ostringstream text;
  text << "--simplify: the blocks are those of the surface smoothed at scale " << kept.scale << " ("
       << kept.iterations << " Taubin iterations), " << kept.blocks << " blocks against ";
  if (as_is.completed) {
    text << as_is.blocks << (as_is.valid ? "" : " invalid") << " of the input as it is";
  } else {
    text << "none of the input as it is (refused)";
  }
  text << "; the details were restored where the blocks allow, and their surface (restored.obj) "
          "deviates from the input by up to "
       << deviation.max_relative * deviation.diagonal * millimetres_per_unit(options.unit)
       << " mm (" << deviation.max_relative << " of the diagonal, mean " << deviation.mean_relative
       << "; decomposition.json: simplify_trials, faithfulness)";
  return text.str();
}

std::string simplify_hint(const Decomposition& d, const DecomposeOptions& options) {
  if (smoothed_by_request(d, options)) return {};
  double total = 0.0;
  for (const Block& b : d.blocks.blocks) total += b.volume;
  const auto tiny = std::count_if(d.blocks.blocks.begin(), d.blocks.blocks.end(),
                                  [&](const Block& b) { return b.volume < tiny_block * total; });
  if (static_cast<std::size_t>(tiny) <= listed_warnings) return {};
  std::ostringstream text;
  text << tiny << " of the " << d.blocks.blocks.size() << " blocks hold under " << tiny_block * 100
       << " % of the volume each, as the details of a scan make them: --simplify 0.02 also "
          "decomposes smoothed copies, restores the details where the blocks allow and keeps "
          "fewer blocks whose surface stays within 2 % of the diagonal of the input, when it "
          "finds them (docs/smooth.md, \"Simplifying\")";
  return text.str();
}

Decomposition decompose_to_folder(const Mesh& mesh, const std::string& input_label,
                                  const fs::path& outdir, const DecomposeOptions& options,
                                  const Progress& progress, WorkCounter* counter,
                                  const Mesh* smoothed) {
  return decompose_and_write(mesh, input_label, outdir, options, progress, counter, {}, smoothed);
}

Decomposition decompose_file(const fs::path& input, const fs::path& outdir,
                             const DecomposeOptions& options, const Progress& progress,
                             WorkCounter* counter, const fs::path& smooth_mesh,
                             const LoadOptions& load) {
  if (smooth_mesh.empty()) {
    const LoadedMesh loaded = load_solid(input, load);
    Decomposition d = decompose_and_write(loaded.mesh, input.string(), outdir, options, progress,
                                          counter, {input}, nullptr, loaded.report);
    for (std::string note : {union_note(loaded), hole_note(loaded), scan_note(loaded)}) {
      if (!note.empty()) d.warnings.insert(d.warnings.begin(), std::move(note));
    }
    return d;
  }
  // A smoothed copy must keep the input's faces: neither is united nor filled then.
  const LoadOptions as_they_are{.repair = load.repair, .unite_parts = false, .fill_holes = false};
  const LoadedMesh loaded = load_solid(input, as_they_are);
  const LoadedMesh smoothed = load_solid(smooth_mesh, as_they_are);
  if (!same_connectivity(loaded.mesh, smoothed.mesh)) {
    throw InputError("--smooth-mesh '" + smooth_mesh.string() + "' has " +
                     std::to_string(smoothed.mesh.vertices.size()) + " vertices and " +
                     std::to_string(smoothed.mesh.faces.size()) + " faces, the input '" +
                     input.string() + "' " + std::to_string(loaded.mesh.vertices.size()) +
                     " vertices and " + std::to_string(loaded.mesh.faces.size()) + " faces" +
                     (smoothed.mesh.faces.size() == loaded.mesh.faces.size()
                          ? " (as many, but different faces)"
                          : "") +
                     ": it must be the input with its vertices moved (same vertices in the same "
                     "order, same faces); smooth this input, or use --smooth ITER instead");
  }
  return decompose_and_write(loaded.mesh, input.string(), outdir, options, progress, counter,
                             {input, smooth_mesh}, &smoothed.mesh, loaded.report);
}

}  // namespace hfb
