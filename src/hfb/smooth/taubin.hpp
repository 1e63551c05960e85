// Optional stage after orient (paper 4.5, "faithfulness vs complexity"): Taubin's lambda|mu
// low-pass filter (Taubin 1995) removes the high-frequency details that make a detailed model
// need many blocks. The decomposition is computed on the filtered copy and the details are
// restored afterwards (restore/restore.hpp). docs/smooth.md.
#pragma once

#include "hfb/mesh/mesh.hpp"

namespace hfb {

struct SmoothOptions {
  /// lambda|mu pairs of steps; [0, 10000], default 0 (no smoothing). Dozens remove the noise
  /// of a scan, hundreds flatten small features.
  int iterations = 0;
  /// Shrinking step towards the neighbours' mean: v += lambda (mean - v). (0, 1), default 0.5.
  double lambda = 0.5;
  /// Inflating step, negative with |mu| > lambda, so that low frequencies keep their size.
  /// (-1, -lambda), default -0.53 (pass-band frequency 1/lambda + 1/mu = 0.11).
  double mu = -0.53;
};

/// Throws UsageError naming the first option outside its range.
void check_options(const SmoothOptions& options);

/// The mesh with the same faces and filtered vertex positions (uniform neighbour weights).
Mesh taubin_smooth(const Mesh& mesh, const SmoothOptions& options);

}  // namespace hfb
