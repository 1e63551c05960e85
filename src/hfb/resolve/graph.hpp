// Directed-graph algorithms for overlap resolution: elementary cycles, the edges that lie on
// some cycle, and a topological order that takes the smallest available vertex first.
#pragma once

#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

namespace hfb {

/// Adjacency lists: graph[u] holds the heads of u's out-edges.
using Digraph = std::vector<std::vector<int>>;

/// The elementary cycles (each as its vertex sequence, starting at its smallest vertex), at
/// most `max_cycles` of them; Boost's hawick_circuits (Johnson-style enumeration).
std::vector<std::vector<int>> elementary_cycles(const Digraph& graph, std::size_t max_cycles);

/// Every edge that lies on at least one cycle: the edges inside strongly connected components.
/// The same set as the union of all elementary cycles' edges, without enumerating them.
std::vector<std::pair<int, int>> edges_on_cycles(const Digraph& graph);

/// Kahn's algorithm on the reversed graph: for every edge u -> v, v comes before u. Among the
/// available vertices the one with the smallest `size(v, ordered)` goes first (ties: smaller
/// index), where `ordered` is the order so far. Returns an empty vector when the graph has a
/// cycle.
std::vector<int> reverse_topological_order(
    const Digraph& graph, const std::function<double(int, const std::vector<int>&)>& size);

}  // namespace hfb
