// Greedy merging of touching blocks. Quick exact tests on each block's faces select the pairs
// and directions a union could be valid for; only those get an exact union (corefinement),
// whose rounded mesh is then checked as a block.
#include "hfb/blocks/merge.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>

#include <tbb/parallel_for.h>

#include "hfb/blocks/region_clip.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/mesh/facing.hpp"
#include "hfb/mesh/repair.hpp"
#include "hfb/mesh/topology.hpp"
#include "hfb/mesh/unite.hpp"

namespace hfb {
namespace {

// A union clipped from the solid may have at most this many grid cells (else: corefinement).
constexpr std::size_t max_union_cells = 1 << 20;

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

// Each face of `a` against d must end up in the union's base plane or be glued to faces of
// `b` looking along d in the same plane (faces of the union only come from the two blocks):
// their bounding box and area must hold a's there.
bool glued_or_in_base(const Profile& a, const Profile& b, Direction d, double base) {
  const std::vector<FlatLevel>& against = a.along(opposite(d)).flat;
  return std::all_of(against.begin(), against.end(), [&](const FlatLevel& g) {
    const double h = -g.level;
    if (h == base) return true;
    const FlatLevel* glue = find_level(b.along(d).flat, h);
    return glue != nullptr && glue->rect.contains(g.rect) && g.area <= glue->area * (1 + 1e-9);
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
  bool clipped = false;  // clipped from the solid (else corefined)
};

// `mesh` with every chain of vertices closer than `tolerance` (on every axis) welded into one,
// a vertex of `original` when the chain has one, and the faces that collapsed removed.
Mesh welded(const Mesh& mesh, const Mesh& first, const Mesh& second, double tolerance) {
  std::set<std::array<double, 3>> original;
  for (const Mesh* m : {&first, &second}) {
    for (const Vec3& p : m->vertices) original.insert({p.x(), p.y(), p.z()});
  }
  const int n = static_cast<int>(mesh.vertices.size());
  const std::vector<int> chain = close_vertex_chains(mesh, tolerance);
  // The keeper of each chain: an original vertex, else its first member.
  std::vector<int> keeper(n, -1);
  for (int v = 0; v < n; ++v) {
    const Vec3& p = mesh.vertices[v];
    int& k = keeper[chain[v]];
    if (k < 0 ||
        (!original.contains({mesh.vertices[k].x(), mesh.vertices[k].y(), mesh.vertices[k].z()}) &&
         original.contains({p.x(), p.y(), p.z()}))) {
      k = v;
    }
  }
  Mesh out = mesh;
  for (Triangle& t : out.faces) {
    for (int& v : t) v = keeper[chain[v]];
  }
  remove_degenerate_faces(out);
  remove_unreferenced_vertices(out);
  return out;
}

// A clip that is one closed solid: the clipper's defects cover closedness, manifoldness, zero
// areas and crossings.
bool one_sound_solid(const ClippedSolid& cut) {
  return cut.defects.ok() && !cut.mesh.faces.empty() &&
         topology::face_components(cut.mesh, topology::build_edge_table(cut.mesh)).count == 1;
}

// The cells of both blocks (those of their union, Block::cells); empty unless both are known.
std::vector<Box> joined_cells(const Block& a, const Block& b) {
  if (a.cells.empty() || b.cells.empty()) return {};
  std::vector<Box> cells = a.cells;
  cells.insert(cells.end(), b.cells.begin(), b.cells.end());
  return cells;
}

// The solid inside the cells of both blocks, which is exactly their union (Block::cells):
// one clip of the solid, with no coplanar contact faces for a boolean to intersect.
std::optional<Mesh> clipped_union(const RegionClipper& solid, const Block& a, const Block& b) {
  const std::optional<Region> region = Region::union_of(joined_cells(a, b), max_union_cells);
  if (!region) return std::nullopt;
  ClippedSolid cut = solid.clip(*region);
  const double volume = a.volume + b.volume;
  if (!one_sound_solid(cut) || std::abs(signed_volume(cut.mesh) - volume) > 1e-9 * volume) {
    return std::nullopt;
  }
  return std::move(cut.mesh);
}

// The union of two blocks as a sound mesh (direction not yet chosen): clipped from the solid
// when both blocks' cells are known and that clip is sound, else by corefinement.
std::optional<Merged> sound_union_of(const Block& a, const Block& b, const RegionClipper* solid) {
  const double volume = a.volume + b.volume;
  if (solid != nullptr && !a.cells.empty() && !b.cells.empty()) {
    std::optional<Mesh> mesh = clipped_union(*solid, a, b);
    if (mesh) return Merged{std::move(*mesh), a.direction, true};
  }
  // A block cut from a box whose clip has a pinched vertex or crossing faces is no block (the
  // validator rejects its candidate set); corefinement must not see it: it can loop forever on
  // either (a cut block of a turned, thin hollow sphere kept it busy for over 10 minutes).
  if (!check_solid(a.mesh).usable() || !check_solid(b.mesh).usable()) return std::nullopt;
  std::optional<Mesh> mesh = exact_union({&a.mesh, &b.mesh});
  if (!mesh) return std::nullopt;
  *mesh = in_canonical_order(*mesh);
  if (!sound_union(*mesh, volume)) {
    // Rounding can fold a new vertex a few ulps from an old one onto it.
    *mesh = welded(*mesh, a.mesh, b.mesh, 1e-12 * bounding_box(*mesh).diagonal());
    if (!sound_union(*mesh, volume)) return std::nullopt;
  }
  return Merged{std::move(*mesh), a.direction, false};
}

std::optional<Merged> try_merge(const Block& a, const Block& b, const Candidate& c,
                                double overhang_degrees, const RegionClipper* solid) {
  std::optional<Merged> merged = sound_union_of(a, b, solid);
  if (!merged) return std::nullopt;
  for (Direction d : c.directions) {
    if (height_field(merged->mesh, d, overhang_degrees)) {
      merged->direction = d;
      return merged;
    }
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
  block.cells = joined_cells(a, b);
  return block;
}

// The directions in which the union of x and y passes the quick tests (none: not a pair).
std::vector<Direction> pair_directions(const Block& x, const Profile& px, const Block& y,
                                       const Profile& py, const MergeRules& rules) {
  if (!px.bounds.intersects(py.bounds) || !in_contact(px, py)) return {};
  Box hull = px.bounds;
  hull.extend(py.bounds);
  const bool x_larger = x.volume >= y.volume;
  const std::array<Direction, 2> preferred{x_larger ? x.direction : y.direction,
                                           x_larger ? y.direction : x.direction};
  return possible_directions(px, py, preferred, hull, rules.limits);
}

// Pairs that pass the quick tests for some direction, the smallest block first (then the
// smaller partner), so slivers find a neighbour first.
std::vector<Candidate> candidates(const std::vector<Block>& blocks,
                                  const std::vector<Profile>& profiles, const MergeRules& rules) {
  std::vector<Candidate> result;
  const int n = static_cast<int>(blocks.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      std::vector<Direction> directions =
          pair_directions(blocks[a], profiles[a], blocks[b], profiles[b], rules);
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

// The closed part of `mesh` on one side of the plane p[axis] = c (side 0: below; `clipper`,
// the exact region clipper of `mesh` without snapping, so the part is the block to the last
// bit); nullopt unless it is one sound solid.
std::optional<Mesh> part_on_side(const RegionClipper& clipper, const Mesh& mesh, int axis, double c,
                                 int side) {
  Box half = bounding_box(mesh);
  const Vec3 margin = half.extent().array() + 1.0;
  half.lo -= margin;
  half.hi += margin;
  (side == 0 ? half.hi : half.lo)[axis] = c;
  ClippedSolid cut = clipper.clip(Region(half, {}));
  if (!one_sound_solid(cut)) return std::nullopt;
  return std::move(cut.mesh);
}

// Per face of a block: its extent and the directions it rules out for any part holding it
// (it faces against them and is not perpendicular to them), to discard split planes before
// clipping: a part keeps every face reaching into its side.
struct FaceSides {
  std::vector<Box> extents;
  std::vector<std::uint8_t> ruled_out;  // bit d: Direction d

  FaceSides(const Mesh& mesh, double overhang_degrees) {
    for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
      Box extent;
      for (int v : mesh.faces[f]) extent.extend(mesh.vertices[v]);
      std::uint8_t bits = 0;
      for (Direction d : all_directions) {
        if (faces_against(mesh, f, d, overhang_degrees) && !perpendicular(mesh, mesh.faces[f], d))
          bits |= static_cast<std::uint8_t>(1u << static_cast<int>(d));
      }
      extents.push_back(extent);
      ruled_out.push_back(bits);
    }
  }

  // Directions that the faces reaching into one side of p[axis] = c rule out (side 0: below):
  // the part on that side keeps them, cut or whole, with their normals.
  [[nodiscard]] std::uint8_t ruled_out_on(int axis, double c, int side) const {
    std::uint8_t bits = 0;
    for (std::size_t f = 0; f < extents.size(); ++f) {
      if (side == 0 ? extents[f].lo[axis] < c : extents[f].hi[axis] > c) bits |= ruled_out[f];
    }
    return bits;
  }
};

// The parts of `cells` on one side of p[axis] = c (side 0: below), without empty ones.
std::vector<Box> cells_on_side(const std::vector<Box>& cells, int axis, double c, int side) {
  std::vector<Box> kept;
  for (Box cell : cells) {
    (side == 0 ? cell.hi : cell.lo)[axis] =
        side == 0 ? std::min(cell.hi[axis], c) : std::max(cell.lo[axis], c);
    if (cell.lo[axis] < cell.hi[axis]) kept.push_back(cell);
  }
  return kept;
}

// Greedy merging over a working set of blocks with their profiles.
class Merger {
 public:
  Merger(std::vector<Block>& blocks, const MergeRules& rules, const Mesh* solid)
      : blocks_(blocks), rules_(rules), profiles_(blocks.size()), ids_(blocks.size()) {
    // The clipper that cut the blocks (build_blocks: the default snap tolerance).
    if (solid != nullptr) solid_ = std::make_unique<RegionClipper>(*solid);
    std::iota(ids_.begin(), ids_.end(), 0);
    next_id_ = static_cast<int>(ids_.size());
    tbb::parallel_for(0, static_cast<int>(blocks_.size()),
                      [&](int i) { profiles_[i] = profile(blocks_[i].mesh, overhang()); });
  }

  MergeStats run() {
    for (;;) {
      merge_pairs();
      if (!split_a_sliver()) return stats_;
    }
  }

 private:
  [[nodiscard]] double overhang() const { return rules_.overhang_degrees; }

  // Rounds of pairwise merges until none applies.
  void merge_pairs() {
    for (;;) {
      const std::vector<Candidate> found = candidates(blocks_, profiles_, rules_);
      compute_unions(found);
      // Apply the best merges of this round; a block takes part in at most one.
      std::vector<char> used(blocks_.size(), 0), removed(blocks_.size(), 0);
      int merged_now = 0;
      for (const Candidate& c : found) {
        if (used[c.a] || used[c.b]) continue;
        std::optional<Merged>& result = tried_[{ids_[c.a], ids_[c.b]}];
        if (!result) continue;
        replace(c.a, merged_block(blocks_[c.a], blocks_[c.b], std::move(*result)));
        result.reset();  // moved from
        used[c.a] = used[c.b] = 1;
        removed[c.b] = 1;
        ++merged_now;
      }
      if (merged_now == 0) return;
      stats_.merged += merged_now;
      remove(removed);
    }
  }

  // The unions of the candidates not tried before, in parallel.
  void compute_unions(const std::vector<Candidate>& found) {
    std::vector<const Candidate*> fresh;
    for (const Candidate& c : found) {
      if (!tried_.contains({ids_[c.a], ids_[c.b]})) fresh.push_back(&c);
    }
    std::vector<std::optional<Merged>> unions(fresh.size());
    tbb::parallel_for(0, static_cast<int>(fresh.size()), [&](int k) {
      const Candidate& c = *fresh[k];
      unions[k] = try_merge(blocks_[c.a], blocks_[c.b], c, overhang(), solid_.get());
    });
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      ++stats_.unions;
      if (!unions[k]) ++stats_.rejected;
      if (unions[k] && unions[k]->clipped) ++stats_.clipped;
      tried_[{ids_[fresh[k]->a], ids_[fresh[k]->b]}] = std::move(unions[k]);
    }
  }

  // The smallest block under rules.split_below that no neighbour takes whole but that splits,
  // by one plane along its direction where a neighbour's extent ends, into two parts that
  // neighbours take: it is replaced by those merges. Returns whether a block went.
  bool split_a_sliver() {
    std::vector<int> small;
    for (int t = 0; t < static_cast<int>(blocks_.size()); ++t) {
      if (blocks_[t].volume < rules_.split_below) small.push_back(t);
    }
    std::sort(small.begin(), small.end(), [&](int a, int b) {
      return std::make_pair(blocks_[a].volume, a) < std::make_pair(blocks_[b].volume, b);
    });
    for (int t : small) {
      if (!failed_splits_.contains(ids_[t]) && split_into_neighbours(t)) return true;
      failed_splits_.insert(ids_[t]);
    }
    return false;
  }

  // Planes along block t's direction where the extent of a block it touches ends inside it.
  std::vector<std::pair<int, double>> split_planes(int t) const {
    std::vector<std::pair<int, double>> planes;
    const Box& own = profiles_[t].bounds;
    for (int j = 0; j < static_cast<int>(blocks_.size()); ++j) {
      if (j == t || !in_contact(profiles_[t], profiles_[j])) continue;
      for (int axis = 0; axis < 3; ++axis) {
        if (axis == axis_of(blocks_[t].direction)) continue;
        for (double c : {profiles_[j].bounds.lo[axis], profiles_[j].bounds.hi[axis]}) {
          if (own.lo[axis] < c && c < own.hi[axis]) planes.emplace_back(axis, c);
        }
      }
    }
    std::sort(planes.begin(), planes.end());
    planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
    return planes;
  }

  // Some block touching t on the given side of p[axis] = c could take that side's part in a
  // direction the part's own faces (those wholly on the side) do not rule out.
  bool side_may_merge(int t, const FaceSides& faces, int axis, double c, int side) const {
    const std::uint8_t ruled_out = faces.ruled_out_on(axis, c, side);
    for (int j = 0; j < static_cast<int>(blocks_.size()); ++j) {
      const Box& other = profiles_[j].bounds;
      if (j == t || (side == 0 ? other.lo[axis] >= c : other.hi[axis] <= c)) continue;
      if (!in_contact(profiles_[t], profiles_[j])) continue;
      for (Direction d : all_directions) {
        if (!(ruled_out & (1u << static_cast<int>(d))) && profiles_[j].along(d).possible)
          return true;
      }
    }
    return false;
  }

  // A part of a split block, with its profile; empty when the split failed or the part has
  // no neighbour passing the quick tests.
  struct Part {
    Block block;
    Profile profile;
  };

  // Both parts of block t split at (axis, c), when each has a possible taker (the second
  // part is not clipped when the first has none) and their volumes add up to the block's.
  std::optional<std::array<Part, 2>> split_parts(const RegionClipper& clipper, int t, int axis,
                                                 double c) const {
    std::array<Part, 2> parts{Part{blocks_[t], {}}, Part{blocks_[t], {}}};
    for (int k = 0; k < 2; ++k) {
      std::optional<Mesh> mesh = part_on_side(clipper, blocks_[t].mesh, axis, c, k);
      if (!mesh) return std::nullopt;
      parts[k].block.mesh = std::move(*mesh);
      parts[k].block.cells = cells_on_side(blocks_[t].cells, axis, c, k);
      parts[k].block.volume = signed_volume(parts[k].block.mesh);
      parts[k].profile = profile(parts[k].block.mesh, overhang());
      if (!has_taker(t, parts[k].block, parts[k].profile)) return std::nullopt;
    }
    const double volume = blocks_[t].volume;
    if (std::abs(parts[0].block.volume + parts[1].block.volume - volume) > 1e-9 * volume)
      return std::nullopt;
    return parts;
  }

  bool split_into_neighbours(int t) {
    const FaceSides faces(blocks_[t].mesh, overhang());
    std::vector<std::pair<int, double>> planes;
    for (const auto& [axis, c] : split_planes(t)) {
      if (side_may_merge(t, faces, axis, c, 0) && side_may_merge(t, faces, axis, c, 1))
        planes.emplace_back(axis, c);
    }
    // The budget bounds the clipping work (deterministically: blocks are tried in order).
    const std::size_t work = planes.size() * blocks_[t].mesh.faces.size();
    if (planes.empty() || split_work_ + work > rules_.max_split_work) return false;
    split_work_ += work;
    // Every plane's parts in parallel (the clips dominate), then tried in order.
    const RegionClipper clipper(blocks_[t].mesh, 0.0);
    std::vector<std::optional<std::array<Part, 2>>> splits(planes.size());
    tbb::parallel_for(0, static_cast<int>(planes.size()), [&](int k) {
      splits[k] = split_parts(clipper, t, planes[k].first, planes[k].second);
    });
    for (const auto& split : splits) {
      if (!split) continue;
      const auto& parts = *split;
      std::map<int, Block> taken;  // neighbour index -> it with the parts it took
      if (!take_part(t, parts[0].block, parts[0].profile, taken) ||
          !take_part(t, parts[1].block, parts[1].profile, taken)) {
        continue;
      }
      for (auto& [j, block] : taken) replace(j, std::move(block));
      std::vector<char> removed(blocks_.size(), 0);
      removed[t] = 1;
      remove(removed);
      ++stats_.split;
      return true;
    }
    return false;
  }

  // Some block other than t passes the quick tests with the part.
  bool has_taker(int t, const Block& part, const Profile& part_profile) const {
    for (int j = 0; j < static_cast<int>(blocks_.size()); ++j) {
      if (j != t && !pair_directions(blocks_[j], profiles_[j], part, part_profile, rules_).empty())
        return true;
    }
    return false;
  }

  // Merges a part of block t into the first neighbour that takes it (as updated in `taken`).
  bool take_part(int t, const Block& part, const Profile& part_profile,
                 std::map<int, Block>& taken) {
    for (int j = 0; j < static_cast<int>(blocks_.size()); ++j) {
      if (j == t) continue;
      const auto it = taken.find(j);
      const Block& neighbour = it != taken.end() ? it->second : blocks_[j];
      const Profile neighbour_profile =
          it != taken.end() ? profile(neighbour.mesh, overhang()) : profiles_[j];
      Candidate c{j, t, pair_directions(neighbour, neighbour_profile, part, part_profile, rules_)};
      if (c.directions.empty()) continue;
      ++stats_.unions;
      std::optional<Merged> merged = try_merge(neighbour, part, c, overhang(), solid_.get());
      if (!merged) {
        ++stats_.rejected;
        continue;
      }
      if (merged->clipped) ++stats_.clipped;
      taken[j] = merged_block(neighbour, part, std::move(*merged));
      return true;
    }
    return false;
  }

  void replace(int i, Block block) {
    blocks_[i] = std::move(block);
    profiles_[i] = profile(blocks_[i].mesh, overhang());
    ids_[i] = next_id_++;
  }

  void remove(const std::vector<char>& removed) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < blocks_.size(); ++i) {
      if (removed[i]) continue;
      if (kept != i) {  // a self-move would empty the block
        blocks_[kept] = std::move(blocks_[i]);
        profiles_[kept] = std::move(profiles_[i]);
        ids_[kept] = ids_[i];
      }
      ++kept;
    }
    blocks_.resize(kept);
    profiles_.resize(kept);
    ids_.resize(kept);
  }

  std::vector<Block>& blocks_;
  const MergeRules& rules_;
  std::unique_ptr<RegionClipper> solid_;  // null: unions by corefinement only
  std::vector<Profile> profiles_;
  std::vector<int> ids_;  // stable per block content, so that a union is computed once
  int next_id_ = 0;
  std::map<std::pair<int, int>, std::optional<Merged>> tried_;
  std::set<int> failed_splits_;
  MergeStats stats_;
  std::size_t split_work_ = 0;  // faces clipped so far, summed over the planes
};

}  // namespace

MergeStats merge_blocks(std::vector<Block>& blocks, const MergeRules& rules, const Mesh* solid) {
  return Merger(blocks, rules, solid).run();
}

}  // namespace hfb
