// Noise displacement: high-frequency detail on any shape, for the smoothing tests.
#include "hfb/core/random.hpp"
#include "hfb/shapes/option_checks.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb::shapes {

using detail::require;

Mesh add_noise(const Mesh& mesh, const NoiseOptions& o) {
  require(o.amplitude >= 0.0 && o.amplitude <= 0.3, "noise", "amplitude", o.amplitude,
          "in [0, 0.3] (a fraction of the mean edge length)");
  std::vector<Vec3> normals(mesh.vertices.size(), Vec3::Zero());
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Vec3 n = area_vector(mesh, f);
    for (int v : mesh.faces[f]) normals[v] += n;
  }
  const double scale = o.amplitude * mean_edge_length(mesh);
  SplitMix64 rng(o.seed);
  Mesh noisy = mesh;
  for (std::size_t v = 0; v < noisy.vertices.size(); ++v) {
    const double u = 2.0 * rng.uniform() - 1.0;
    if (normals[v].norm() > 0.0) noisy.vertices[v] += scale * u * normals[v].normalized();
  }
  return noisy;
}

Mesh noisy_sphere(const NoisySphereOptions& o) {
  return add_noise(sphere({o.radius, o.subdivisions}), {o.amplitude, o.seed});
}

}  // namespace hfb::shapes
