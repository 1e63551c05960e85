#include "hfb/grow/patches.hpp"

#include <algorithm>
#include <cassert>
#include <map>
#include <utility>

#include "hfb/core/disjoint_sets.hpp"
#include "hfb/grow/obstacles.hpp"

namespace hfb {
namespace {

// Whether face f lies (at least partly) inside the box: inside it closed, or meeting its
// open interior.
bool in_box(const Mesh& mesh, int f, const Box& box) {
  const Box b = face_box(mesh, f);
  if (!b.intersects(box)) return false;
  if ((b.lo.array() >= box.lo.array()).all() && (b.hi.array() <= box.hi.array()).all()) return true;
  const Triangle& t = mesh.faces[f];
  return triangle_meets_open_box({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]},
                                 box);
}

// The position of face f in `faces` (increasing), -1 if absent.
int slot_of(const std::vector<int>& faces, int f) {
  const auto it = std::lower_bound(faces.begin(), faces.end(), f);
  return it != faces.end() && *it == f ? static_cast<int>(it - faces.begin()) : -1;
}

// `faces` joined across the edges they share, by position in `faces`. A per-thread table of
// positions (reset after use) finds a neighbour's in constant time: boxes hold up to every face.
DisjointSets join_across_edges(const std::vector<int>& faces,
                               const std::vector<std::array<int, 3>>& neighbours) {
  thread_local std::vector<int> position;
  if (position.size() < neighbours.size()) position.assign(neighbours.size(), -1);
  for (int i = 0; i < static_cast<int>(faces.size()); ++i) position[faces[i]] = i;
  DisjointSets sets(faces.size());
  for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
    for (int g : neighbours[faces[i]]) {
      if (g >= 0 && position[g] >= 0) sets.unite(i, position[g]);
    }
  }
  for (int f : faces) position[f] = -1;
  return sets;
}

bool one_component(const std::vector<int>& faces,
                   const std::vector<std::array<int, 3>>& neighbours) {
  DisjointSets sets = join_across_edges(faces, neighbours);
  for (int i = 1; i < static_cast<int>(faces.size()); ++i) {
    if (sets.find(i) != 0) return false;
  }
  return true;
}

}  // namespace

std::vector<std::array<int, 3>> face_neighbours(const Mesh& mesh) {
  std::map<std::pair<int, int>, int> edge_face;
  std::vector<std::array<int, 3>> neighbours(mesh.faces.size(), {-1, -1, -1});
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    for (int i = 0; i < 3; ++i) {
      const int a = mesh.faces[f][i], b = mesh.faces[f][(i + 1) % 3];
      // The opposite half-edge belongs to the neighbour.
      const auto it = edge_face.find({b, a});
      if (it != edge_face.end()) {
        const int g = it->second;
        neighbours[f][i] = g;
        const Triangle& tg = mesh.faces[g];
        for (int j = 0; j < 3; ++j) {
          if (tg[j] == b && tg[(j + 1) % 3] == a) neighbours[g][j] = f;
        }
      } else {
        edge_face.emplace(std::pair{a, b}, f);
      }
    }
  }
  return neighbours;
}

std::vector<Patch> split_into_patches(const Mesh& mesh,
                                      const std::vector<std::array<int, 3>>& neighbours,
                                      const CoverageIndex& coverage, const Box& box, Direction d,
                                      const std::vector<int>& covered) {
  // Covered faces connected among themselves are one patch, whatever else the box holds.
  if (one_component(covered, neighbours)) return {{box, covered}};
  // Faces inside the box, joined across shared edges.
  std::vector<int> inside = coverage.faces_meeting(box);
  inside.erase(
      std::remove_if(inside.begin(), inside.end(), [&](int f) { return !in_box(mesh, f, box); }),
      inside.end());
  DisjointSets parts = join_across_edges(inside, neighbours);
  struct Group {
    Box box;
    std::vector<int> covered;  // increasing, as `covered`
  };
  std::map<int, Group> groups;  // by root, ordered: deterministic
  for (int f : covered) {
    const int i = slot_of(inside, f);
    assert(i >= 0);  // a covered face lies in the closed box
    Group& group = groups[parts.find(i)];
    group.box.extend(face_box(mesh, f));
    group.covered.push_back(f);
  }
  if (groups.size() <= 1) return {{box, covered}};
  std::vector<Patch> patches;
  const int milling = axis_of(d);
  for (const auto& [root, group] : groups) {
    Box narrowed = box;
    for (int axis = 0; axis < 3; ++axis) {
      if (axis == milling) continue;
      narrowed.lo[axis] = group.box.lo[axis];
      narrowed.hi[axis] = group.box.hi[axis];
    }
    std::vector<int> narrowed_covered = coverage.covered_faces(narrowed);
    // A group lying in a wall plane of the box narrows to a flat box, which carries no
    // material and so covers none of its faces: the box then stays whole.
    if (!std::includes(narrowed_covered.begin(), narrowed_covered.end(), group.covered.begin(),
                       group.covered.end())) {
      return {{box, covered}};
    }
    patches.push_back({narrowed, std::move(narrowed_covered)});
  }
  return patches;
}

}  // namespace hfb
