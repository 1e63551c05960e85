// The minimal covering applied to the candidate boxes of the growth stage (paper 4.2.2): the
// fewest boxes that together cover every triangle, preferring larger boxes at equal count.
#pragma once

#include "hfb/cover/set_cover.hpp"
#include "hfb/grow/grow.hpp"

namespace hfb {

/// The covering instance of the candidates: elements are the faces of candidates.mesh, set i
/// is candidates.covered_faces[i], and its preference is the fraction of the surface area it
/// covers (so that at equal count the cover with the most covered area wins).
SetCoverProblem covering_problem(const Candidates& candidates);

/// choose_cover on covering_problem(candidates); CoverResult::chosen indexes candidates.boxes.
/// Throws SolverError when some face lies in no candidate box (a bug in the growth stage).
CoverResult cover_candidates(const Candidates& candidates, const CoverOptions& options = {});

}  // namespace hfb
