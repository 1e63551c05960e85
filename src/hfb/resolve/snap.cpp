#include "hfb/resolve/snap.hpp"

#include <algorithm>
#include <tuple>

namespace hfb {
namespace {

// How many of the boxes cover each face; a move is allowed when no face's count drops to 0.
class CoverCounts {
 public:
  CoverCounts(const std::vector<PlacedBox>& boxes, const SnapContext& context)
      : context_(context), count_(context.mesh.faces.size(), 0) {
    for (const PlacedBox& b : boxes) {
      covered_.push_back(context.coverage.covered_faces(b.box));
      for (int f : covered_.back()) ++count_[f];
    }
  }

  // Replaces box i's coverage by that of `box` if no face is left uncovered.
  bool try_move(int i, const Box& box) {
    std::vector<int> now = context_.coverage.covered_faces(box);
    std::vector<int> lost;
    std::set_difference(covered_[i].begin(), covered_[i].end(), now.begin(), now.end(),
                        std::back_inserter(lost));
    std::vector<int> gained;
    std::set_difference(now.begin(), now.end(), covered_[i].begin(), covered_[i].end(),
                        std::back_inserter(gained));
    for (int f : gained) ++count_[f];
    const bool keeps = std::all_of(lost.begin(), lost.end(), [&](int f) { return count_[f] >= 2; });
    if (!keeps) {
      for (int f : gained) --count_[f];
      return false;
    }
    for (int f : lost) --count_[f];
    covered_[i] = std::move(now);
    return true;
  }

 private:
  const SnapContext& context_;
  std::vector<int> count_;
  std::vector<std::vector<int>> covered_;
};

// A moved box is acceptable when it is still valid: inside the domain and the chamber, and, if it
// grew, no obstacle of its direction meets its interior (checked exactly).
bool still_valid(const PlacedBox& before, const Box& after, const SnapContext& context) {
  if (after.empty() || !(after.extent().array() > 0.0).all()) return false;
  if (!context.limits.holds(after, before.direction)) return false;
  if (before.box.contains(after)) return true;
  return !context.obstacles[static_cast<int>(before.direction)].meets_open_box(after);
}

// Moves one face of box i to `value` if the box stays valid and the surface covered.
bool move_face(std::vector<PlacedBox>& boxes, int i, int axis, int side, double value,
               const SnapContext& context, CoverCounts& counts) {
  Box moved = boxes[i].box;
  (side > 0 ? moved.hi : moved.lo)[axis] = value;
  if (!still_valid(boxes[i], moved, context) || !counts.try_move(i, moved)) return false;
  boxes[i].box = moved;
  return true;
}

bool overlap_across(const Box& a, const Box& b, int axis) {
  for (int other = 0; other < 3; ++other) {
    if (other != axis && !(a.lo[other] < b.hi[other] && b.lo[other] < a.hi[other])) return false;
  }
  return true;
}

struct SnapCandidate {
  double distance;
  int a, b, axis, side_a, side_b;
};

// Pairs of parallel faces of face-adjacent boxes (overlapping across the axis) closer than the
// snap distance, nearest first.
std::vector<SnapCandidate> snap_candidates(const std::vector<PlacedBox>& boxes, double distance) {
  std::vector<SnapCandidate> candidates;
  for (int a = 0; a < static_cast<int>(boxes.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(boxes.size()); ++b) {
      for (int axis = 0; axis < 3; ++axis) {
        if (!overlap_across(boxes[a].box, boxes[b].box, axis)) continue;
        for (int sa : {-1, 1}) {
          for (int sb : {-1, 1}) {
            const double pa = sa > 0 ? boxes[a].box.hi[axis] : boxes[a].box.lo[axis];
            const double pb = sb > 0 ? boxes[b].box.hi[axis] : boxes[b].box.lo[axis];
            const double gap = std::abs(pa - pb);
            if (gap > 0.0 && gap < distance) candidates.push_back({gap, a, b, axis, sa, sb});
          }
        }
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const SnapCandidate& x, const SnapCandidate& y) {
              return std::tie(x.distance, x.a, x.b, x.axis, x.side_a, x.side_b) <
                     std::tie(y.distance, y.a, y.b, y.axis, y.side_a, y.side_b);
            });
  return candidates;
}

double face(const Box& box, int axis, int side) {
  return side > 0 ? box.hi[axis] : box.lo[axis];
}

int snap(std::vector<PlacedBox>& boxes, const SnapContext& context, CoverCounts& counts,
         double distance) {
  int snapped = 0;
  for (const SnapCandidate& c : snap_candidates(boxes, distance)) {
    const double pa = face(boxes[c.a].box, c.axis, c.side_a);
    const double pb = face(boxes[c.b].box, c.axis, c.side_b);
    const double gap = std::abs(pa - pb);
    if (!(gap > 0.0 && gap < distance) || !overlap_across(boxes[c.a].box, boxes[c.b].box, c.axis)) {
      continue;  // an earlier move changed this pair
    }
    if (move_face(boxes, c.a, c.axis, c.side_a, pb, context, counts) ||
        move_face(boxes, c.b, c.axis, c.side_b, pa, context, counts)) {
      ++snapped;
    }
  }
  return snapped;
}

// Removes the overlap of boxes a and b by pulling one face of one of them back to the other's
// opposite face, keeping the move that gives up the least volume.
bool shrink_apart(std::vector<PlacedBox>& boxes, int a, int b, const SnapContext& context,
                  CoverCounts& counts) {
  struct Move {
    double lost_volume;
    int box, axis, side;
    double value;
  };
  std::vector<Move> moves;
  for (const auto& [i, j] : {std::pair{a, b}, std::pair{b, a}}) {
    const Box& x = boxes[i].box;
    const Box& y = boxes[j].box;
    for (int axis = 0; axis < 3; ++axis) {
      Box shrunk = x;
      if (x.lo[axis] < y.lo[axis]) {
        shrunk.hi[axis] = y.lo[axis];
        moves.push_back({x.volume() - shrunk.volume(), i, axis, +1, y.lo[axis]});
      }
      shrunk = x;
      if (y.hi[axis] < x.hi[axis]) {
        shrunk.lo[axis] = y.hi[axis];
        moves.push_back({x.volume() - shrunk.volume(), i, axis, -1, y.hi[axis]});
      }
    }
  }
  std::sort(moves.begin(), moves.end(), [](const Move& m, const Move& n) {
    return std::tie(m.lost_volume, m.box, m.axis, m.side) <
           std::tie(n.lost_volume, n.box, n.axis, n.side);
  });
  for (const Move& m : moves) {
    if (move_face(boxes, m.box, m.axis, m.side, m.value, context, counts)) return true;
  }
  return false;
}

int shrink(std::vector<PlacedBox>& boxes, const SnapContext& context, CoverCounts& counts) {
  int shrunk = 0;
  for (int a = 0; a < static_cast<int>(boxes.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(boxes.size()); ++b) {
      if (boxes[a].box.overlaps_interior(boxes[b].box) &&
          shrink_apart(boxes, a, b, context, counts)) {
        ++shrunk;
      }
    }
  }
  return shrunk;
}

}  // namespace

SnapStats snap_and_shrink(std::vector<PlacedBox>& boxes, const SnapContext& context,
                          const SnapOptions& options) {
  CoverCounts counts(boxes, context);
  SnapStats stats;
  if (options.distance > 0.0) stats.snapped = snap(boxes, context, counts, options.distance);
  if (options.shrink) stats.shrunk = shrink(boxes, context, counts);
  return stats;
}

}  // namespace hfb
