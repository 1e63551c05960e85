// What the benchmark programs share.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "hfb/core/error.hpp"
#include "hfb/mesh/load.hpp"

namespace hfb::bench {

/// The model as hfblocks reads it (harmless defects fixed); nullopt, with the reason on
/// standard error, when unusable.
inline std::optional<Mesh> read_model(const std::filesystem::path& path) {
  try {
    return load_solid(path).mesh;
  } catch (const InputError& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return std::nullopt;
  }
}

/// The shared models folder: `argument` when given, else $HFB_MODELS_DIR, else ../shared/models
/// next to the repository; nullopt when that is no folder.
inline std::optional<std::filesystem::path> models_dir(const char* argument) {
  std::filesystem::path dir;
  if (argument != nullptr) {
    dir = argument;
  } else if (const char* env = std::getenv("HFB_MODELS_DIR")) {
    dir = env;
  } else {
    dir = std::filesystem::path(HFB_SOURCE_DIR).parent_path() / "shared" / "models";
  }
  if (std::filesystem::is_directory(dir)) return dir;
  return std::nullopt;
}

}  // namespace hfb::bench
