#include "hfb/export/decompose_file.hpp"

#include "hfb/core/error.hpp"
#include "hfb/export/decomposition_writer.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/smooth/laplacian.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

Decomposition decompose_and_write(const Mesh& mesh, const std::string& input_label,
                                  const fs::path& outdir, const DecomposeOptions& options,
                                  const Progress& progress,
                                  const std::vector<fs::path>& protected_inputs,
                                  const Mesh* smoothed) {
  Decomposition d = decompose(mesh, options, progress, smoothed);
  if (options.stop_after_boxes) {
    write_candidate_boxes(d, outdir, protected_inputs);
  } else {
    write_decomposition(d, options, input_label, outdir, protected_inputs);
  }
  return d;
}

}  // namespace

Decomposition decompose_to_folder(const Mesh& mesh, const std::string& input_label,
                                  const fs::path& outdir, const DecomposeOptions& options,
                                  const Progress& progress, const Mesh* smoothed) {
  return decompose_and_write(mesh, input_label, outdir, options, progress, {}, smoothed);
}

Decomposition decompose_file(const fs::path& input, const fs::path& outdir,
                             const DecomposeOptions& options, const Progress& progress,
                             const fs::path& smooth_mesh) {
  const LoadedMesh loaded = load_solid(input);
  if (smooth_mesh.empty()) {
    return decompose_and_write(loaded.mesh, input.string(), outdir, options, progress, {input},
                               nullptr);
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
  return decompose_and_write(loaded.mesh, input.string(), outdir, options, progress,
                             {input, smooth_mesh}, &smoothed.mesh);
}

}  // namespace hfb
