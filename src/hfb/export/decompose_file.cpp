#include "hfb/export/decompose_file.hpp"

#include <chrono>

#include "hfb/export/decomposition_writer.hpp"
#include "hfb/mesh/load.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

Decomposition decompose_and_write(const Mesh& mesh, const std::string& input_label,
                                  const fs::path& outdir, const DecomposeOptions& options,
                                  const Progress& progress, WorkCounter* counter,
                                  const std::vector<fs::path>& protected_inputs) {
  Decomposition d = decompose(mesh, options, progress, counter);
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
                                  const Progress& progress, WorkCounter* counter) {
  return decompose_and_write(mesh, input_label, outdir, options, progress, counter, {});
}

Decomposition decompose_file(const fs::path& input, const fs::path& outdir,
                             const DecomposeOptions& options, const Progress& progress,
                             WorkCounter* counter) {
  const LoadedMesh loaded = load_solid(input);
  return decompose_and_write(loaded.mesh, input.string(), outdir, options, progress, counter,
                             {input});
}

}  // namespace hfb
