// What the benchmark programs share.
#pragma once

#include <cstdio>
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

}  // namespace hfb::bench
