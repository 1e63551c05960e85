#include "hfb/resolve/resolve.hpp"

#include <algorithm>
#include <limits>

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
  double smallest = -std::numeric_limits<double>::infinity();
};

// Of the two ways to cut b2 minus b1, the one whose smallest piece holds the most material.
SplitChoice best_split(const std::vector<WorkingBox>& boxes, int b1, int b2,
                       const MaterialVolume& volume) {
  SplitChoice best;
  const Direction d = boxes[b2].placed.direction;
  for (int first_axis = 0; first_axis < 3; ++first_axis) {
    if (first_axis == axis_of(d)) continue;
    std::vector<Box> pieces =
        split_around(boxes[b2].placed.box, boxes[b1].placed.box, d, first_axis);
    double smallest = std::numeric_limits<double>::infinity();
    for (const Box& p : pieces) {
      const double v = volume(p);
      if (v > 0.0) smallest = std::min(smallest, v);
    }
    if (smallest > best.smallest) best = {b2, std::move(pieces), smallest};
  }
  return best;
}

// Splits one box on a cycle: the edge whose split leaves the largest smallest block (paper 4.3).
void break_one_cycle(std::vector<WorkingBox>& boxes, const std::vector<std::pair<int, int>>& edges,
                     const MaterialVolume& volume) {
  SplitChoice best;
  for (const auto& [b1, b2] : edges) {
    SplitChoice choice = best_split(boxes, b1, b2, volume);
    if (choice.smallest > best.smallest) best = std::move(choice);
  }
  const WorkingBox victim = boxes[best.victim];
  boxes.erase(boxes.begin() + best.victim);
  for (const Box& piece : best.pieces) {
    boxes.push_back({{piece, victim.placed.direction}, victim.source});
  }
}

}  // namespace

double region_material_volume(const Box& box, const std::vector<Box>& removed,
                              const MaterialVolume& volume) {
  // Cells of the arrangement of the removed boxes' planes inside the box.
  std::array<std::vector<double>, 3> planes;
  for (int a = 0; a < 3; ++a) {
    planes[a] = {box.lo[a], box.hi[a]};
    for (const Box& r : removed) {
      for (double p : {r.lo[a], r.hi[a]}) {
        if (box.lo[a] < p && p < box.hi[a]) planes[a].push_back(p);
      }
    }
    std::sort(planes[a].begin(), planes[a].end());
    planes[a].erase(std::unique(planes[a].begin(), planes[a].end()), planes[a].end());
  }
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < planes[0].size(); ++i) {
    for (std::size_t j = 0; j + 1 < planes[1].size(); ++j) {
      for (std::size_t k = 0; k + 1 < planes[2].size(); ++k) {
        const Box cell{Vec3(planes[0][i], planes[1][j], planes[2][k]),
                       Vec3(planes[0][i + 1], planes[1][j + 1], planes[2][k + 1])};
        const Vec3 centre = cell.center();
        const bool kept = std::none_of(removed.begin(), removed.end(),
                                       [&](const Box& r) { return r.contains(centre); });
        if (kept) total += volume(cell);
      }
    }
  }
  return total;
}

ResolveResult resolve_overlaps(const std::vector<PlacedBox>& input, const MaterialProbe& material,
                               const MaterialVolume& volume, const ResolveOptions& options) {
  ResolveResult result;
  std::vector<WorkingBox> boxes;
  for (int i = 0; i < static_cast<int>(input.size()); ++i) boxes.push_back({input[i], i});

  Digraph graph = conflict_graph(placed_boxes(boxes), material);
  for (const auto& out : graph) result.stats.conflict_edges += static_cast<int>(out.size());
  const auto cycles = elementary_cycles(graph, options.max_reported_cycles);
  result.stats.cycles = cycles.size();
  result.stats.cycles_capped = cycles.size() == options.max_reported_cycles;

  for (auto edges = edges_on_cycles(graph); !edges.empty(); edges = edges_on_cycles(graph)) {
    if (result.stats.splits == options.max_splits) {
      throw SolverError("overlap resolution: " + std::to_string(options.max_splits) +
                        " splits did not remove every cycle of the conflict graph; this is a bug");
    }
    break_one_cycle(boxes, edges, volume);
    ++result.stats.splits;
    graph = conflict_graph(placed_boxes(boxes), material);
  }

  // Kahn's order; "smallest" is the material the box would get after the boxes before it.
  const auto remaining_volume = [&](int v, const std::vector<int>& before) {
    std::vector<Box> removed;
    for (int u : before) {
      if (boxes[u].placed.box.overlaps_interior(boxes[v].placed.box)) {
        removed.push_back(boxes[u].placed.box);
      }
    }
    return region_material_volume(boxes[v].placed.box, removed, volume);
  };
  for (int v : reverse_topological_order(graph, remaining_volume)) {
    result.order.push_back({boxes[v].placed.box, boxes[v].placed.direction, boxes[v].source});
  }
  return result;
}

}  // namespace hfb
