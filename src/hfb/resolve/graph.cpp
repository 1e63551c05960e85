#include "hfb/resolve/graph.hpp"

#include <algorithm>
#include <limits>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/hawick_circuits.hpp>
#include <boost/graph/strong_components.hpp>

namespace hfb {
namespace {

using BoostGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;

BoostGraph to_boost(const Digraph& graph) {
  BoostGraph g(graph.size());
  for (std::size_t u = 0; u < graph.size(); ++u) {
    for (int v : graph[u]) boost::add_edge(u, static_cast<std::size_t>(v), g);
  }
  return g;
}

struct StopEnumeration {};

// Collects cycles and stops the enumeration once enough are found.
struct CycleCollector {
  std::vector<std::vector<int>>* cycles;
  std::size_t max_cycles;
  template <class Path, class Graph>
  void cycle(const Path& path, const Graph&) const {
    if (cycles->size() == max_cycles) throw StopEnumeration{};
    cycles->emplace_back(path.begin(), path.end());
  }
};

}  // namespace

std::vector<std::vector<int>> elementary_cycles(const Digraph& graph, std::size_t max_cycles) {
  std::vector<std::vector<int>> cycles;
  if (max_cycles == 0) return cycles;
  try {
    boost::hawick_unique_circuits(to_boost(graph), CycleCollector{&cycles, max_cycles});
  } catch (const StopEnumeration&) {
  }
  return cycles;
}

std::vector<std::pair<int, int>> edges_on_cycles(const Digraph& graph) {
  const BoostGraph g = to_boost(graph);
  std::vector<int> component(graph.size());
  boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(), boost::get(boost::vertex_index, g)));
  std::vector<std::pair<int, int>> edges;
  for (int u = 0; u < static_cast<int>(graph.size()); ++u) {
    for (int v : graph[u]) {
      if (component[u] == component[v]) edges.emplace_back(u, v);
    }
  }
  return edges;
}

std::vector<int> reverse_topological_order(
    const Digraph& graph, const std::function<double(int, const std::vector<int>&)>& size) {
  const int n = static_cast<int>(graph.size());
  std::vector<int> pending_successors(n);
  std::vector<std::vector<int>> predecessors(n);
  for (int u = 0; u < n; ++u) {
    pending_successors[u] = static_cast<int>(graph[u].size());
    for (int v : graph[u]) predecessors[v].push_back(u);
  }
  std::vector<char> done(n, 0);
  std::vector<int> order;
  order.reserve(n);
  while (static_cast<int>(order.size()) < n) {
    int best = -1;
    double best_size = std::numeric_limits<double>::infinity();
    for (int v = 0; v < n; ++v) {
      if (done[v] || pending_successors[v] > 0) continue;
      const double s = size(v, order);
      if (best < 0 || s < best_size) {
        best = v;
        best_size = s;
      }
    }
    if (best < 0) return {};  // a cycle: nothing is available
    done[best] = 1;
    order.push_back(best);
    for (int u : predecessors[best]) --pending_successors[u];
  }
  return order;
}

}  // namespace hfb
