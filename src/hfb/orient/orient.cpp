#include "hfb/orient/orient.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <string>

#include <tbb/parallel_for.h>

#include "hfb/core/error.hpp"
#include "hfb/orient/normal_set.hpp"
#include "hfb/orient/refine.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/orient/search.hpp"

namespace hfb {
namespace {

constexpr double degrees_to_radians = std::numbers::pi / 180.0;

std::string short_number(double value) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%g", value);
  return buffer.data();
}

/// Throws UsageError unless lo <= value <= hi (lo < value when lo_open).
void require_range(const char* name, double value, double lo, double hi, bool lo_open = false) {
  if (value >= lo && value <= hi && !(lo_open && value == lo)) return;
  throw UsageError("orientation option " + std::string(name) + " = " + short_number(value) +
                   " is outside its range " + (lo_open ? "(" : "[") + short_number(lo) + ", " +
                   short_number(hi) + "]");
}

void validate(const OrientOptions& o) {
  require_range("direction_samples", o.direction_samples, 1, 1000000);
  require_range("twist_samples", o.twist_samples, 1, 3600);
  require_range("search_bins_per_edge", o.search_bins_per_edge, 1, 1024);
  require_range("refinement_starts", o.refinement_starts, 1, 10000);
  require_range("local_bins_per_edge", o.local_bins_per_edge, 0, 1024);
  require_range("initial_step_degrees", o.initial_step_degrees, 0.0, 45.0, true);
  require_range("polish_step_degrees", o.polish_step_degrees, 0.0, 45.0, true);
  require_range("tolerance_degrees", o.tolerance_degrees, 0.0, 1.0, true);
  require_range("max_evaluations", o.max_evaluations, 10, 1000000);
  require_range("snap_degrees", o.snap_degrees, 0.0, 45.0);
  require_range("candidate_count", o.candidate_count, 1, o.refinement_starts + 1);
  require_range("min_separation_degrees", o.min_separation_degrees, 0.0, 60.0);
  require_range("identity_tolerance", o.identity_tolerance, 0.0, 1.0);
}

bool near_any(const Eigen::Matrix3d& rotation, const std::vector<Orientation>& chosen,
              double separation) {
  return std::any_of(chosen.begin(), chosen.end(), [&](const Orientation& other) {
    return angle_modulo_cube(rotation, other.rotation) < separation;
  });
}

/// The best `count` pairwise distinct minima (stable order on ties), as indices, plus
/// `always` (the refinement from the input's frame) when it is not among them.
std::vector<std::size_t> to_polish(const std::vector<LocalMinimum>& minima, int count,
                                   std::size_t always, double separation) {
  std::vector<std::size_t> order(minima.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return minima[a].objective < minima[b].objective;
  });
  std::vector<std::size_t> selected;
  std::vector<Orientation> chosen;
  for (std::size_t i : order) {
    if (static_cast<int>(selected.size()) == count) break;
    if (near_any(minima[i].rotation, chosen, separation)) continue;
    selected.push_back(i);
    chosen.push_back({minima[i].rotation, minima[i].objective});
  }
  if (std::find(selected.begin(), selected.end(), always) == selected.end()) {
    selected.push_back(always);
  }
  return selected;
}

/// Final refinement on the exact objective, then snapping onto the axes; returned as the
/// equivalent rotation closest to the identity.
Orientation polish(const NormalSet& normals, const Eigen::Matrix3d& start, const OrientOptions& o,
                   int& evaluations) {
  const LocalMinimum m = local_minimum(normals, start, o.polish_step_degrees * degrees_to_radians,
                                       o.tolerance_degrees * degrees_to_radians, o.max_evaluations);
  evaluations = m.evaluations;
  Orientation best{m.rotation, m.objective};
  if (o.snap_degrees > 0.0) {
    for (const double fraction : {1.0, 0.1, 0.01}) {
      const Eigen::Matrix3d snapped =
          snap_to_axes(normals, best.rotation, fraction * o.snap_degrees * degrees_to_radians);
      const double objective = alignment_objective(normals, snapped);
      if (objective < best.objective) best = {snapped, objective};
    }
  }
  const Eigen::Matrix3d canonical = closest_to_identity(best.rotation);
  return {canonical, alignment_objective(normals, canonical)};
}

/// Ranked, pairwise distinct candidates; the identity first when it is as good as the best.
std::vector<Orientation> select_candidates(std::vector<Orientation> minima, double before,
                                           const OrientOptions& o, double separation) {
  const Orientation identity{Eigen::Matrix3d::Identity(), before};
  const auto as_good = [&](double value) { return before <= value * (1.0 + o.identity_tolerance); };
  for (Orientation& m : minima) {
    if (as_good(m.objective) && angle_modulo_cube(m.rotation, identity.rotation) < separation) {
      m = identity;
    }
  }
  std::stable_sort(minima.begin(), minima.end(), [](const Orientation& a, const Orientation& b) {
    return a.objective < b.objective;
  });
  if (as_good(minima.front().objective)) minima.insert(minima.begin(), identity);
  std::vector<Orientation> selected;
  for (const Orientation& m : minima) {
    if (static_cast<int>(selected.size()) == o.candidate_count) break;
    // A zero separation still merges exact repeats (the identity found twice, for instance).
    if (!near_any(m.rotation, selected, std::max(separation, 1e-12))) selected.push_back(m);
  }
  return selected;
}

}  // namespace

OrientationResult orient(const Mesh& mesh, const OrientOptions& options) {
  validate(options);
  const NormalSet normals = face_normals(mesh);
  const double separation = options.min_separation_degrees * degrees_to_radians;

  const SearchGrid grid{options.direction_samples, options.twist_samples};
  std::vector<Eigen::Matrix3d> starts = best_distinct_samples(
      search_objectives(binned_normals(normals, options.search_bins_per_edge), grid), grid,
      options.refinement_starts, separation);
  starts.push_back(Eigen::Matrix3d::Identity());

  const NormalSet local = options.local_bins_per_edge > 0
                              ? binned_normals(normals, options.local_bins_per_edge)
                              : normals;
  std::vector<LocalMinimum> minima(starts.size());
  tbb::parallel_for(std::size_t{0}, starts.size(), [&](std::size_t i) {
    minima[i] =
        local_minimum(local, starts[i], options.initial_step_degrees * degrees_to_radians,
                      options.tolerance_degrees * degrees_to_radians, options.max_evaluations);
  });

  const std::vector<std::size_t> chosen =
      to_polish(minima, options.candidate_count, starts.size() - 1, separation);
  std::vector<Orientation> polished(chosen.size());
  std::vector<int> exact_evaluations(chosen.size(), 0);
  tbb::parallel_for(std::size_t{0}, chosen.size(), [&](std::size_t j) {
    polished[j] = polish(normals, minima[chosen[j]].rotation, options, exact_evaluations[j]);
  });

  OrientationResult result;
  result.objective_before = alignment_objective(normals, Eigen::Matrix3d::Identity());
  result.candidates =
      select_candidates(std::move(polished), result.objective_before, options, separation);
  result.rotation = result.candidates.front().rotation;
  result.objective_after = result.candidates.front().objective;
  for (const LocalMinimum& m : minima) result.binned_evaluations += m.evaluations;
  result.exact_evaluations = std::accumulate(exact_evaluations.begin(), exact_evaluations.end(), 0);
  return result;
}

double alignment_objective(const Mesh& mesh, const Eigen::Matrix3d& rotation) {
  return alignment_objective(face_normals(mesh), rotation);
}

}  // namespace hfb
