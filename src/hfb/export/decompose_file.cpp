#include "hfb/export/decompose_file.hpp"

#include <chrono>

#include "hfb/core/error.hpp"
#include "hfb/export/decomposition_writer.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/smooth/laplacian.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

Decomposition decompose_and_write(const Mesh& mesh, const std::string& input_label,
                                  const fs::path& outdir, const DecomposeOptions& options,
                                  const Progress& progress, WorkCounter* counter,
                                  const std::vector<fs::path>& protected_inputs,
                                  const Mesh* smoothed) {
  Decomposition d = decompose(mesh, options, progress, counter, smoothed);
  if (options.stop_after_boxes) {
    write_candidate_boxes(d, outdir, protected_inputs);
  } else {
    const auto start = std::chrono::steady_clock::now();
    if (progress) progress("export", "", 0.0);
    d.warnings = write_decomposition(d, options, input_label, outdir, protected_inputs);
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

}  // namespace

Decomposition decompose_to_folder(const Mesh& mesh, const std::string& input_label,
                                  const fs::path& outdir, const DecomposeOptions& options,
                                  const Progress& progress, WorkCounter* counter,
                                  const Mesh* smoothed) {
  return decompose_and_write(mesh, input_label, outdir, options, progress, counter, {}, smoothed);
}

Decomposition decompose_file(const fs::path& input, const fs::path& outdir,
                             const DecomposeOptions& options, const Progress& progress,
                             WorkCounter* counter, const fs::path& smooth_mesh) {
  const LoadedMesh loaded = load_solid(input);
  if (smooth_mesh.empty()) {
    return decompose_and_write(loaded.mesh, input.string(), outdir, options, progress, counter,
                               {input}, nullptr);
  }
  const LoadedMesh smoothed = load_solid(smooth_mesh);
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
                             {input, smooth_mesh}, &smoothed.mesh);
}

}  // namespace hfb
