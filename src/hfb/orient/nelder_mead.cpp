#include "hfb/orient/nelder_mead.hpp"

#include <algorithm>
#include <array>

namespace hfb {
namespace {

struct Vertex {
  Eigen::Vector3d point;
  double value = 0.0;
};

using Simplex = std::array<Vertex, 4>;

/// Largest max-norm distance of a vertex from the best one (simplex sorted).
double simplex_size(const Simplex& simplex) {
  double size = 0.0;
  for (std::size_t i = 1; i < simplex.size(); ++i) {
    size = std::max(size, (simplex[i].point - simplex[0].point).cwiseAbs().maxCoeff());
  }
  return size;
}

}  // namespace

NelderMeadResult nelder_mead(const std::function<double(const Eigen::Vector3d&)>& f,
                             const Eigen::Vector3d& start, double step, double tolerance,
                             int max_evaluations) {
  int evaluations = 0;
  const auto vertex = [&](const Eigen::Vector3d& p) {
    ++evaluations;
    return Vertex{p, f(p)};
  };
  Simplex simplex;
  simplex[0] = vertex(start);
  for (int k = 0; k < 3; ++k) simplex[k + 1] = vertex(start + step * Eigen::Vector3d::Unit(k));
  const auto by_value = [](const Vertex& a, const Vertex& b) { return a.value < b.value; };

  while (true) {
    std::stable_sort(simplex.begin(), simplex.end(), by_value);
    if (simplex_size(simplex) <= tolerance || evaluations >= max_evaluations) break;
    Vertex& worst = simplex[3];
    const Eigen::Vector3d centroid = (simplex[0].point + simplex[1].point + simplex[2].point) / 3;
    const Vertex reflected = vertex(centroid + (centroid - worst.point));
    if (reflected.value < simplex[0].value) {
      const Vertex expanded = vertex(centroid + 2.0 * (centroid - worst.point));
      worst = expanded.value < reflected.value ? expanded : reflected;
    } else if (reflected.value < simplex[2].value) {
      worst = reflected;
    } else {
      const bool outside = reflected.value < worst.value;
      const Vertex contracted =
          vertex(centroid + 0.5 * ((outside ? reflected.point : worst.point) - centroid));
      if (contracted.value < (outside ? reflected.value : worst.value)) {
        worst = contracted;
      } else {
        for (std::size_t i = 1; i < simplex.size(); ++i) {
          simplex[i] = vertex(simplex[0].point + 0.5 * (simplex[i].point - simplex[0].point));
        }
      }
    }
  }
  return {simplex[0].point, simplex[0].value, evaluations};
}

}  // namespace hfb
