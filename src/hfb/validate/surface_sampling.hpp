// Deterministic surface samples for the coverage and containment checks (internal to the
// validator): every referenced vertex, every face centroid and random area-weighted points.
#pragma once

#include <vector>

#include "hfb/mesh/mesh.hpp"
#include "hfb/validate/checks.hpp"

namespace hfb::validate_detail {

struct SurfaceSamples {
  std::vector<Vec3> points;
  /// For each face, the indices into `points` of its samples (its vertices, its centroid and
  /// the random points that fell on it).
  std::vector<std::vector<int>> samples_of_face;
};

SurfaceSamples sample_surface(const Mesh& mesh, const SurfaceSampling& sampling);

/// Per-face aggregate of a sampled quantity: a face's share is the fraction of its samples
/// that fail, weighted by its area.
struct SampleSummary {
  int samples = 0;
  int failing_samples = 0;
  double failing_area = 0.0;
  double total_area = 0.0;
  double max_value = 0.0;
  double area_weighted_mean = 0.0;
};

/// Summarises `values` (one per sample, >= 0) and `failing` (one per sample) over `mesh`.
SampleSummary summarise(const Mesh& mesh, const SurfaceSamples& samples,
                        const std::vector<double>& values, const std::vector<char>& failing);

}  // namespace hfb::validate_detail
