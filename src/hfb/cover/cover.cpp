#include "hfb/cover/cover.hpp"

#include <algorithm>

namespace hfb {

SetCoverProblem covering_problem(const Candidates& candidates) {
  const Mesh& mesh = candidates.mesh;
  SetCoverProblem problem;
  problem.element_count = static_cast<int>(mesh.faces.size());
  problem.sets = candidates.covered_faces;
  std::vector<double> area(mesh.faces.size());
  double total_area = 0.0;
  for (int f = 0; f < problem.element_count; ++f) {
    area[f] = face_area(mesh, f);
    total_area += area[f];
  }
  for (const std::vector<int>& faces : problem.sets) {
    double covered = 0.0;
    for (int f : faces) covered += area[f];
    problem.preference.push_back(total_area > 0.0 ? std::min(covered / total_area, 1.0) : 0.0);
  }
  return problem;
}

CoverResult cover_candidates(const Candidates& candidates, const CoverOptions& options) {
  return choose_cover(covering_problem(candidates), options);
}

}  // namespace hfb
