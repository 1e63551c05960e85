#include "hfb/smooth/taubin.hpp"

#include <string>

#include "hfb/core/error.hpp"
#include "hfb/smooth/laplacian.hpp"

namespace hfb {
void check_options(const SmoothOptions& options) {
  if (options.iterations < 0 || options.iterations > 10000) {
    throw UsageError("smooth: iterations = " + std::to_string(options.iterations) +
                     " is outside [0, 10000]");
  }
  if (!(options.lambda > 0.0 && options.lambda < 1.0)) {
    throw UsageError("smooth: lambda = " + std::to_string(options.lambda) + " is outside (0, 1)");
  }
  if (!(options.mu > -1.0 && options.mu < -options.lambda)) {
    throw UsageError("smooth: mu = " + std::to_string(options.mu) +
                     " is outside (-1, -lambda): it must be negative and larger in size than "
                     "lambda, or the filter shrinks the model");
  }
}

Mesh taubin_smooth(const Mesh& mesh, const SmoothOptions& options) {
  check_options(options);
  const std::vector<std::vector<int>> neighbours = vertex_neighbours(mesh);
  Mesh smoothed = mesh;
  for (int i = 0; i < options.iterations; ++i) {
    umbrella_step(neighbours, options.lambda, smoothed.vertices);
    umbrella_step(neighbours, options.mu, smoothed.vertices);
  }
  return smoothed;
}

}  // namespace hfb
