// Greedy merging of touching blocks. Quick exact tests on each block's faces select the pairs
// and directions a union could be valid for; only those get an exact union (corefinement),
// whose rounded mesh is then checked as a block.
#include "hfb/blocks/merge.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <tbb/parallel_for.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/facing.hpp"

namespace hfb {
namespace {

double level(const Vec3& p, Direction d) {
  return sign_of(d) * p[axis_of(d)];
}

// A face lying in a plane perpendicular to d's axis: its vertices share the coordinate.
bool perpendicular(const Mesh& mesh, const Triangle& t, Direction d) {
  const int axis = axis_of(d);
  const double c = mesh.vertices[t[0]][axis];
  return mesh.vertices[t[1]][axis] == c && mesh.vertices[t[2]][axis] == c;
}

// The faces of a block lying in one plane perpendicular to an axis and looking one way.
struct FlatLevel {
  double level = 0.0;  // along the direction they look at
  double area = 0.0;
  Box rect;  // their bounding box (flat along the axis)
};

// What a block offers a union along one direction.
struct DirectionProfile {
  bool possible = true;         // every face against d is perpendicular to d
  double lowest = 0.0;          // lowest vertex level along d
  std::vector<FlatLevel> flat;  // perpendicular faces looking along d, by level
};

struct Profile {
  Box bounds;
  std::array<DirectionProfile, 6> directions;
  [[nodiscard]] const DirectionProfile& along(Direction d) const {
    return directions[static_cast<int>(d)];
  }
};

const FlatLevel* find_level(const std::vector<FlatLevel>& flat, double level) {
  const auto it = std::lower_bound(flat.begin(), flat.end(), level,
                                   [](const FlatLevel& f, double h) { return f.level < h; });
  return it != flat.end() && it->level == level ? &*it : nullptr;
}

std::vector<FlatLevel> flat_levels(const Mesh& mesh, Direction d) {
  std::vector<FlatLevel> flat;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const Triangle& t = mesh.faces[f];
    if (!perpendicular(mesh, t, d) || facing_sign(mesh, f, d) <= 0) continue;
    FlatLevel face{level(mesh.vertices[t[0]], d), 0.5 * area_vector(mesh, f).norm(), {}};
    for (int v : t) face.rect.extend(mesh.vertices[v]);
    flat.push_back(face);
  }
  std::sort(flat.begin(), flat.end(),
            [](const FlatLevel& a, const FlatLevel& b) { return a.level < b.level; });
  std::vector<FlatLevel> merged;
  for (const FlatLevel& f : flat) {
    if (merged.empty() || merged.back().level != f.level) {
      merged.push_back(f);
    } else {
      merged.back().area += f.area;
      merged.back().rect.extend(f.rect);
    }
  }
  return merged;
}

Profile profile(const Mesh& mesh, double overhang_degrees) {
  Profile p;
  p.bounds = bounding_box(mesh);
  for (Direction d : all_directions) {
    DirectionProfile& dp = p.directions[static_cast<int>(d)];
    dp.lowest = sign_of(d) > 0 ? p.bounds.lo[axis_of(d)] : -p.bounds.hi[axis_of(d)];
    for (int f = 0; f < static_cast<int>(mesh.faces.size()) && dp.possible; ++f) {
      dp.possible =
          !faces_against(mesh, f, d, overhang_degrees) || perpendicular(mesh, mesh.faces[f], d);
    }
    dp.flat = flat_levels(mesh, d);
  }
  return p;
}

bool contains(const Box& outer, const Box& inner) {
  return outer.contains(inner.lo) && outer.contains(inner.hi);
}

// Each face of `a` against d must end up in the union's base plane or be glued to faces of
// `b` looking along d in the same plane (faces of the union only come from the two blocks):
// their bounding box and area must hold a's there.
bool glued_or_in_base(const Profile& a, const Profile& b, Direction d, double base) {
  const std::vector<FlatLevel>& against = a.along(opposite(d)).flat;
  return std::all_of(against.begin(), against.end(), [&](const FlatLevel& g) {
    const double h = -g.level;
    if (h == base) return true;
    const FlatLevel* glue = find_level(b.along(d).flat, h);
    return glue != nullptr && contains(glue->rect, g.rect) && g.area <= glue->area * (1 + 1e-9);
  });
}

// The blocks share a patch of a plane (their faces there overlap with positive area).
bool in_contact(const Profile& a, const Profile& b) {
  for (Direction d : all_directions) {
    const int axis = axis_of(d);
    for (const FlatLevel& f : a.along(d).flat) {
      const FlatLevel* g = find_level(b.along(opposite(d)).flat, -f.level);
      if (g == nullptr) continue;
      const Box common = f.rect.intersection(g->rect);
      Vec3 extent = common.extent();
      extent[axis] = 1.0;
      if (!common.empty() && extent.prod() > 0.0) return true;
    }
  }
  return false;
}

// Directions the union of a and b could be valid for, the larger block's direction first,
// then the smaller one's, then the others in order.
std::vector<Direction> possible_directions(const Profile& a, const Profile& b,
                                           const std::array<Direction, 2>& preferred,
                                           const Box& hull, const SizeLimits& limits) {
  std::vector<Direction> order(preferred.begin(), preferred.end());
  for (Direction d : all_directions) {
    if (d != preferred[0] && d != preferred[1]) order.push_back(d);
  }
  order.erase(std::unique(order.begin(), order.end()), order.end());
  std::vector<Direction> result;
  for (Direction d : order) {
    if (!a.along(d).possible || !b.along(d).possible || !limits.admits(hull, d)) continue;
    const double base = std::min(a.along(d).lowest, b.along(d).lowest);
    if (glued_or_in_base(a, b, d, base) && glued_or_in_base(b, a, d, base)) result.push_back(d);
  }
  return result;
}

std::optional<Mesh> exact_union(const Mesh& a, const Mesh& b) {
  cgal::ExactMesh ea = cgal::to_surface_mesh<cgal::ExactMesh>(a);
  cgal::ExactMesh eb = cgal::to_surface_mesh<cgal::ExactMesh>(b);
  cgal::ExactMesh result;
  try {
    if (!CGAL::Polygon_mesh_processing::corefine_and_compute_union(ea, eb, result)) {
      return std::nullopt;
    }
  } catch (const std::exception&) {  // CGAL's precondition failures on degenerate input
    return std::nullopt;
  }
  return cgal::from_surface_mesh(result);
}

// Strict height field along d on the rounded mesh: faces against d lie in its lowest plane.
bool height_field(const Mesh& mesh, Direction d, double overhang_degrees) {
  double lowest = level(mesh.vertices.front(), d);
  for (const Vec3& p : mesh.vertices) lowest = std::min(lowest, level(p, d));
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    if (!faces_against(mesh, f, d, overhang_degrees)) continue;
    for (int v : mesh.faces[f]) {
      if (level(mesh.vertices[v], d) != lowest) return false;
    }
  }
  return true;
}

// One closed solid piece whose volume is that of the two blocks (their interiors are
// disjoint, so anything else means the union went wrong).
bool sound_union(const Mesh& mesh, double expected_volume) {
  if (mesh.faces.empty()) return false;
  const SolidCheck check = check_solid(mesh);
  if (!check.usable() || check.components.size() != 1 || check.degenerate_faces > 0 ||
      !check.intersections_tested || check.intersecting_face_pairs > 0) {
    return false;
  }
  return std::abs(signed_volume(mesh) - expected_volume) <= 1e-9 * expected_volume;
}

struct Candidate {
  int a = 0, b = 0;  // indices into the blocks, a < b
  std::vector<Direction> directions;
};

struct Merged {
  Mesh mesh;
  Direction direction = Direction::pos_z;
};

std::optional<Merged> try_merge(const Block& a, const Block& b, const Candidate& c,
                                double overhang_degrees) {
  std::optional<Mesh> mesh = exact_union(a.mesh, b.mesh);
  if (!mesh || !sound_union(*mesh, a.volume + b.volume)) return std::nullopt;
  for (Direction d : c.directions) {
    if (height_field(*mesh, d, overhang_degrees)) return Merged{std::move(*mesh), d};
  }
  return std::nullopt;
}

Block merged_block(const Block& a, const Block& b, Merged merged) {
  const Block& first = a.order <= b.order ? a : b;
  const Block& second = a.order <= b.order ? b : a;
  Block block;
  block.mesh = std::move(merged.mesh);
  block.direction = merged.direction;
  const int axis = axis_of(block.direction), sign = sign_of(block.direction);
  const Box bounds = bounding_box(block.mesh);
  block.base = sign > 0 ? bounds.lo[axis] : bounds.hi[axis];
  block.box = a.box;
  block.box.extend(b.box);
  block.order = first.order;
  block.source = first.source;
  block.merged_orders = first.merged_orders;
  block.merged_orders.push_back(second.order);
  block.merged_orders.insert(block.merged_orders.end(), second.merged_orders.begin(),
                             second.merged_orders.end());
  std::sort(block.merged_orders.begin(), block.merged_orders.end());
  block.volume = signed_volume(block.mesh);
  return block;
}

// Pairs whose bounding boxes touch and that pass the quick tests for some direction, the
// smallest block first (then the smaller partner), so slivers find a neighbour first.
std::vector<Candidate> candidates(const std::vector<Block>& blocks,
                                  const std::vector<Profile>& profiles, const MergeRules& rules) {
  std::vector<Candidate> result;
  const int n = static_cast<int>(blocks.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (!profiles[a].bounds.intersects(profiles[b].bounds)) continue;
      if (!in_contact(profiles[a], profiles[b])) continue;
      Box hull = profiles[a].bounds;
      hull.extend(profiles[b].bounds);
      const bool a_larger = blocks[a].volume >= blocks[b].volume;
      const std::array<Direction, 2> preferred{
          a_larger ? blocks[a].direction : blocks[b].direction,
          a_larger ? blocks[b].direction : blocks[a].direction};
      std::vector<Direction> directions =
          possible_directions(profiles[a], profiles[b], preferred, hull, rules.limits);
      if (!directions.empty()) result.push_back({a, b, std::move(directions)});
    }
  }
  const auto key = [&](const Candidate& c) {
    const double va = blocks[c.a].volume, vb = blocks[c.b].volume;
    return std::make_tuple(std::min(va, vb), std::max(va, vb), c.a, c.b);
  };
  std::sort(result.begin(), result.end(),
            [&](const Candidate& x, const Candidate& y) { return key(x) < key(y); });
  return result;
}

}  // namespace

MergeStats merge_blocks(std::vector<Block>& blocks, const MergeRules& rules) {
  MergeStats stats;
  // Stable ids, so that a pair's union is computed once across rounds.
  std::vector<int> ids(blocks.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  int next_id = static_cast<int>(blocks.size());
  std::map<std::pair<int, int>, std::optional<Merged>> tried;
  std::vector<Profile> profiles(blocks.size());
  tbb::parallel_for(0, static_cast<int>(blocks.size()),
                    [&](int i) { profiles[i] = profile(blocks[i].mesh, rules.overhang_degrees); });

  for (;;) {
    const std::vector<Candidate> found = candidates(blocks, profiles, rules);
    std::vector<const Candidate*> fresh;
    for (const Candidate& c : found) {
      if (!tried.contains({ids[c.a], ids[c.b]})) fresh.push_back(&c);
    }
    std::vector<std::optional<Merged>> unions(fresh.size());
    tbb::parallel_for(0, static_cast<int>(fresh.size()), [&](int k) {
      const Candidate& c = *fresh[k];
      unions[k] = try_merge(blocks[c.a], blocks[c.b], c, rules.overhang_degrees);
    });
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      ++stats.unions;
      if (!unions[k]) ++stats.rejected;
      tried[{ids[fresh[k]->a], ids[fresh[k]->b]}] = std::move(unions[k]);
    }

    // Apply the best merges of this round; a block takes part in at most one.
    std::vector<char> used(blocks.size(), 0), removed(blocks.size(), 0);
    int merged_now = 0;
    for (const Candidate& c : found) {
      if (used[c.a] || used[c.b]) continue;
      std::optional<Merged>& result = tried[{ids[c.a], ids[c.b]}];
      if (!result) continue;
      blocks[c.a] = merged_block(blocks[c.a], blocks[c.b], std::move(*result));
      result.reset();  // moved from
      profiles[c.a] = profile(blocks[c.a].mesh, rules.overhang_degrees);
      ids[c.a] = next_id++;
      used[c.a] = used[c.b] = 1;
      removed[c.b] = 1;
      ++merged_now;
    }
    if (merged_now == 0) break;
    stats.merged += merged_now;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      if (removed[i]) continue;
      if (kept != i) {  // a self-move would empty the block
        blocks[kept] = std::move(blocks[i]);
        profiles[kept] = std::move(profiles[i]);
        ids[kept] = ids[i];
      }
      ++kept;
    }
    blocks.resize(kept);
    profiles.resize(kept);
    ids.resize(kept);
  }
  return stats;
}

}  // namespace hfb
