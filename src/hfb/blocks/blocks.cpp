#include "hfb/blocks/blocks.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <optional>
#include <string>

#include <tbb/parallel_for.h>

#include "hfb/blocks/region.hpp"
#include "hfb/blocks/region_clip.hpp"
#include "hfb/core/error.hpp"
#include "hfb/grow/contacts.hpp"
#include "hfb/mesh/check.hpp"

namespace hfb {
namespace {

using FT = cgal::Epeck::FT;

// One connected piece of a clipped solid: its faces, by index into the clip.
struct Piece {
  std::vector<int> faces;
  bool carries_surface = false;
};

// The edge-connected pieces, ordered by their first face.
std::vector<Piece> split_pieces(const ClippedSolid& cut) {
  const Mesh& mesh = cut.mesh;
  std::vector<int> parent(mesh.faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  std::vector<std::pair<std::pair<int, int>, int>> edges;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      edges.push_back({{std::min(a, b), std::max(a, b)}, f});
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 1; i < edges.size(); ++i) {
    if (edges[i].first == edges[i - 1].first) {
      const int a = find(edges[i].second), b = find(edges[i - 1].second);
      parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<Piece> pieces;
  std::vector<int> piece_of(mesh.faces.size(), -1);
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
    const int root = find(f);
    if (piece_of[root] < 0) {
      piece_of[root] = static_cast<int>(pieces.size());
      pieces.emplace_back();
    }
    Piece& piece = pieces[piece_of[root]];
    piece.faces.push_back(f);
    piece.carries_surface = piece.carries_surface || cut.on_solid[f] != 0;
  }
  return pieces;
}

// Exact: every face of the piece facing against d lies in the piece's lowest plane along d.
bool is_height_field(const ClippedSolid& cut, const Piece& piece, Direction d) {
  const int axis = axis_of(d);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const auto height = [&](int x) {
    const FT& h = cut.exact_vertices[x][axis];
    return sign_of(d) > 0 ? h : -h;
  };
  FT base = height(cut.mesh.faces[piece.faces[0]][0]);
  for (int f : piece.faces) {
    for (int x : cut.mesh.faces[f]) base = CGAL::min(base, height(x));
  }
  for (int f : piece.faces) {
    const Triangle& t = cut.mesh.faces[f];
    const auto project = [&](int x) {
      const auto& p = cut.exact_vertices[x];
      return cgal::Epeck::Point_2(p[u], p[v]);
    };
    const int facing =
        static_cast<int>(CGAL::orientation(project(t[0]), project(t[1]), project(t[2]))) *
        sign_of(d);
    if (facing >= 0) continue;
    for (int x : t) {
      if (height(x) != base) return false;
    }
  }
  return true;
}

// The rounded mesh of one piece, with its own vertices.
Mesh piece_mesh(const ClippedSolid& cut, const Piece& piece) {
  Mesh mesh;
  std::vector<int> index(cut.mesh.vertices.size(), -1);
  for (int f : piece.faces) {
    Triangle t{};
    for (int k = 0; k < 3; ++k) {
      const int x = cut.mesh.faces[f][k];
      if (index[x] < 0) {
        index[x] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(cut.mesh.vertices[x]);
      }
      t[k] = index[x];
    }
    mesh.faces.push_back(t);
  }
  return mesh;
}

// The cell of `region` whose closure holds face t of a clip of it, on the face's material side
// when the face lies in a grid plane; nullopt if none does (never expected of a clip).
std::optional<std::array<int, 3>> face_cell(const Region& region, const Mesh& mesh,
                                            const Triangle& t) {
  const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
  const Vec3 normal = (b - a).cross(c - a);
  std::array<int, 3> cell{};
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<double>& planes = region.planes()[axis];
    const double lo = std::min({a[axis], b[axis], c[axis]});
    const double hi = std::max({a[axis], b[axis], c[axis]});
    int i =
        static_cast<int>(std::upper_bound(planes.begin(), planes.end(), lo) - planes.begin()) - 1;
    if (lo == hi && i >= 0 && planes[i] == lo && normal[axis] > 0.0) --i;  // material below
    if (i < 0 || i >= region.cell_count(axis) || hi > planes[i + 1]) return std::nullopt;
    cell[axis] = i;
  }
  return cell;
}

// Owners of a region's cells (piece_cells): a piece's index, or one of these.
constexpr int no_piece = -1, shared_cell = -2;

// The grid position of the cell with index `index` (Region::cell_index).
std::array<int, 3> cell_at(const Region& region, std::size_t index) {
  const std::size_t nx = region.cell_count(0), ny = region.cell_count(1);
  return {static_cast<int>(index % nx), static_cast<int>(index / nx % ny),
          static_cast<int>(index / nx / ny)};
}

// The cells `start` and the cells owned by no piece reachable from them through such cells.
std::vector<char> reachable_cells(const Region& region, const std::vector<int>& owner,
                                  const std::vector<std::size_t>& start) {
  std::vector<char> selected(region.cell_total(), 0);
  std::vector<std::array<int, 3>> stack;
  for (std::size_t index : start) {
    if (selected[index]) continue;
    selected[index] = 1;
    stack.push_back(cell_at(region, index));
  }
  while (!stack.empty()) {
    const std::array<int, 3> at = stack.back();
    stack.pop_back();
    for (int axis = 0; axis < 3; ++axis) {
      for (int step : {-1, 1}) {
        std::array<int, 3> next = at;
        next[axis] += step;
        if (!region.inside(next[0], next[1], next[2])) continue;
        const std::size_t index = region.cell_index(next[0], next[1], next[2]);
        if (selected[index] || owner[index] != no_piece) continue;
        selected[index] = 1;
        stack.push_back(next);
      }
    }
  }
  return selected;
}

// A cell holding faces of several pieces, cut across one axis into slabs of which each holds
// the faces of one piece only: the solid in such a slab is that piece's (a part of the solid
// in it without faces there would fill it). Found when the pieces' extents along the axis
// are apart; the cuts lie halfway between them.
struct SlicedCell {
  int axis = 0;
  std::vector<std::pair<int, Box>> slabs;  // piece, slab; along the axis
};

std::optional<SlicedCell> slice_cell(const Box& cell, std::vector<std::pair<int, Box>> extents) {
  for (int axis = 0; axis < 3; ++axis) {
    std::sort(extents.begin(), extents.end(),
              [&](const auto& x, const auto& y) { return x.second.lo[axis] < y.second.lo[axis]; });
    bool apart = true;
    for (std::size_t k = 0; k + 1 < extents.size() && apart; ++k) {
      apart = extents[k].second.hi[axis] < extents[k + 1].second.lo[axis];
    }
    if (!apart) continue;
    SlicedCell sliced{axis, {}};
    Box slab = cell;
    for (std::size_t k = 0; k < extents.size(); ++k) {
      slab.hi[axis] = k + 1 < extents.size()
                          ? 0.5 * (extents[k].second.hi[axis] + extents[k + 1].second.lo[axis])
                          : cell.hi[axis];
      sliced.slabs.emplace_back(extents[k].first, slab);
      slab.lo[axis] = slab.hi[axis];
    }
    return sliced;
  }
  return std::nullopt;
}

Box cell_box(const Region& region, const std::array<int, 3>& cell) {
  Box box;
  for (int axis = 0; axis < 3; ++axis) {
    box.lo[axis] = region.planes()[axis][cell[axis]];
    box.hi[axis] = region.planes()[axis][cell[axis] + 1];
  }
  return box;
}

// Piece p's slab of a sliced cell, and the faceless cells beyond the cell's walls across the
// slicing axis that only that slab touches (the first slab's low wall, the last's high one),
// to start the search for p's faceless cells from.
void add_slab(const Region& region, const SlicedCell& sliced, const std::array<int, 3>& cell, int p,
              const std::vector<int>& owner, std::vector<std::size_t>& start,
              std::vector<Box>& slabs) {
  const int last = static_cast<int>(sliced.slabs.size()) - 1;
  for (int k = 0; k <= last; ++k) {
    if (sliced.slabs[k].first != p) continue;
    slabs.push_back(sliced.slabs[k].second);
    for (const auto& [end, step] : {std::pair{0, -1}, std::pair{last, 1}}) {
      if (k != end) continue;
      std::array<int, 3> next = cell;
      next[sliced.axis] += step;
      if (!region.inside(next[0], next[1], next[2])) continue;
      const std::size_t index = region.cell_index(next[0], next[1], next[2]);
      if (owner[index] == no_piece) start.push_back(index);
    }
  }
}

// Per piece of a clip of `region`, boxes in which the solid is exactly that piece: the cells
// holding its faces (each holding no other piece's, or its slab of a cell that several share,
// slice_cell) and the cells without faces reachable from them through such cells (wholly
// inside the solid, so the piece's, or wholly outside); empty for a piece sharing a cell that
// does not slice. Merging checks the volume of what these cells clip, so cells that miss
// material only cost a slower union.
std::vector<std::vector<Box>> piece_cells(const Region& region, const ClippedSolid& cut,
                                          const std::vector<Piece>& pieces) {
  const int count = static_cast<int>(pieces.size());
  std::vector<std::vector<Box>> cells(count);
  if (count == 1) {
    cells[0] = region.box_partition();
    return cells;
  }
  std::vector<int> owner(region.cell_total(), no_piece);
  std::vector<std::vector<std::size_t>> own(count);  // per face of each piece, its cell
  for (int p = 0; p < count; ++p) {
    for (int f : pieces[p].faces) {
      const auto cell = face_cell(region, cut.mesh, cut.mesh.faces[f]);
      if (!cell) return cells;
      const std::size_t index = region.cell_index((*cell)[0], (*cell)[1], (*cell)[2]);
      int& o = owner[index];
      o = o == no_piece || o == p ? p : shared_cell;
      own[p].push_back(index);
    }
  }
  // Per shared cell, the extent of each piece's faces in it.
  std::map<std::size_t, std::map<int, Box>> extents;
  for (int p = 0; p < count; ++p) {
    for (std::size_t k = 0; k < own[p].size(); ++k) {
      if (owner[own[p][k]] != shared_cell) continue;
      for (int v : cut.mesh.faces[pieces[p].faces[k]]) {
        extents[own[p][k]][p].extend(cut.mesh.vertices[v]);
      }
    }
  }
  std::map<std::size_t, SlicedCell> sliced;
  for (const auto& [index, by_piece] : extents) {
    const auto s =
        slice_cell(cell_box(region, cell_at(region, index)), {by_piece.begin(), by_piece.end()});
    if (s) sliced[index] = *s;
  }
  for (int p = 0; p < count; ++p) {
    std::sort(own[p].begin(), own[p].end());
    own[p].erase(std::unique(own[p].begin(), own[p].end()), own[p].end());
    std::vector<std::size_t> start;
    std::vector<Box> slabs;
    bool known = true;
    for (std::size_t index : own[p]) {
      if (owner[index] == p) {
        start.push_back(index);
      } else if (const auto it = sliced.find(index); it == sliced.end()) {
        known = false;
      } else {
        add_slab(region, it->second, cell_at(region, index), p, owner, start, slabs);
      }
    }
    if (!known) continue;
    cells[p] = region.box_partition(reachable_cells(region, owner, start));
    cells[p].insert(cells[p].end(), slabs.begin(), slabs.end());
  }
  return cells;
}

struct RegionResult {
  std::vector<Block> blocks;
  BlocksStats stats;
};

// Adds the counts of cutting some regions to those of others (merged and unpinched_cells are
// counted where merging and freeing happen).
void add_counts(BlocksStats& total, const BlocksStats& more) {
  total.empty_regions += more.empty_regions;
  total.inner_pieces += more.inner_pieces;
  total.inner_volume += more.inner_volume;
  total.films += more.films;
  total.partitioned_regions += more.partitioned_regions;
}

// What a region's blocks are cut from.
struct Cutting {
  const RegionClipper& clipper;
  const std::vector<ResolvedBox>& order;
  double film;  ///< film_thickness in model units
};

// The pieces of a clip of `region` that carry input surface and are no film, as blocks of
// `box`.
void add_pieces(const Region& region, const ClippedSolid& cut, const std::vector<Piece>& pieces,
                const ResolvedBox& box, int order, double film, RegionResult& out) {
  const std::vector<std::vector<Box>> cells = piece_cells(region, cut, pieces);
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const Piece& p = pieces[k];
    Mesh mesh = piece_mesh(cut, p);
    const double volume = signed_volume(mesh);
    if (!p.carries_surface) {
      ++out.stats.inner_pieces;
      out.stats.inner_volume += volume;
      continue;
    }
    if (2 * volume < film * surface_area(mesh)) {
      ++out.stats.films;
      continue;
    }
    Block block;
    block.mesh = std::move(mesh);
    block.direction = box.direction;
    block.box = box.box;
    block.order = order;
    block.source = box.source;
    block.volume = volume;
    block.cells = cells[k];
    const int axis = axis_of(box.direction), sign = sign_of(box.direction);
    double base = sign * block.mesh.vertices[0][axis];
    for (const Vec3& v : block.mesh.vertices) base = std::min(base, sign * v[axis]);
    block.base = sign * base;
    out.blocks.push_back(std::move(block));
  }
}

// The region's block pieces; a region whose clip is not a proper mesh or whose pieces are not
// all height fields is cut into boxes, each of which is a sub-box of a valid box and so a
// valid height field (paper, Appendix B).
RegionResult region_blocks(const Cutting& cutting, int i) {
  const std::vector<ResolvedBox>& order = cutting.order;
  RegionResult out;
  std::vector<Box> earlier;
  earlier.reserve(i);
  for (int j = 0; j < i; ++j) earlier.push_back(order[j].box);
  const Region region(order[i].box, earlier);
  if (region.empty()) {
    ++out.stats.empty_regions;
    return out;
  }
  const ClippedSolid cut = cutting.clipper.clip(region);
  if (cut.defects.ok()) {
    if (cut.mesh.empty()) {
      ++out.stats.empty_regions;
      return out;
    }
    const std::vector<Piece> pieces = split_pieces(cut);
    const bool valid = std::all_of(pieces.begin(), pieces.end(), [&](const Piece& p) {
      return is_height_field(cut, p, order[i].direction);
    });
    if (valid) {
      add_pieces(region, cut, pieces, order[i], i, cutting.film, out);
      return out;
    }
  }
  ++out.stats.partitioned_regions;
  for (const Box& part : region.box_partition()) {
    const Region box_region(part, {});
    const ClippedSolid cell = cutting.clipper.clip(box_region);
    if (!cell.defects.cut_ok()) {
      throw SolverError("blocks: the solid inside a box of region " + std::to_string(i) +
                        " is not a 2-manifold (the solid touches itself along the box's " +
                        "boundary); try other box options");
    }
    if (!cell.mesh.empty())
      add_pieces(box_region, cell, split_pieces(cell), order[i], i, cutting.film, out);
  }
  return out;
}

}  // namespace

BlocksResult build_blocks(const Mesh& solid, const std::vector<ResolvedBox>& order,
                          WorkCounter* counter) {
  return build_blocks(solid, RegionClipper(solid), order, counter);
}

BlocksResult build_blocks(const Mesh& solid, const RegionClipper& clipper,
                          const std::vector<ResolvedBox>& order, WorkCounter* counter) {
  count_start(counter, static_cast<std::int64_t>(order.size()), "regions");
  const Cutting cutting{clipper, order, film_thickness * bounding_box(solid).diagonal()};
  std::vector<RegionResult> results(order.size());
  tbb::parallel_for(0, static_cast<int>(order.size()), [&](int i) {
    results[i] = region_blocks(cutting, i);
    count_add(counter);
  });
  BlocksResult result;
  for (RegionResult& r : results) {
    result.region_blocks.push_back(static_cast<int>(r.blocks.size()));
    for (Block& b : r.blocks) result.blocks.push_back(std::move(b));
    add_counts(result.stats, r.stats);
  }
  return result;
}

namespace {

// The box of a pinched block with the first of its faces (x, y, z; low, then high) whose move
// inwards by `clearance` leaves a proper clip, and that clip; nullopt when none does.
std::optional<std::pair<Box, ClippedSolid>> unpinched_cell(const RegionClipper& clipper,
                                                           const Box& cell, double clearance) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const int side : {-1, 1}) {
      Box moved = cell;
      if (side < 0) {
        moved.lo[axis] += clearance;
      } else {
        moved.hi[axis] -= clearance;
      }
      if (moved.lo[axis] >= moved.hi[axis]) continue;
      ClippedSolid clip = clipper.clip(Region(moved, {}));
      if (clip.defects.ok()) return std::pair{moved, std::move(clip)};
    }
  }
  return std::nullopt;
}

// The blocks that replace a pinched block cut from the one box `cells` holds, or nothing.
std::optional<RegionResult> unpinched(const Block& block, const RegionClipper& clipper, double film,
                                      double clearance) {
  if (block.cells.size() != 1 || is_closed_manifold(block.mesh)) return std::nullopt;
  const auto freed = unpinched_cell(clipper, block.cells[0], clearance);
  if (!freed) return std::nullopt;
  RegionResult out;
  const Region region(freed->first, {});
  const ResolvedBox box{block.box, block.direction, block.source};
  add_pieces(region, freed->second, split_pieces(freed->second), box, block.order, film, out);
  return out;
}

}  // namespace

int free_pinched_blocks(const Mesh& solid, const RegionClipper& clipper, BlocksResult& blocks) {
  const double diagonal = bounding_box(solid).diagonal();
  std::vector<std::optional<RegionResult>> freed(blocks.blocks.size());
  tbb::parallel_for(0, static_cast<int>(blocks.blocks.size()), [&](int i) {
    freed[i] = unpinched(blocks.blocks[i], clipper, film_thickness * diagonal,
                         contact_clearance * diagonal);
  });
  std::vector<Block> kept;
  int count = 0;
  for (std::size_t i = 0; i < blocks.blocks.size(); ++i) {
    if (!freed[i]) {
      kept.push_back(std::move(blocks.blocks[i]));
      continue;
    }
    ++count;
    for (Block& b : freed[i]->blocks) kept.push_back(std::move(b));
    add_counts(blocks.stats, freed[i]->stats);
  }
  blocks.blocks = std::move(kept);
  blocks.stats.unpinched_cells += count;
  return count;
}

}  // namespace hfb
