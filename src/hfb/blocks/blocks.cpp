#include "hfb/blocks/blocks.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include <tbb/parallel_for.h>

#include "hfb/blocks/region.hpp"
#include "hfb/blocks/region_clip.hpp"
#include "hfb/core/error.hpp"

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

struct RegionResult {
  std::vector<Block> blocks;
  BlocksStats stats;
};

// `cells`: the boxes that were clipped; a lone piece is exactly the solid inside them.
void add_pieces(const ClippedSolid& cut, const std::vector<Piece>& pieces, const ResolvedBox& box,
                int order, const std::vector<Box>& cells, RegionResult& out) {
  for (const Piece& p : pieces) {
    Mesh mesh = piece_mesh(cut, p);
    const double volume = signed_volume(mesh);
    if (!p.carries_surface) {
      ++out.stats.inner_pieces;
      out.stats.inner_volume += volume;
      continue;
    }
    Block block;
    block.mesh = std::move(mesh);
    block.direction = box.direction;
    block.box = box.box;
    block.order = order;
    block.source = box.source;
    block.volume = volume;
    if (pieces.size() == 1) block.cells = cells;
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
RegionResult region_blocks(const RegionClipper& clipper, const std::vector<ResolvedBox>& order,
                           int i) {
  RegionResult out;
  std::vector<Box> earlier;
  earlier.reserve(i);
  for (int j = 0; j < i; ++j) earlier.push_back(order[j].box);
  const Region region(order[i].box, earlier);
  if (region.empty()) {
    ++out.stats.empty_regions;
    return out;
  }
  const ClippedSolid cut = clipper.clip(region);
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
      add_pieces(cut, pieces, order[i], i, region.box_partition(), out);
      return out;
    }
  }
  ++out.stats.partitioned_regions;
  for (const Box& part : region.box_partition()) {
    const ClippedSolid cell = clipper.clip(Region(part, {}));
    if (!cell.defects.cut_ok()) {
      throw SolverError("blocks: the solid inside a box of region " + std::to_string(i) +
                        " is not a 2-manifold (the solid touches itself along the box's " +
                        "boundary); try other box options");
    }
    if (!cell.mesh.empty()) add_pieces(cell, split_pieces(cell), order[i], i, {part}, out);
  }
  return out;
}

}  // namespace

BlocksResult build_blocks(const Mesh& solid, const std::vector<ResolvedBox>& order,
                          WorkCounter* counter) {
  count_start(counter, static_cast<std::int64_t>(order.size()), "regions");
  const RegionClipper clipper(solid);
  std::vector<RegionResult> results(order.size());
  tbb::parallel_for(0, static_cast<int>(order.size()), [&](int i) {
    results[i] = region_blocks(clipper, order, i);
    count_add(counter);
  });
  BlocksResult result;
  for (RegionResult& r : results) {
    result.region_blocks.push_back(static_cast<int>(r.blocks.size()));
    for (Block& b : r.blocks) result.blocks.push_back(std::move(b));
    result.stats.empty_regions += r.stats.empty_regions;
    result.stats.inner_pieces += r.stats.inner_pieces;
    result.stats.inner_volume += r.stats.inner_volume;
    result.stats.partitioned_regions += r.stats.partitioned_regions;
  }
  return result;
}

}  // namespace hfb
