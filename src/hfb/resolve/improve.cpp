#include "hfb/resolve/improve.hpp"

#include <algorithm>
#include <optional>

namespace hfb {
namespace {

PlacedBox placed(const ResolvedBox& b) {
  return {b.box, b.direction};
}

RegionMeasure measure_at(const std::vector<ResolvedBox>& order, int p,
                         const MaterialVolume& volume) {
  std::vector<Box> removed;
  for (int k = 0; k < p; ++k) {
    if (order[k].box.overlaps_interior(order[p].box)) removed.push_back(order[k].box);
  }
  return measure_region(order[p].box, removed, volume);
}

// Blocks, poor blocks and the smallest block over some positions of an order.
struct Tally {
  int pieces = 0;
  int poor = 0;
  double smallest = std::numeric_limits<double>::infinity();

  void add(const RegionMeasure& m, const QualityThresholds& t) {
    pieces += m.pieces;
    poor += is_poor(m, t) ? 1 : 0;
    if (m.pieces > 0) smallest = std::min(smallest, m.smallest_piece);
  }
  // Fewer blocks without more poor ones, or fewer poor ones without more blocks.
  [[nodiscard]] bool improves_on(const Tally& before) const {
    return (pieces < before.pieces && poor <= before.poor) ||
           (poor < before.poor && pieces <= before.pieces);
  }
};

// measure_at for the positions of one order, each computed when first asked for: the merge
// search tallies the same order around every pair of boxes it tries.
class OrderMeasures {
 public:
  OrderMeasures(const std::vector<ResolvedBox>& order, const MaterialVolume& volume)
      : order_(order), volume_(volume), measures_(order.size()) {}

  [[nodiscard]] const std::vector<ResolvedBox>& order() const { return order_; }
  const RegionMeasure& at(int p) {
    if (!measures_[p]) measures_[p] = measure_at(order_, p, volume_);
    return *measures_[p];
  }
  /// After the order changed.
  void forget() { measures_.assign(order_.size(), std::nullopt); }

 private:
  const std::vector<ResolvedBox>& order_;
  const MaterialVolume& volume_;
  std::vector<std::optional<RegionMeasure>> measures_;
};

// Over the positions from `first` on whose boxes overlap `near` (the others keep their block).
Tally tally_near(OrderMeasures& measures, int first, const Box& near,
                 const QualityThresholds& thresholds) {
  Tally t;
  const std::vector<ResolvedBox>& order = measures.order();
  for (int k = first; k < static_cast<int>(order.size()); ++k) {
    if (order[k].box.overlaps_interior(near)) t.add(measures.at(k), thresholds);
  }
  return t;
}

// The same for an order measured once.
Tally tally_near(const std::vector<ResolvedBox>& order, int first, const Box& near,
                 const ImproveContext& context) {
  OrderMeasures measures(order, context.volume);
  return tally_near(measures, first, near, context.thresholds);
}

bool contains(const Box& outer, const Box& inner) {
  return (outer.lo.array() <= inner.lo.array()).all() &&
         (outer.hi.array() >= inner.hi.array()).all();
}

// An obstacle inside the closed box, not in its face looking along d: cut away with the box,
// and not at the bottom of what lies beyond that face.
bool swallowed(const Corners& obstacle, const Box& box, Direction d) {
  const int axis = axis_of(d);
  const double face = sign_of(d) > 0 ? box.hi[axis] : box.lo[axis];
  bool in_face = true;
  for (const Vec3& c : obstacle) {
    if (!box.contains(c)) return false;
    in_face = in_face && c[axis] == face;
  }
  return !in_face;
}

// The block of the box at p is a valid height field apart from the faces of earlier boxes
// (which the conflicts check): the box is inside the domain and the chamber, and every
// obstacle of its direction inside it is swallowed by an earlier box.
bool box_valid_at(const std::vector<ResolvedBox>& order, int p, const SnapContext& checks) {
  const ResolvedBox& b = order[p];
  if (!contains(checks.limits.domain, b.box) || !checks.limits.admits(b.box, b.direction)) {
    return false;
  }
  const auto excused = [&](const Corners& obstacle) {
    for (int k = 0; k < p; ++k) {
      if (swallowed(obstacle, order[k].box, b.direction)) return true;
    }
    return false;
  };
  return !checks.obstacles[static_cast<int>(b.direction)].meets_open_box(b.box, excused);
}

// Whether the order stays valid after the box at p changed or moved: no earlier box conflicts
// with it, it conflicts with no later box, and (with checks) every box from `first` on, whose
// earlier boxes may have changed, is still valid where it stands.
bool valid_after_change(const std::vector<ResolvedBox>& order, int p, int first,
                        const ImproveContext& context) {
  for (int k = 0; k < static_cast<int>(order.size()); ++k) {
    if (k < p && conflicts(placed(order[k]), placed(order[p]), context.material)) return false;
    if (k > p && conflicts(placed(order[p]), placed(order[k]), context.material)) return false;
  }
  if (context.checks == nullptr) return true;
  for (int k = first; k < static_cast<int>(order.size()); ++k) {
    if (!box_valid_at(order, k, *context.checks)) return false;
  }
  return true;
}

// A changed order with the tallies, before and after, of the positions the change affects.
struct Candidate {
  Tally before, after;
  std::vector<ResolvedBox> order;

  // More blocks saved, then more poor blocks saved, then the larger smallest block.
  [[nodiscard]] bool better_than(const Candidate& other) const {
    const int saved = before.pieces - after.pieces;
    const int other_saved = other.before.pieces - other.after.pieces;
    if (saved != other_saved) return saved > other_saved;
    const int mended = before.poor - after.poor;
    const int other_mended = other.before.poor - other.after.poor;
    if (mended != other_mended) return mended > other_mended;
    return after.smallest > other.after.smallest;
  }
};

// The best kept move of the poor block at p ahead of an earlier box it overlaps. `measures`
// holds those of `order`.
std::optional<Candidate> best_raise(const std::vector<ResolvedBox>& order, int p,
                                    const ImproveContext& context, OrderMeasures& measures) {
  const PlacedBox v = placed(order[p]);
  std::optional<Candidate> best;
  for (int q = p - 1; q >= 0; --q) {
    if (!order[q].box.overlaps_interior(v.box)) continue;
    // Moving v ahead of q subtracts v from q: not allowed when q minus v is no valid block,
    // and then not ahead of anything earlier either.
    if (conflicts(v, placed(order[q]), context.material)) break;
    std::vector<ResolvedBox> moved = order;
    std::rotate(moved.begin() + q, moved.begin() + p, moved.begin() + p + 1);
    // v now has fewer boxes before it; the others only more.
    if (context.checks != nullptr && !box_valid_at(moved, q, *context.checks)) continue;
    const Tally before = tally_near(measures, q, v.box, context.thresholds);
    const Tally after = tally_near(moved, q, v.box, context);
    Candidate c{before, after, std::move(moved)};
    if (after.improves_on(before) && (!best || c.better_than(*best))) best = std::move(c);
  }
  return best;
}

// Closed boxes that share a patch of positive area (or more).
bool touch(const Box& a, const Box& b) {
  const Box common = a.intersection(b);
  if (common.empty()) return false;
  int thick = 0;
  for (int axis = 0; axis < 3; ++axis) thick += common.lo[axis] < common.hi[axis] ? 1 : 0;
  return thick >= 2;
}

Box hull(const Box& a, const Box& b) {
  return {a.lo.cwiseMin(b.lo), a.hi.cwiseMax(b.hi)};
}

// The bounding box of two boxes milled along d with its base raised to the higher of theirs.
Box raised_hull(const Box& a, const Box& b, Direction d) {
  Box h = hull(a, b);
  const int axis = axis_of(d);
  if (sign_of(d) > 0) {
    h.lo[axis] = std::max(a.lo[axis], b.lo[axis]);
  } else {
    h.hi[axis] = std::min(a.hi[axis], b.hi[axis]);
  }
  return h;
}

// Raising the base gives up what boxes i and j held below it: allowed when every triangle near
// the parts given up is covered by the merged box or by another box of the order.
bool keeps_coverage(const std::vector<ResolvedBox>& order, int i, int j, const Box& merged,
                    const SnapContext& checks) {
  const Direction d = order[i].direction;
  const int axis = axis_of(d);
  for (int k : {i, j}) {
    Box lost = order[k].box;
    (sign_of(d) > 0 ? lost.hi : lost.lo)[axis] = sign_of(d) > 0 ? merged.lo[axis] : merged.hi[axis];
    if (!(lost.lo[axis] < lost.hi[axis])) continue;
    for (int f : checks.coverage.faces_meeting(lost)) {
      if (covers(checks.mesh, f, merged)) continue;
      bool elsewhere = false;
      for (int m = 0; m < static_cast<int>(order.size()) && !elsewhere; ++m) {
        elsewhere = m != i && m != j && covers(checks.mesh, f, order[m].box);
      }
      if (!elsewhere) return false;
    }
  }
  return true;
}

// Boxes i < j replaced, at i's place or at j's, by their bounding box (the higher base lowered)
// or by that box with the lower base raised (paper 4.4, post-processing). `measures` holds
// those of `order`.
std::optional<Candidate> best_merge_of(const std::vector<ResolvedBox>& order, int i, int j,
                                       const ImproveContext& context, OrderMeasures& measures) {
  const Box lowered = hull(order[i].box, order[j].box);
  const Box raised = raised_hull(order[i].box, order[j].box, order[i].direction);
  std::optional<Tally> before;  // tallied once a changed order is valid
  std::optional<Candidate> best;
  std::vector<Box> shapes = {lowered};
  if (raised != lowered && (raised.extent().array() > 0.0).all() &&
      keeps_coverage(order, i, j, raised, *context.checks)) {
    shapes.push_back(raised);
  }
  for (const Box& merged : shapes) {
    for (int at : {i, j - 1}) {
      std::vector<ResolvedBox> candidate = order;
      candidate.erase(candidate.begin() + j);
      candidate[i].box = merged;
      std::rotate(candidate.begin() + i, candidate.begin() + i + 1, candidate.begin() + at + 1);
      if (!valid_after_change(candidate, at, i, context)) continue;
      if (!before) before = tally_near(measures, i, lowered, context.thresholds);
      const Tally after = tally_near(candidate, i, lowered, context);
      Candidate c{*before, after, std::move(candidate)};
      if (after.improves_on(*before) && (!best || c.better_than(*best))) best = std::move(c);
    }
  }
  return best;
}

std::optional<std::vector<ResolvedBox>> best_merge(const std::vector<ResolvedBox>& order,
                                                   const ImproveContext& context) {
  std::optional<Candidate> best;
  OrderMeasures measures(order, context.volume);
  for (int i = 0; i < static_cast<int>(order.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(order.size()); ++j) {
      if (order[i].direction != order[j].direction || !touch(order[i].box, order[j].box)) {
        continue;
      }
      std::optional<Candidate> c = best_merge_of(order, i, j, context, measures);
      if (c && (!best || c->better_than(*best))) best = std::move(c);
    }
  }
  if (!best) return std::nullopt;
  return std::move(best->order);
}

}  // namespace

int count_poor_blocks(const std::vector<ResolvedBox>& order, const ImproveContext& context) {
  Tally t;
  for (int p = 0; p < static_cast<int>(order.size()); ++p) {
    t.add(measure_at(order, p, context.volume), context.thresholds);
  }
  return t.poor;
}

int raise_poor_blocks(std::vector<ResolvedBox>& order, const ImproveContext& context) {
  int moves = 0;
  OrderMeasures measures(order, context.volume);
  for (bool moved = true; moved;) {
    moved = false;
    for (int p = 0; p < static_cast<int>(order.size()); ++p) {
      if (!is_poor(measures.at(p), context.thresholds)) continue;
      if (std::optional<Candidate> c = best_raise(order, p, context, measures)) {
        order = std::move(c->order);
        measures.forget();
        ++moves;
        moved = true;
      }
    }
  }
  return moves;
}

int merge_same_direction(std::vector<ResolvedBox>& order, const ImproveContext& context) {
  if (context.checks == nullptr) return 0;
  int merges = 0;
  while (std::optional<std::vector<ResolvedBox>> merged = best_merge(order, context)) {
    order = std::move(*merged);
    ++merges;
  }
  return merges;
}

}  // namespace hfb
