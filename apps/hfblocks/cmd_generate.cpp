// hfblocks generate: writes one of the procedural test shapes (src/hfb/shapes/).
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hfb/core/error.hpp"
#include "hfb/core/staged_output.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/shapes/registry.hpp"

#include "commands.hpp"

namespace fs = std::filesystem;

namespace hfb::cli {
namespace {

struct GenerateArguments {
  bool list = false;
  std::string shape;
  std::vector<std::string> parameters;  // "key=value"
  fs::path output;
};

std::map<std::string, std::string> parse_parameters(const std::vector<std::string>& items) {
  std::map<std::string, std::string> parameters;
  for (const std::string& item : items) {
    const auto equals = item.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw UsageError("--param '" + item + "' is not of the form key=value");
    }
    const std::string key = item.substr(0, equals);
    if (!parameters.emplace(key, item.substr(equals + 1)).second) {
      throw UsageError("--param " + key + " is given twice");
    }
  }
  return parameters;
}

void print_shapes(std::ostream& out) {
  for (const shapes::ShapeInfo& shape : shapes::list_shapes()) {
    out << shape.name << ": " << shape.description << '\n';
    for (const shapes::ShapeParameter& p : shape.parameters) {
      out << "  " << p.name << " (default " << p.default_value << "): " << p.description << '\n';
    }
  }
}

void run_generate(const GenerateArguments& args) {
  if (args.list) {
    print_shapes(std::cout);
    return;
  }
  if (args.shape.empty())
    throw UsageError("generate: name a shape (hfblocks generate --list shows them)");
  if (args.output.empty()) throw UsageError("generate: give the output file with -o FILE.obj");
  if (!is_mesh_format(args.output)) {
    throw UsageError("generate: cannot write '" + args.output.string() +
                     "': the format follows the extension: .obj, .off, .stl or .ply");
  }
  const Mesh mesh = shapes::generate_shape(args.shape, parse_parameters(args.parameters));
  StagedFile staged(args.output);
  write_mesh(mesh, staged.path());
  staged.commit();
  std::cout << "wrote " << args.output.string() << ": " << args.shape << ", "
            << mesh.vertices.size() << " vertices, " << mesh.faces.size() << " faces\n";
}

void add_generate_command(CLI::App& root, int& exit_status) {
  auto args = std::make_shared<GenerateArguments>();
  CLI::App* command = root.add_subcommand(
      "generate",
      "Write a procedural test shape (closed, outward oriented triangle mesh; sizes in model "
      "units). --list shows the shapes and their parameters.");
  command->add_flag("--list", args->list, "List the shapes and their parameters, then exit");
  command->add_option("name", args->shape, "Shape to generate, e.g. box, torus, spiky-cube");
  command
      ->add_option("-p,--param", args->parameters,
                   "Shape parameter as key=value (repeat for several); others keep their defaults")
      ->allow_extra_args(false);
  command->add_option("-o,--output", args->output, "Output mesh file (.obj, .off, .stl or .ply)");
  command->callback([args, &exit_status] {
    run_generate(*args);
    exit_status = 0;
  });
}

const bool registered = register_command(20, add_generate_command);

}  // namespace
}  // namespace hfb::cli
