// hfblocks demo [-o DIR]: decomposes a built-in model and writes everything under DIR.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "hfb/core/error.hpp"
#include "hfb/core/staged_output.hpp"
#include "hfb/export/decompose_file.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/shapes/registry.hpp"

#include "commands.hpp"

namespace fs = std::filesystem;

namespace hfb::cli {
namespace {

struct DemoArguments {
  std::string outdir = "out/demo";
  std::string model = "spiky-cube";
};

void print_stage(const std::string& stage, const std::string& message, double seconds) {
  if (!message.empty())
    std::fprintf(stderr, "%-9s %7.2f s  %s\n", stage.c_str(), seconds, message.c_str());
}

void run_demo(const DemoArguments& args, int& exit_status) {
  const Mesh model = shapes::generate_shape(args.model, {});
  const fs::path outdir = args.outdir;
  const fs::path model_file = outdir / "model.obj";
  const Decomposition d =
      decompose_to_folder(model, model_file.string(), outdir, DecomposeOptions{}, print_stage);
  // The model goes beside its decomposition, so that `hfblocks validate` can be tried on it.
  StagedFile staged(model_file);
  write_mesh(model, staged.path());
  staged.commit();
  std::cout << "demo: the built-in " << args.model << " (" << model.faces.size()
            << " faces, written to " << model_file.string() << ") in " << d.blocks.blocks.size()
            << " blocks, written to " << outdir.string() << '\n';
  if (!d.validation->valid) {
    std::cout << to_text(*d.validation);
    exit_status = static_cast<int>(ExitCode::invalid_result);
    return;
  }
  exit_status = 0;
}

void add_demo_command(CLI::App& root, int& exit_status) {
  CLI::App* command = root.add_subcommand(
      "demo",
      "Decompose a built-in model (a shape of `hfblocks generate`, the paper's spiky cube by "
      "default), write the decomposition to DIR and the model to DIR/model.obj.");
  auto args = std::make_shared<DemoArguments>();
  command->add_option("-o,--output", args->outdir, "Output folder")->default_str("out/demo");
  command->add_option("--model", args->model, "Built-in shape (see hfblocks generate --list)")
      ->default_str("spiky-cube");
  command->callback([args, &exit_status] { run_demo(*args, exit_status); });
}

const bool registered = register_command(50, add_demo_command);

}  // namespace
}  // namespace hfb::cli
