#include "hfb/cover/cover.hpp"

#include <algorithm>
#include <sstream>

#include "hfb/core/error.hpp"

namespace hfb {
namespace {

// The growth stage guarantees coverage; say so in terms of faces when it did not.
void check_every_face_covered(const Candidates& candidates) {
  std::vector<char> covered(candidates.mesh.faces.size(), 0);
  for (const std::vector<int>& faces : candidates.covered_faces) {
    for (int f : faces) covered[f] = 1;
  }
  const auto first = std::find(covered.begin(), covered.end(), 0);
  if (first == covered.end()) return;
  std::ostringstream message;
  message << "minimal covering: face " << (first - covered.begin()) << " (of " << covered.size()
          << ") lies in none of the " << candidates.boxes.size() << " candidate boxes, and "
          << std::count(first + 1, covered.end(), 0)
          << " more faces are uncovered; the growth stage must cover every face (this is a "
             "bug there, please report it)";
  throw SolverError(message.str());
}

}  // namespace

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
  check_every_face_covered(candidates);
  return choose_cover(covering_problem(candidates), options);
}

}  // namespace hfb
