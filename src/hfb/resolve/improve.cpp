#include "hfb/resolve/improve.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <optional>
#include <utility>

#include "hfb/core/box_set_key.hpp"

namespace hfb {
namespace {

PlacedBox placed(const ResolvedBox& b) {
  return {b.box, b.direction};
}

// The boxes before position p overlapping its box: all that its block and validity depend on.
std::vector<Box> earlier_overlapping(const std::vector<ResolvedBox>& order, int p) {
  std::vector<Box> earlier;
  for (int k = 0; k < p; ++k) {
    if (order[k].box.overlaps_interior(order[p].box)) earlier.push_back(order[k].box);
  }
  return earlier;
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

// The block of box b is a valid height field apart from the faces of the earlier boxes (which
// the conflicts check): the box is inside the domain and the chamber, and every obstacle of its
// direction inside it is swallowed by an earlier box. An obstacle meeting the open box lies
// inside an earlier box only if that box overlaps it: `earlier` need hold no other.
bool box_valid_after(const ResolvedBox& b, const std::vector<Box>& earlier,
                     const SnapContext& checks) {
  if (!checks.limits.holds(b.box, b.direction)) return false;
  const auto excused = [&](const Corners& obstacle) {
    return std::any_of(earlier.begin(), earlier.end(),
                       [&](const Box& e) { return swallowed(obstacle, e, b.direction); });
  };
  return !checks.obstacles[static_cast<int>(b.direction)].meets_open_box(b.box, excused);
}

// What the improvements ask about the orders they try, each answer worked out once: an order
// tried differs from the order before it in a few boxes, and the merges try the same pairs
// again after each merge elsewhere. Not thread-safe.
class OrderMemo {
 public:
  explicit OrderMemo(const ImproveContext& context) : context_(context) {}

  [[nodiscard]] const ImproveContext& context() const { return context_; }

  /// The measure of b's block after the boxes `earlier` (those overlapping it, at least).
  const RegionMeasure& measure(const ResolvedBox& b, const std::vector<Box>& earlier) {
    return remembered(measures_, box_set_key({}, b.box, earlier),
                      [&] { return measure_region(b.box, earlier, context_.volume); });
  }
  const RegionMeasure& measure_at(const std::vector<ResolvedBox>& order, int p) {
    return measure(order[p], earlier_overlapping(order, p));
  }

  bool conflicts(const ResolvedBox& b1, const ResolvedBox& b2) {
    return context_.conflicts(placed(b1), placed(b2));
  }

  /// box_valid_after, remembered.
  bool box_valid(const ResolvedBox& b, const std::vector<Box>& earlier) {
    return remembered(valid_, box_set_key({static_cast<int>(b.direction)}, b.box, earlier),
                      [&] { return box_valid_after(b, earlier, *context_.checks); });
  }
  bool box_valid_at(const std::vector<ResolvedBox>& order, int p) {
    return box_valid(order[p], earlier_overlapping(order, p));
  }

 private:
  const ImproveContext& context_;
  BoxSetMemo<RegionMeasure> measures_;
  BoxSetMemo<bool> valid_;
};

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

// For the positions of one order, the earlier positions overlapping each and its measure, each
// computed when first asked for: the merge search asks them of the same order around every
// pair of boxes it tries.
class OrderMeasures {
 public:
  OrderMeasures(const std::vector<ResolvedBox>& order, OrderMemo& memo)
      : order_(order), memo_(memo), earlier_(order.size()), measures_(order.size(), nullptr) {}

  [[nodiscard]] const std::vector<ResolvedBox>& order() const { return order_; }
  [[nodiscard]] OrderMemo& memo() const { return memo_; }
  /// The positions before p whose boxes overlap its box, in order.
  const std::vector<int>& earlier(int p) {
    if (!earlier_[p]) {
      std::vector<int>& found = earlier_[p].emplace();
      for (int k = 0; k < p; ++k) {
        if (order_[k].box.overlaps_interior(order_[p].box)) found.push_back(k);
      }
    }
    return *earlier_[p];
  }
  const RegionMeasure& at(int p) {
    if (measures_[p] == nullptr) {
      std::vector<Box> boxes;
      for (int k : earlier(p)) boxes.push_back(order_[k].box);
      measures_[p] = &memo_.measure(order_[p], boxes);
    }
    return *measures_[p];
  }
  /// After the order changed.
  void forget() {
    earlier_.assign(order_.size(), std::nullopt);
    measures_.assign(order_.size(), nullptr);
  }

 private:
  const std::vector<ResolvedBox>& order_;
  OrderMemo& memo_;
  std::vector<std::optional<std::vector<int>>> earlier_;
  std::vector<const RegionMeasure*> measures_;
};

// Over the positions from `first` on whose boxes overlap `near` (the others keep their block).
Tally tally_near(OrderMeasures& measures, int first, const Box& near) {
  const QualityThresholds& thresholds = measures.memo().context().thresholds;
  Tally t;
  const std::vector<ResolvedBox>& order = measures.order();
  for (int k = first; k < static_cast<int>(order.size()); ++k) {
    if (order[k].box.overlaps_interior(near)) t.add(measures.at(k), thresholds);
  }
  return t;
}

// The same over the boxes i < j of a pair and the positions `near` (ascending: all of those
// from i on whose boxes overlap the pair's bounding box, and perhaps earlier ones).
Tally tally_of_pair(OrderMeasures& measures, int i, int j, const std::vector<int>& near) {
  const QualityThresholds& thresholds = measures.memo().context().thresholds;
  Tally t;
  for (int k : {i, j}) t.add(measures.at(k), thresholds);
  for (auto k = std::upper_bound(near.begin(), near.end(), i); k != near.end(); ++k) {
    t.add(measures.at(*k), thresholds);
  }
  return t;
}

// The same for an order measured once.
Tally tally_near(const std::vector<ResolvedBox>& order, int first, const Box& near,
                 OrderMemo& memo) {
  OrderMeasures measures(order, memo);
  return tally_near(measures, first, near);
}

// The tallies, before and after a change, of the positions the change affects.
struct Gain {
  Tally before, after;

  // More blocks saved, then more poor blocks saved, then the larger smallest block.
  [[nodiscard]] bool better_than(const Gain& other) const {
    const int saved = before.pieces - after.pieces;
    const int other_saved = other.before.pieces - other.after.pieces;
    if (saved != other_saved) return saved > other_saved;
    const int mended = before.poor - after.poor;
    const int other_mended = other.before.poor - other.after.poor;
    if (mended != other_mended) return mended > other_mended;
    return after.smallest > other.after.smallest;
  }
};

// A changed order and its gain.
struct Candidate : Gain {
  std::vector<ResolvedBox> order;
};

// The best kept move of the poor block at p ahead of an earlier box it overlaps. `measures`
// holds those of `order`.
std::optional<Candidate> best_raise(const std::vector<ResolvedBox>& order, int p, OrderMemo& memo,
                                    OrderMeasures& measures) {
  const ImproveContext& context = memo.context();
  const PlacedBox v = placed(order[p]);
  std::optional<Candidate> best;
  for (int q = p - 1; q >= 0; --q) {
    if (!order[q].box.overlaps_interior(v.box)) continue;
    // Moving v ahead of q subtracts v from q: not allowed when q minus v is no valid block,
    // and then not ahead of anything earlier either.
    if (memo.conflicts(order[p], order[q])) break;
    std::vector<ResolvedBox> moved = order;
    std::rotate(moved.begin() + q, moved.begin() + p, moved.begin() + p + 1);
    // v now has fewer boxes before it; the others only more.
    if (context.checks != nullptr && !memo.box_valid_at(moved, q)) continue;
    const Tally before = tally_near(measures, q, v.box);
    const Tally after = tally_near(moved, q, v.box, memo);
    Candidate c{{before, after}, std::move(moved)};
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
// the parts given up is covered by the merged box or by another box of the order. `covering`
// counts the boxes of the order covering each face.
bool keeps_coverage(const std::vector<ResolvedBox>& order, int i, int j, const Box& merged,
                    const SnapContext& checks, const std::vector<int>& covering) {
  const Direction d = order[i].direction;
  const int axis = axis_of(d);
  for (int k : {i, j}) {
    Box lost = order[k].box;
    (sign_of(d) > 0 ? lost.hi : lost.lo)[axis] = sign_of(d) > 0 ? merged.lo[axis] : merged.hi[axis];
    if (!(lost.lo[axis] < lost.hi[axis])) continue;
    for (int f : checks.coverage.faces_meeting(lost)) {
      if (covers(checks.mesh, f, merged)) continue;
      const int by_pair = (covers(checks.mesh, f, order[i].box) ? 1 : 0) +
                          (covers(checks.mesh, f, order[j].box) ? 1 : 0);
      if (covering[f] == by_pair) return false;
    }
  }
  return true;
}

// Boxes i < j of `order` replaced by `merged`, placed at `at` (i, or j - 1 once j is gone).
std::vector<ResolvedBox> merged_order(const std::vector<ResolvedBox>& order, int i, int j,
                                      const Box& merged, int at) {
  std::vector<ResolvedBox> result = order;
  result.erase(result.begin() + j);
  result[i].box = merged;
  std::rotate(result.begin() + i, result.begin() + i + 1, result.begin() + at + 1);
  return result;
}

// The best kept merge of a pair: the merged box, where it goes, and the gain.
struct MergeTry : Gain {
  Box merged;
  bool at_j = false;  ///< placed where j was (j - 1 once j is gone), else where i was
};

// An order with its boxes i < j replaced by `merged`, standing where i or j stood, seen through
// the positions of the order instead of copied: a try changes the blocks of the boxes near the
// pair alone, and the search makes hundreds of thousands of tries.
class MergedOrder {
 public:
  MergedOrder(OrderMeasures& measures, int i, int j, const std::vector<int>& near)
      : measures_(measures), order_(measures.order()), i_(i), j_(j), near_(near) {}

  /// Places `merged` at position `slot` (i or j) of the order.
  void place(const Box& merged, int slot) {
    merged_ = {merged, order_[i_].direction, order_[i_].source};
    slot_ = slot;
  }

  // Paper 4.4: the order stays valid. No box before the merged one conflicts with it, it
  // conflicts with no box after it, and it and every box from i on that
  // overlaps i or j is still valid where it stands; the others can only have gained earlier
  // boxes, which swallow more obstacles, never fewer. A box that may conflict with the merged
  // one overlaps it, so it is near.
  bool valid(OrderMemo& memo) {
    for (int k : near_) {
      if (k < slot_ ? memo.conflicts(order_[k], merged_) : memo.conflicts(merged_, order_[k])) {
        return false;
      }
    }
    if (!memo.box_valid(merged_, earlier(slot_))) return false;
    const Box& a = order_[i_].box;
    const Box& b = order_[j_].box;
    return std::all_of(near_.begin(), near_.end(), [&](int k) {
      return k < i_ ||
             !(a.overlaps_interior(order_[k].box) || b.overlaps_interior(order_[k].box)) ||
             memo.box_valid(order_[k], earlier(k));
    });
  }

  /// The blocks from position i on whose boxes overlap the pair's bounding box (the others
  /// keep theirs).
  Tally tally(OrderMemo& memo) {
    Tally t;
    t.add(memo.measure(merged_, earlier(slot_)), memo.context().thresholds);
    for (auto k = std::upper_bound(near_.begin(), near_.end(), i_); k != near_.end(); ++k) {
      t.add(memo.measure(order_[*k], earlier(*k)), memo.context().thresholds);
    }
    return t;
  }

 private:
  // The boxes before position k (the merged box's, or one of `near`) overlapping its box, in
  // the order they stand.
  std::vector<Box> earlier(int k) {
    std::vector<Box> boxes;
    if (k == slot_) {
      for (int e : near_) {
        if (e < slot_ && order_[e].box.overlaps_interior(merged_.box))
          boxes.push_back(order_[e].box);
      }
      return boxes;
    }
    bool merged_pending = slot_ < k && merged_.box.overlaps_interior(order_[k].box);
    for (int e : measures_.earlier(k)) {
      if (merged_pending && e > slot_) {
        boxes.push_back(merged_.box);
        merged_pending = false;
      }
      if (e != i_ && e != j_) boxes.push_back(order_[e].box);
    }
    if (merged_pending) boxes.push_back(merged_.box);
    return boxes;
  }

  OrderMeasures& measures_;
  const std::vector<ResolvedBox>& order_;
  int i_, j_;
  const std::vector<int>& near_;  ///< positions other than i and j whose boxes overlap the hull
  ResolvedBox merged_;
  int slot_ = -1;
};

// The positions other than i and j whose boxes overlap `region`, in order.
std::vector<int> positions_overlapping(const std::vector<ResolvedBox>& order, const Box& region,
                                       int i, int j) {
  std::vector<int> near;
  for (int k = 0; k < static_cast<int>(order.size()); ++k) {
    if (k != i && k != j && order[k].box.overlaps_interior(region)) near.push_back(k);
  }
  return near;
}

// Boxes i < j replaced, at i's place or at j's, by their bounding box (the higher base lowered)
// or by that box with the lower base raised (paper 4.4, post-processing). `measures` holds
// those of `order`, `covering` how many of its boxes cover each face.
std::optional<MergeTry> best_merge_of(const std::vector<ResolvedBox>& order, int i, int j,
                                      OrderMeasures& measures, const std::vector<int>& covering) {
  OrderMemo& memo = measures.memo();
  const ImproveContext& context = memo.context();
  const Box lowered = hull(order[i].box, order[j].box);
  const Box raised = raised_hull(order[i].box, order[j].box, order[i].direction);
  std::optional<Tally> before;  // tallied once a changed order is valid
  std::optional<MergeTry> best;
  std::vector<Box> shapes = {lowered};
  if (raised != lowered && (raised.extent().array() > 0.0).all() &&
      keeps_coverage(order, i, j, raised, *context.checks, covering)) {
    shapes.push_back(raised);
  }
  const std::vector<int> near = positions_overlapping(order, lowered, i, j);
  MergedOrder candidate(measures, i, j, near);
  for (const Box& merged : shapes) {
    for (int slot : {i, j}) {
      candidate.place(merged, slot);
      if (!candidate.valid(memo)) continue;
      if (!before) before = tally_of_pair(measures, i, j, near);
      const Tally after = candidate.tally(memo);
      MergeTry c{{*before, after}, merged, slot != i};
      if (after.improves_on(*before) && (!best || c.better_than(*best))) best = c;
    }
  }
  return best;
}

// The merges tried, by the identities of the two boxes (positions move as boxes merge). A try
// depends only on the boxes near the pair's bounding box (the conflicts, validity and measures
// of boxes overlapping it, the coverage of faces in it), so after a merge only the tries near
// it are made again; the others are as they would be now.
class MergeTries {
 public:
  MergeTries(const std::vector<ResolvedBox>& order, const SnapContext& checks)
      : checks_(checks), ids_(order.size()), position_(order.size()) {
    std::iota(ids_.begin(), ids_.end(), 0);
    std::iota(position_.begin(), position_.end(), 0);
    covering_.assign(checks.mesh.faces.size(), 0);
    for (int p = 0; p < static_cast<int>(order.size()); ++p) {
      count_covering(order[p].box, 1);
      for (int q = p + 1; q < static_cast<int>(order.size()); ++q) add_pair(order, p, q);
    }
  }

  // The best merge of `order` (whose boxes these are), each pair tried at most once until
  // something near it changes; ties go to the first pair in the order, as when all are tried.
  struct Best {
    MergeTry merge;
    int i, j;
  };
  std::optional<Best> best(const std::vector<ResolvedBox>& order, OrderMemo& memo) {
    std::optional<Best> best;
    OrderMeasures measures(order, memo);
    for (auto& [ids, pair] : pairs_) {
      const int i = position_[ids.first], j = position_[ids.second];
      if (!pair.tried) pair = {true, best_merge_of(order, i, j, measures, covering_)};
      const std::optional<MergeTry>& c = pair.merge;
      if (!c) continue;
      if (!best || c->better_than(best->merge) ||
          (!best->merge.better_than(*c) && std::pair{i, j} < std::pair{best->i, best->j})) {
        best = Best{*c, i, j};
      }
    }
    return best;
  }

  // Applies `merge` to `order`; forgets the tries it may change.
  void apply(std::vector<ResolvedBox>& order, const Best& merge) {
    const int at = merge.merge.at_j ? merge.j - 1 : merge.i;
    // Near the change: the boxes gone and the merged one, and every box whose earlier boxes
    // they were or are (a block, and whether a box is valid where it stands, depend on the
    // boxes before it alone).
    std::vector<Box> near = {order[merge.i].box, order[merge.j].box, merge.merge.merged};
    const auto later_overlapping = [&near, &order](int p) {
      for (int k = p + 1; k < static_cast<int>(order.size()); ++k) {
        if (order[p].box.overlaps_interior(order[k].box)) near.push_back(order[k].box);
      }
    };
    later_overlapping(merge.i);
    later_overlapping(merge.j);
    count_covering(order[merge.i].box, -1);
    count_covering(order[merge.j].box, -1);
    count_covering(merge.merge.merged, 1);
    const int gone_i = ids_[merge.i], gone_j = ids_[merge.j];
    order = merged_order(order, merge.i, merge.j, merge.merge.merged, at);
    later_overlapping(at);
    ids_.erase(ids_.begin() + merge.j);
    ids_[merge.i] = next_id_++;
    std::rotate(ids_.begin() + merge.i, ids_.begin() + merge.i + 1, ids_.begin() + at + 1);
    position_.resize(next_id_);
    for (int k = 0; k < static_cast<int>(ids_.size()); ++k) position_[ids_[k]] = k;
    std::erase_if(pairs_, [&](const auto& entry) {
      const auto [a, b] = entry.first;
      return a == gone_i || a == gone_j || b == gone_i || b == gone_j;
    });
    for (auto& [ids, pair] : pairs_) {
      const Box region = hull(order[position_[ids.first]].box, order[position_[ids.second]].box);
      if (std::any_of(near.begin(), near.end(),
                      [&](const Box& n) { return n.intersects(region); })) {
        pair.tried = false;
      }
    }
    for (int k = 0; k < static_cast<int>(order.size()); ++k) {
      if (k != at) add_pair(order, std::min(k, at), std::max(k, at));
    }
  }

 private:
  // Pairs worth trying: two boxes with the same direction sharing a patch of boundary.
  void add_pair(const std::vector<ResolvedBox>& order, int p, int q) {
    if (order[p].direction == order[q].direction && touch(order[p].box, order[q].box)) {
      pairs_.emplace(std::pair{ids_[p], ids_[q]}, PairTry{});
    }
  }
  void count_covering(const Box& box, int change) {
    for (int f : checks_.coverage.covered_faces(box)) covering_[f] += change;
  }

  const SnapContext& checks_;
  std::vector<int> ids_;       ///< per position of the order, the identity of its box
  std::vector<int> position_;  ///< per identity, the position of its box (if still there)
  int next_id_ = static_cast<int>(ids_.size());
  struct PairTry {
    bool tried = false;
    std::optional<MergeTry> merge;  ///< once tried: the best kept merge, if any
  };
  /// The pairs worth trying, as (earlier identity, later one).
  std::map<std::pair<int, int>, PairTry> pairs_;
  std::vector<int> covering_;  ///< per face, how many boxes of the order cover it
};

int count_poor_blocks(const std::vector<ResolvedBox>& order, OrderMemo& memo) {
  Tally t;
  for (int p = 0; p < static_cast<int>(order.size()); ++p) {
    t.add(memo.measure_at(order, p), memo.context().thresholds);
  }
  return t.poor;
}

int raise_poor_blocks(std::vector<ResolvedBox>& order, OrderMemo& memo) {
  int moves = 0;
  OrderMeasures measures(order, memo);
  for (bool moved = true; moved;) {
    moved = false;
    for (int p = 0; p < static_cast<int>(order.size()); ++p) {
      if (!is_poor(measures.at(p), memo.context().thresholds)) continue;
      if (std::optional<Candidate> c = best_raise(order, p, memo, measures)) {
        order = std::move(c->order);
        measures.forget();
        ++moves;
        moved = true;
      }
    }
  }
  return moves;
}

int merge_same_direction(std::vector<ResolvedBox>& order, OrderMemo& memo) {
  int merges = 0;
  MergeTries tries(order, *memo.context().checks);
  while (const std::optional<MergeTries::Best> best = tries.best(order, memo)) {
    tries.apply(order, *best);
    ++merges;
  }
  return merges;
}

}  // namespace

ImproveStats improve_order(std::vector<ResolvedBox>& order, const ImproveContext& context,
                           const ImproveSteps& steps) {
  OrderMemo memo(context);
  ImproveStats stats;
  if (steps.reorder) stats.reordered += raise_poor_blocks(order, memo);
  if (steps.merge && context.checks != nullptr) {
    stats.merged = merge_same_direction(order, memo);
    if (steps.reorder) stats.reordered += raise_poor_blocks(order, memo);
  }
  stats.poor_blocks = count_poor_blocks(order, memo);
  return stats;
}

}  // namespace hfb
