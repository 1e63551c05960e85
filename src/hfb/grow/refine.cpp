#include "hfb/grow/refine.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace hfb {
namespace {

using Edge = std::pair<int, int>;
Edge edge_key(int a, int b) {
  return a < b ? Edge{a, b} : Edge{b, a};
}

int marked_edge_count(const Triangle& t, const std::map<Edge, int>& marked) {
  int count = 0;
  for (int i = 0; i < 3; ++i) count += marked.count(edge_key(t[i], t[(i + 1) % 3])) ? 1 : 0;
  return count;
}

// Marks the edges of the selected faces, then promotes faces with two or three marked edges
// until no face has two: the remaining faces split 1-to-4, 1-to-2 or not at all.
std::map<Edge, int> edges_to_split(const Mesh& mesh, const std::vector<int>& selected) {
  std::map<Edge, int> marked;
  const auto mark_all = [&](const Triangle& t) {
    for (int i = 0; i < 3; ++i) marked.emplace(edge_key(t[i], t[(i + 1) % 3]), -1);
  };
  for (int f : selected) mark_all(mesh.faces[f]);
  for (bool changed = true; changed;) {
    changed = false;
    for (const Triangle& t : mesh.faces) {
      if (marked_edge_count(t, marked) == 2) {
        mark_all(t);
        changed = true;
      }
    }
  }
  return marked;
}

}  // namespace

RefineResult refine_faces(const Mesh& mesh, const std::vector<int>& selected) {
  RefineResult result;
  result.mesh.vertices = mesh.vertices;
  std::map<Edge, int> midpoint = edges_to_split(mesh, selected);
  for (auto& [edge, index] : midpoint) {
    index = static_cast<int>(result.mesh.vertices.size());
    result.mesh.vertices.push_back(0.5 * (mesh.vertices[edge.first] + mesh.vertices[edge.second]));
  }
  for (const Triangle& t : mesh.faces) {
    std::array<int, 3> mid{};
    int split = 0;
    for (int i = 0; i < 3; ++i) {
      const auto it = midpoint.find(edge_key(t[i], t[(i + 1) % 3]));
      mid[i] = it == midpoint.end() ? -1 : it->second;
      split += mid[i] >= 0 ? 1 : 0;
    }
    if (split == 0) {
      result.mesh.faces.push_back(t);
    } else if (split == 3) {
      ++result.split_faces;
      for (int i = 0; i < 3; ++i) result.mesh.faces.push_back({t[i], mid[i], mid[(i + 2) % 3]});
      result.mesh.faces.push_back({mid[0], mid[1], mid[2]});
    } else {
      ++result.bisected_faces;
      const int i = static_cast<int>(
          std::find_if(mid.begin(), mid.end(), [](int m) { return m >= 0; }) - mid.begin());
      // Edge (t[i], t[i+1]) is split; join its midpoint to the opposite corner.
      result.mesh.faces.push_back({t[i], mid[i], t[(i + 2) % 3]});
      result.mesh.faces.push_back({mid[i], t[(i + 1) % 3], t[(i + 2) % 3]});
    }
  }
  return result;
}

}  // namespace hfb
