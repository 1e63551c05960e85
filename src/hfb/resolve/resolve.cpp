#include "hfb/resolve/resolve.hpp"

#include <algorithm>
#include <limits>
#include <optional>

#include "hfb/core/error.hpp"
#include "hfb/resolve/graph.hpp"
#include "hfb/resolve/split.hpp"

namespace hfb {
namespace {

struct WorkingBox {
  PlacedBox placed;
  int source;
};

std::vector<PlacedBox> placed_boxes(const std::vector<WorkingBox>& boxes) {
  std::vector<PlacedBox> placed;
  placed.reserve(boxes.size());
  for (const WorkingBox& b : boxes) placed.push_back(b.placed);
  return placed;
}

struct SplitChoice {
  int victim = -1;  ///< the box that is split (b2)
  std::vector<Box> pieces;
  int material_pieces = std::numeric_limits<int>::max();  ///< pieces holding material
  double smallest = 0.0;                                  ///< material of the smallest of them

  // Fewer blocks first, then the largest smallest block (paper 4.3).
  [[nodiscard]] bool better_than(const SplitChoice& other) const {
    if (material_pieces != other.material_pieces) return material_pieces < other.material_pieces;
    return smallest > other.smallest;
  }
};

SplitChoice score(int victim, std::vector<Box> pieces, const MaterialVolume& volume,
                  const MaterialProbe& material) {
  SplitChoice choice{victim, std::move(pieces), 0, std::numeric_limits<double>::infinity()};
  for (const Box& p : choice.pieces) {
    const double v = volume(p);
    // A piece too thin for the grid's estimate still becomes a block (a sliver) when it holds
    // material: counting it keeps splits that make slivers from looking cheaper.
    if (v > 0.0 || material.mid_plane_meets_interior(p)) {
      ++choice.material_pieces;
      choice.smallest = std::min(choice.smallest, v);
    }
  }
  return choice;
}

// The best way to cut b2 so that b1's face is no longer inside it: along the milling direction
// around b1 (two orders of the side cuts) or, with `cut_across`, across it at b1's face.
SplitChoice best_split(const std::vector<WorkingBox>& boxes, int b1, int b2,
                       const MaterialVolume& volume, const MaterialProbe& material,
                       bool cut_across) {
  const Box& outer = boxes[b2].placed.box;
  const Box& inner = boxes[b1].placed.box;
  const Direction d = boxes[b2].placed.direction;
  SplitChoice best;
  for (int first_axis = 0; first_axis < 3; ++first_axis) {
    if (first_axis == axis_of(d)) continue;
    SplitChoice choice = score(b2, split_around(outer, inner, d, first_axis), volume, material);
    if (choice.better_than(best)) best = std::move(choice);
  }
  if (cut_across) {
    SplitChoice choice = score(b2, split_across(outer, inner, d), volume, material);
    if (choice.better_than(best)) best = std::move(choice);
  }
  return best;
}

// Splits one box on a cycle: of every edge on a cycle and every way to cut, the one that makes
// the fewest blocks, then the largest smallest block. Returns the index the split box had (the
// pieces are appended). A way to cut depends only on the two boxes and b2's direction, and the
// cycles offer most pairs again after each split: `known` keeps what each pair gave.
int break_one_cycle(std::vector<WorkingBox>& boxes, const std::vector<std::pair<int, int>>& edges,
                    const MaterialVolume& volume, const MaterialProbe& material, bool cut_across,
                    BoxSetMemo<SplitChoice>& known) {
  SplitChoice best;
  for (const auto& edge : edges) {
    const int b1 = edge.first, b2 = edge.second;  // a lambda below uses them
    const PlacedBox& outer = boxes[b2].placed;
    SplitChoice choice = remembered(
        known, box_set_key({static_cast<int>(outer.direction)}, outer.box, {boxes[b1].placed.box}),
        [&] { return best_split(boxes, b1, b2, volume, material, cut_across); });
    choice.victim = b2;
    if (choice.better_than(best)) best = std::move(choice);
  }
  const WorkingBox victim = boxes[best.victim];
  boxes.erase(boxes.begin() + best.victim);
  for (const Box& piece : best.pieces) {
    boxes.push_back({{piece, victim.placed.direction}, victim.source});
  }
  return best.victim;
}

// Kahn's order of the acyclic graph; "smallest" is the material a box would get after the
// boxes before it. That changes only when a box overlapping it joins the order, so a box is
// measured again only then: Kahn's asks about every available box at every step.
std::vector<int> processing_order(const std::vector<WorkingBox>& boxes, const Digraph& graph,
                                  const MaterialVolume& volume) {
  std::vector<std::optional<double>> known(boxes.size());
  std::vector<std::size_t> seen(boxes.size(), 0);  // how many boxes before it `known` took in
  const auto remaining_volume = [&](int v, const std::vector<int>& before) {
    const Box& box = boxes[v].placed.box;
    const auto overlapping = [&](int u) { return boxes[u].placed.box.overlaps_interior(box); };
    if (!known[v] || std::any_of(before.begin() + static_cast<std::ptrdiff_t>(seen[v]),
                                 before.end(), overlapping)) {
      std::vector<Box> removed;
      for (int u : before) {
        if (overlapping(u)) removed.push_back(boxes[u].placed.box);
      }
      known[v] = measure_region(box, removed, volume).volume;
    }
    seen[v] = before.size();
    return *known[v];
  };
  return reverse_topological_order(graph, remaining_volume);
}

// Paper 4.4 after the order is found (improve.hpp).
void improve(ResolveResult& result, ConflictCache& conflicts, const MaterialVolume& volume,
             const ResolveOptions& options, const SnapContext* snap) {
  const ImproveContext context{
      conflicts,
      volume,
      {std::max(options.tiny_volume, 0.0), std::max(options.narrow_width, 0.0)},
      snap};
  const ImproveStats stats = improve_order(result.order, context, {options.reorder, options.merge});
  result.stats.reordered = stats.reordered;
  result.stats.merged = stats.merged;
  result.stats.poor_blocks = stats.poor_blocks;
}

}  // namespace

ResolveOptions ResolveOptions::with_grid_defaults(double spacing) const {
  ResolveOptions filled = *this;
  if (filled.snap.distance < 0.0) filled.snap.distance = spacing;
  if (filled.tiny_volume < 0.0) filled.tiny_volume = 8.0 * spacing * spacing * spacing;
  if (filled.narrow_width < 0.0) filled.narrow_width = 2.0 * spacing;
  return filled;
}

ResolveResult resolve_overlaps(const std::vector<PlacedBox>& input, const MaterialProbe& material,
                               const MaterialVolume& volume, const ResolveOptions& options,
                               const SnapContext* snap) {
  ResolveResult result;
  std::vector<PlacedBox> placed = input;
  if (snap != nullptr) result.stats.snap = snap_and_shrink(placed, *snap, options.snap);
  std::vector<WorkingBox> boxes;
  boxes.reserve(placed.size());
  for (int i = 0; i < static_cast<int>(placed.size()); ++i) boxes.push_back({placed[i], i});

  ConflictCache conflicts(material);
  BoxSetMemo<SplitChoice> known_splits;
  Digraph graph = conflict_graph(placed_boxes(boxes), conflicts);
  for (const auto& out : graph) result.stats.conflict_edges += static_cast<int>(out.size());
  const auto cycles = elementary_cycles(graph, options.max_reported_cycles);
  result.stats.cycles = cycles.size();
  result.stats.cycles_capped = cycles.size() == options.max_reported_cycles;

  for (auto edges = edges_on_cycles(graph); !edges.empty(); edges = edges_on_cycles(graph)) {
    if (result.stats.splits == options.max_splits) {
      throw SolverError("overlap resolution: " + std::to_string(options.max_splits) +
                        " splits did not remove every cycle of the conflict graph; this is a bug");
    }
    const int split =
        break_one_cycle(boxes, edges, volume, material, options.cut_across, known_splits);
    ++result.stats.splits;
    replace_conflict_node(graph, split, placed_boxes(boxes), conflicts);
  }

  for (int v : processing_order(boxes, graph, volume)) {
    result.order.push_back({boxes[v].placed.box, boxes[v].placed.direction, boxes[v].source});
  }
  improve(result, conflicts, volume, options, snap);
  return result;
}

}  // namespace hfb
