#include "hfb/grow/grow.hpp"

#include <algorithm>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include <tbb/parallel_for.h>

#include "hfb/core/error.hpp"
#include "hfb/core/random.hpp"
#include "hfb/grow/coverage.hpp"
#include "hfb/grow/patches.hpp"
#include "hfb/grow/refine.hpp"
#include "hfb/mesh/facing.hpp"

namespace hfb {
namespace {

Corners corners_of(const Mesh& mesh, int f) {
  const Triangle& t = mesh.faces[f];
  return {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
}

// Directions a box containing face f may be milled along, nearest axis first: those the
// face points along, then those it is parallel to.
std::vector<Direction> facing_directions(const Mesh& mesh, int f) {
  std::vector<Direction> directions;
  for (Direction d : all_directions) {
    if (facing_sign(mesh, f, d) >= 0) directions.push_back(d);
  }
  const Vec3 n = face_normal(mesh, f);
  std::stable_sort(directions.begin(), directions.end(), [&](Direction a, Direction b) {
    return n[axis_of(a)] * sign_of(a) > n[axis_of(b)] * sign_of(b);
  });
  return directions;
}

struct Seed {
  int face;
  Direction direction;
  Box box;
};

// The face's bounding box, if valid for d. A face lying in an axis plane has a flat box, which
// is thickened on the face's material side so that the block carries the face; when even the
// thinnest such box is invalid, no box milled along d can cover the face.
std::optional<Box> seed_box(const Mesh& mesh, int f, const ObstacleSet& obstacles,
                            double min_step) {
  Box box = face_box(mesh, f);
  if (obstacles.meets_open_box(box)) return std::nullopt;
  for (int axis = 0; axis < 3; ++axis) {
    if (box.lo[axis] != box.hi[axis]) continue;
    const int outward = facing_sign(mesh, f, make_direction(axis, +1)) > 0 ? +1 : -1;
    double& face = outward > 0 ? box.lo[axis] : box.hi[axis];
    const double start = face;
    face = obstacles.advance_limit(box, axis, -outward, start - outward * min_step);
    if (face == start) return std::nullopt;
  }
  return box;
}

// What a seed must satisfy: no obstacle inside, within the size limits.
struct SeedRules {
  const ObstacleSets& obstacles;
  const SizeLimits& limits;
  double min_step;  // model units
  /// When given, seeds are moved off the planes of the contacts that would pinch them
  /// (clear_pinches), so that the boxes grown from them are not pinched there either.
  const ConcaveContacts* contacts = nullptr;
};

// The valid seeds of face f, nearest axis first.
std::vector<Seed> face_seeds(const Mesh& mesh, int f, const SeedRules& rules) {
  std::vector<Seed> seeds;
  for (Direction d : facing_directions(mesh, f)) {
    const ObstacleSet& obstacles = rules.obstacles[static_cast<int>(d)];
    auto box = seed_box(mesh, f, obstacles, rules.min_step);
    if (!box || !rules.limits.admits(*box, d)) continue;
    if (rules.contacts) {
      *box = clear_pinches(*box, d, *rules.contacts, obstacles, rules.limits,
                           contact_clearance * rules.limits.domain.diagonal());
    }
    seeds.push_back({f, d, *box});
  }
  return seeds;
}

std::vector<int> faces_without_seed(const Mesh& mesh, const SeedRules& rules) {
  std::vector<char> missing(mesh.faces.size(), 0);
  tbb::parallel_for(0, static_cast<int>(mesh.faces.size()),
                    [&](int f) { missing[f] = face_seeds(mesh, f, rules).empty(); });
  std::vector<int> faces;
  for (int f = 0; f < static_cast<int>(missing.size()); ++f) {
    if (missing[f]) faces.push_back(f);
  }
  return faces;
}

// How many of `faces` have a valid seed once faces may overhang by `angle` degrees.
int seeded_with_overhang(const Mesh& mesh, const std::vector<int>& faces, double angle,
                         const SizeLimits& limits, const std::vector<Vec3>& deep_points,
                         double min_step) {
  const ObstacleSets obstacles = build_obstacle_sets(mesh, angle, deep_points);
  const SeedRules rules{obstacles, limits, min_step};
  return static_cast<int>(std::count_if(
      faces.begin(), faces.end(), [&](int f) { return !face_seeds(mesh, f, rules).empty(); }));
}

// Overhang (degrees) that holds every wall rounding tilted off an axis (~1e-14 degrees) and
// no real fold: the faces only it seeds are such walls.
constexpr double rounding_overhang_degrees = 1e-6;

// Which of `faces` (none with a valid seed) a rounding-scale overhang seeds: walls meant to lie
// along an axis that rounding tilted, as in a model turned in floating point. None when the
// options allow that overhang already.
int leaning_faces(const Mesh& mesh, const std::vector<int>& faces, const GrowOptions& options,
                  const SizeLimits& limits, const std::vector<Vec3>& deep_points) {
  if (options.overhang_degrees >= rounding_overhang_degrees) return 0;
  return seeded_with_overhang(mesh, faces, rounding_overhang_degrees, limits, deep_points,
                              options.exact.min_step);
}

// The least of a few overhang angles (degrees) beyond options.overhang_degrees at which every
// face of `faces` has a valid seed, if any: what the message can offer besides smoothing.
std::optional<double> overhang_that_seeds(const Mesh& mesh, const std::vector<int>& faces,
                                          const GrowOptions& options, const SizeLimits& limits,
                                          const std::vector<Vec3>& deep_points) {
  for (const double angle : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 45.0}) {
    if (angle <= options.overhang_degrees) continue;
    if (seeded_with_overhang(mesh, faces, angle, limits, deep_points, options.exact.min_step) ==
        static_cast<int>(faces.size())) {
      return angle;
    }
  }
  return std::nullopt;
}

// The error for `faces`, which no valid box covers: where they are and what to do.
UnseedableFacesError unseedable_error(const Mesh& mesh, const std::vector<int>& faces,
                                      std::optional<double> seeding_overhang, int leaning) {
  std::vector<Box> boxes;
  boxes.reserve(faces.size());
  for (int f : faces) boxes.push_back(face_box(mesh, f));
  std::ostringstream out;
  out << faces.size()
      << " triangle(s) cannot be covered by any valid box, and splitting them does not help"
      << " (a sharp edge between a face and one that overhangs it, with no milling axis that"
      << " sees both); the first " << (faces.size() > 1 ? "ones are" : "is") << " centred at";
  const std::size_t shown = std::min<std::size_t>(faces.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) {
    const Vec3 c = boxes[i].center();
    out << (i == 0           ? " "
            : i + 1 == shown ? " and "
                             : ", ")
        << "(" << c.x() << ", " << c.y() << ", " << c.z() << ")";
  }
  out << " (milling frame); smooth the model (--smooth ITER decomposes a smoothed copy and puts "
         "the details back where the blocks allow), blunt the edge, or allow an overhang angle";
  if (seeding_overhang) {
    out << " (with --overhang " << *seeding_overhang
        << " every one of them has a valid box: faces may then overhang by up to "
        << *seeding_overhang << " degrees)";
  }
  if (leaning > 0) {
    out << " (" << leaning
        << " of them lie along an axis up to rounding: walls meant to be vertical that rounding "
           "tilts, as in a model turned in floating point; --overhang 1e-6 gives them valid "
           "boxes)";
  }
  return {out.str(), std::move(boxes), leaning};
}

// Splits faces without a valid seed 1-to-4 until every face has one. Refinement helps where a
// triangle is larger than the feature it sits on; it cannot help at a sharp edge or tip whose
// sides no axis sees both of (every split keeps the problem at a smaller scale), so it stops
// as soon as a round does not reduce the number of such faces.
void refine_until_seedable(Mesh& mesh, ObstacleSets& obstacles, const GrowOptions& options,
                           const SizeLimits& limits, const std::vector<Vec3>& deep_points,
                           GrowStats& stats) {
  const double step = options.exact.min_step;
  const auto unseedable = [&](const std::vector<int>& faces) {
    return unseedable_error(mesh, faces,
                            overhang_that_seeds(mesh, faces, options, limits, deep_points),
                            leaning_faces(mesh, faces, options, limits, deep_points));
  };
  std::vector<int> missing = faces_without_seed(mesh, {obstacles, limits, step});
  while (!missing.empty()) {
    if (stats.refinement_rounds == options.max_refinement_rounds) throw unseedable(missing);
    RefineResult refined = refine_faces(mesh, missing);
    ObstacleSets refined_obstacles =
        build_obstacle_sets(refined.mesh, options.overhang_degrees, deep_points);
    std::vector<int> still_missing =
        faces_without_seed(refined.mesh, {refined_obstacles, limits, step});
    if (still_missing.size() >= missing.size()) throw unseedable(missing);
    stats.refined_faces += refined.split_faces;
    ++stats.refinement_rounds;
    mesh = std::move(refined.mesh);
    obstacles = std::move(refined_obstacles);
    missing = std::move(still_missing);
  }
}

// Seeds in a fixed random order: an even spread over the faces that does not depend on the
// mesh's face numbering.
std::vector<int> seed_order(int face_count, std::uint64_t random_seed) {
  std::vector<int> order(face_count);
  for (int f = 0; f < face_count; ++f) order[f] = f;
  SplitMix64 rng(random_seed);
  shuffle(order, rng);
  return order;
}

// The next batch: pruned, the next uncovered faces with their best direction; unpruned, the
// next faces with every valid direction.
std::vector<Seed> next_batch(const Mesh& mesh, const SeedRules& rules,
                             const std::vector<int>& order, std::size_t& cursor,
                             const std::vector<char>& covered, const GrowOptions& options) {
  std::vector<Seed> batch;
  while (cursor < order.size() && static_cast<int>(batch.size()) < options.batch_size) {
    const int f = order[cursor++];
    if (options.pruning && covered[f]) continue;
    std::vector<Seed> seeds = face_seeds(mesh, f, rules);
    assert(!seeds.empty());
    if (options.pruning) {
      batch.push_back(seeds.front());
    } else {
      batch.insert(batch.end(), seeds.begin(), seeds.end());
    }
  }
  return batch;
}

// Grows seeds into candidate boxes, in parallel; the results do not depend on the thread
// count (each box is a pure function of its seed, appended in seed order).
struct Growth {
  const Mesh& mesh;
  const ObstacleSets& obstacles;
  const SizeLimits& limits;
  const CoverageIndex& coverage;
  const GrowOptions& options;
  const FieldSet* fields;
  const ConcaveContacts& contacts;

  [[nodiscard]] SeedRules seed_rules() const {
    return {obstacles, limits, options.exact.min_step, &contacts};
  }

  // Appends one box per seed and growth order (the paper method: one per seed).
  void grow(const std::vector<Seed>& seeds, Candidates& out) const {
    const bool paper = options.method == GrowthMethod::paper;
    const std::size_t variants = paper ? 1 : options.orders.size();
    std::vector<CandidateBox> grown(seeds.size() * variants);
    std::vector<std::vector<int>> grown_covered(grown.size());
    tbb::parallel_for(0, static_cast<int>(grown.size()), [&](int i) {
      const Seed& s = seeds[i / variants];
      const ObstacleSet& set = obstacles[static_cast<int>(s.direction)];
      if (paper) {
        const PaperGrowthResult r =
            grow_paper(s.box, s.direction, *fields, set, limits, options.paper, options.exact);
        grown[i] = {r.box, s.direction, s.face, r.shrunk};
      } else {
        ExactGrowthOptions exact = options.exact;
        exact.order = options.orders[i % variants];
        grown[i] = {grow_exact(s.box, s.direction, set, limits, exact), s.direction, s.face, false};
      }
      assert(covers(mesh, s.face, grown[i].box));
      grown_covered[i] = coverage.covered_faces(grown[i].box);
    });
    for (std::size_t i = 0; i < grown.size(); ++i) {
      out.boxes.push_back(grown[i]);
      out.covered_faces.push_back(std::move(grown_covered[i]));
    }
  }
};

// A candidate's direction and box, for finding equal candidates.
using BoxKey = std::tuple<int, double, double, double, double, double, double>;
BoxKey box_key(const CandidateBox& c) {
  return {static_cast<int>(c.direction),
          c.box.lo.x(),
          c.box.lo.y(),
          c.box.lo.z(),
          c.box.hi.x(),
          c.box.hi.y(),
          c.box.hi.z()};
}

// The second pass (beyond the paper), pruned like the first: faces that fewer than
// options.reseed_below distinct candidates cover seed again in every direction they face,
// in the seed order, batch after batch, until every face has that many (or has been seeded).
// Where the first pass left a face few alternatives the covering is most constrained; there
// it gets more. Returns the faces seeded.
int reseed_sparse_faces(const Growth& growth, const std::vector<int>& order, Candidates& result) {
  const GrowOptions& options = growth.options;
  if (options.reseed_below <= 1) return 0;
  std::set<BoxKey> distinct;
  std::vector<int> boxes_covering(growth.mesh.faces.size(), 0);
  const auto count_new = [&](std::size_t from) {
    for (std::size_t i = from; i < result.boxes.size(); ++i) {
      if (!distinct.insert(box_key(result.boxes[i])).second) continue;
      for (int f : result.covered_faces[i]) ++boxes_covering[f];
    }
  };
  count_new(0);
  int seeded = 0;
  for (std::size_t cursor = 0; cursor < order.size();) {
    std::vector<Seed> batch;
    while (cursor < order.size() && static_cast<int>(batch.size()) < options.batch_size) {
      const int f = order[cursor++];
      if (boxes_covering[f] >= options.reseed_below) continue;
      ++seeded;
      for (Seed& s : face_seeds(growth.mesh, f, growth.seed_rules())) batch.push_back(std::move(s));
    }
    const std::size_t from = result.boxes.size();
    growth.grow(batch, result);
    count_new(from);
  }
  return seeded;
}

void remove_duplicates(Candidates& candidates) {
  std::vector<int> index(candidates.boxes.size());
  for (int i = 0; i < static_cast<int>(index.size()); ++i) index[i] = i;
  const auto key = [&](int i) {
    const CandidateBox& c = candidates.boxes[i];
    return std::tuple_cat(box_key(c), std::make_tuple(c.seed_face));
  };
  std::sort(index.begin(), index.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<CandidateBox> boxes;
  std::vector<std::vector<int>> covered;
  for (int i : index) {
    const CandidateBox& c = candidates.boxes[i];
    if (!boxes.empty() && boxes.back().direction == c.direction && boxes.back().box == c.box) {
      continue;
    }
    boxes.push_back(c);
    covered.push_back(std::move(candidates.covered_faces[i]));
  }
  candidates.boxes = std::move(boxes);
  candidates.covered_faces = std::move(covered);
}

// One candidate per separate surface piece a box covers (see patches.hpp).
void split_candidates_into_patches(Candidates& candidates, const CoverageIndex& coverage,
                                   const std::vector<std::array<int, 3>>& neighbours) {
  const Mesh& mesh = candidates.mesh;
  std::vector<std::vector<Patch>> patches(candidates.boxes.size());
  tbb::parallel_for(0, static_cast<int>(candidates.boxes.size()), [&](int i) {
    const CandidateBox& c = candidates.boxes[i];
    patches[i] = split_into_patches(mesh, neighbours, coverage, c.box, c.direction,
                                    candidates.covered_faces[i]);
  });
  std::vector<CandidateBox> boxes;
  std::vector<std::vector<int>> covered;
  for (std::size_t i = 0; i < patches.size(); ++i) {
    for (Patch& p : patches[i]) {
      const CandidateBox& c = candidates.boxes[i];
      const bool has_seed = std::binary_search(p.covered.begin(), p.covered.end(), c.seed_face);
      boxes.push_back({p.box, c.direction, has_seed ? c.seed_face : p.covered.front(), c.shrunk});
      covered.push_back(std::move(p.covered));
    }
  }
  candidates.stats.patch_splits = static_cast<int>(boxes.size() - candidates.boxes.size());
  candidates.boxes = std::move(boxes);
  candidates.covered_faces = std::move(covered);
}

// Moves candidate faces off the planes of concave contacts where that keeps each box valid and
// covering what it covered, so that no block is pinched where the surface touches a box plane.
void clear_candidate_contacts(Candidates& candidates, const ConcaveContacts& contacts,
                              const ObstacleSets& obstacles, const CoverageIndex& coverage,
                              const SizeLimits& limits) {
  if (contacts.size() == 0) return;
  const double clearance = contact_clearance * limits.domain.diagonal();
  std::vector<char> cleared(candidates.boxes.size(), 0);
  tbb::parallel_for(0, static_cast<int>(candidates.boxes.size()), [&](int i) {
    CandidateBox& c = candidates.boxes[i];
    const Box moved = clear_contacts(c.box, c.direction, contacts,
                                     obstacles[static_cast<int>(c.direction)], limits, clearance);
    if (moved == c.box) return;
    std::vector<int> covered = coverage.covered_faces(moved);
    const std::vector<int>& before = candidates.covered_faces[i];
    if (!std::includes(covered.begin(), covered.end(), before.begin(), before.end())) return;
    c.box = moved;
    candidates.covered_faces[i] = std::move(covered);
    cleared[i] = 1;
  });
  candidates.stats.cleared_boxes = static_cast<int>(std::count(cleared.begin(), cleared.end(), 1));
}

void check_reseed_below(const GrowOptions& options) {
  if (options.reseed_below < 0 || options.reseed_below > 1000) {
    throw UsageError("grow: reseed_below must be 0..1000, got " +
                     std::to_string(options.reseed_below));
  }
}

}  // namespace

ObstacleSets build_obstacle_sets(const Mesh& mesh, double overhang_degrees,
                                 const std::vector<Vec3>& deep_points) {
  ObstacleSets sets;
  tbb::parallel_for(0, 6, [&](int i) {
    const Direction d = all_directions[i];
    std::vector<Corners> obstacles;
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
      if (faces_against(mesh, f, d, overhang_degrees)) obstacles.push_back(corners_of(mesh, f));
    }
    for (const Vec3& p : deep_points) obstacles.push_back({p, p, p});
    sets[i] = ObstacleSet(std::move(obstacles));
  });
  return sets;
}

GrowthSurface prepare_growth(const Mesh& mesh, const GrowOptions& options,
                             const std::vector<Vec3>& deep_points) {
  GrowthSurface surface;
  surface.mesh = mesh;
  surface.obstacles = build_obstacle_sets(mesh, options.overhang_degrees, deep_points);
  // Refinement keeps the bounding box, so the limits hold for the refined mesh too.
  const SizeLimits limits{bounding_box(mesh), options.chamber};
  refine_until_seedable(surface.mesh, surface.obstacles, options, limits, deep_points,
                        surface.stats);
  surface.neighbours = face_neighbours(surface.mesh);
  surface.contacts = ConcaveContacts(surface.mesh);
  surface.stats.concave_contacts = static_cast<int>(surface.contacts.size());
  return surface;
}

Candidates grow_candidates(const Mesh& mesh, const GrowOptions& options,
                           const std::vector<Vec3>& deep_points, const FieldSet* fields,
                           WorkCounter* counter) {
  check_reseed_below(options);
  GrowthSurface surface = prepare_growth(mesh, options, deep_points);
  Candidates candidates = grow_candidates(surface, options, fields, counter);
  candidates.obstacles = std::move(surface.obstacles);
  return candidates;
}

Candidates grow_candidates(const GrowthSurface& surface, const GrowOptions& options,
                           const FieldSet* fields, WorkCounter* counter,
                           const CoverageIndex* shared_coverage) {
  assert(options.method != GrowthMethod::paper ||
         (fields != nullptr && fields->options.overhang_degrees == options.overhang_degrees));
  check_reseed_below(options);
  Candidates result;
  result.mesh = surface.mesh;
  result.stats = surface.stats;
  const ObstacleSets& obstacles = surface.obstacles;
  const SizeLimits limits{bounding_box(result.mesh), options.chamber};

  const Mesh& mesh = result.mesh;
  std::optional<CoverageIndex> own_coverage;
  if (shared_coverage == nullptr) own_coverage.emplace(mesh);
  const CoverageIndex& coverage = shared_coverage ? *shared_coverage : *own_coverage;
  const std::vector<int> order =
      seed_order(static_cast<int>(mesh.faces.size()), options.random_seed);
  const Growth growth{mesh, obstacles, limits, coverage, options, fields, surface.contacts};
  std::vector<char> covered(mesh.faces.size(), 0);
  count_start(counter, static_cast<std::int64_t>(mesh.faces.size()), "faces covered");
  for (std::size_t cursor = 0; cursor < order.size();) {
    const std::size_t first = result.boxes.size();
    growth.grow(next_batch(mesh, growth.seed_rules(), order, cursor, covered, options), result);
    for (std::size_t i = first; i < result.boxes.size(); ++i) {
      for (int f : result.covered_faces[i]) {
        count_add(counter, covered[f] ? 0 : 1);
        covered[f] = 1;
      }
    }
  }
  for (const CandidateBox& c : result.boxes) result.stats.shrunk_boxes += c.shrunk ? 1 : 0;
  result.stats.seeds = static_cast<int>(result.boxes.size());
  remove_duplicates(result);
  const std::size_t first_pass = result.boxes.size();
  result.stats.reseeded_faces = reseed_sparse_faces(growth, order, result);
  for (std::size_t i = first_pass; i < result.boxes.size(); ++i)
    result.stats.shrunk_boxes += result.boxes[i].shrunk ? 1 : 0;
  result.stats.seeds += static_cast<int>(result.boxes.size() - first_pass);
  remove_duplicates(result);
  if (options.split_patches) {
    split_candidates_into_patches(result, coverage, surface.neighbours);
    remove_duplicates(result);
  }
  clear_candidate_contacts(result, surface.contacts, obstacles, coverage, limits);
  remove_duplicates(result);
  return result;
}

}  // namespace hfb
