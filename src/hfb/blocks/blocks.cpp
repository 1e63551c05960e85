#include "hfb/blocks/blocks.hpp"

// GCC flags CGAL's corefinement internals (not our code) as maybe-uninitialized at -O2.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <memory>

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <tbb/parallel_for.h>

#include "hfb/blocks/region.hpp"
#include "hfb/core/error.hpp"
#include "hfb/mesh/cgal_mesh.hpp"

namespace PMP = CGAL::Polygon_mesh_processing;

namespace hfb {
namespace {

using ExactMesh = cgal::ExactMesh;
using FT = cgal::Epeck::FT;

struct Piece {
  ExactMesh mesh;
  bool carries_surface = false;
};

// Exact: every face of the piece facing against d lies in the piece's lowest plane along d.
bool is_height_field(const ExactMesh& mesh, Direction d) {
  const int axis = axis_of(d);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const auto height = [&](ExactMesh::Vertex_index x) {
    const auto& p = mesh.point(x);
    return sign_of(d) > 0 ? p[axis] : -p[axis];
  };
  FT base = height(*mesh.vertices().begin());
  for (auto x : mesh.vertices()) base = CGAL::min(base, height(x));
  for (auto f : mesh.faces()) {
    std::array<ExactMesh::Vertex_index, 3> c;
    int n = 0;
    for (auto x : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) c[n++] = x;
    const auto project = [&](ExactMesh::Vertex_index x) {
      const auto& p = mesh.point(x);
      return cgal::Epeck::Point_2(p[u], p[v]);
    };
    const int facing =
        static_cast<int>(CGAL::orientation(project(c[0]), project(c[1]), project(c[2]))) *
        sign_of(d);
    if (facing >= 0) continue;
    for (auto x : c) {
      if (height(x) != base) return false;
    }
  }
  return true;
}

using SideOfSolid = CGAL::Side_of_triangle_mesh<cgal::InexactMesh, cgal::Epick>;

// The input solid, exactly for the booleans and with a point-location structure.
struct Solid {
  ExactMesh exact;
  cgal::InexactMesh inexact;
  std::unique_ptr<SideOfSolid> side;
};

// Whether a face lying in an axis plane lies on the solid's surface: its centroid (which
// stays in the plane when rounded) is on the surface.
bool on_surface(const ExactMesh& mesh, ExactMesh::Face_index f, const Solid& solid) {
  cgal::Epeck::Vector_3 sum(0, 0, 0);
  for (auto x : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
    sum = sum + (mesh.point(x) - CGAL::ORIGIN);
  const auto c = CGAL::ORIGIN + sum / 3;
  const cgal::Epick::Point_3 p(cgal::rounded(c.x()), cgal::rounded(c.y()), cgal::rounded(c.z()));
  return (*solid.side)(p) == CGAL::ON_BOUNDARY;
}

// Whether some face of the piece is part of the input surface: a face that does not lie in
// one of the region's planes, or one that does and coincides with a face of the solid there.
bool carries_surface(const ExactMesh& mesh, const Region& region, const Solid& solid) {
  for (auto f : mesh.faces()) {
    bool in_region_plane = false;
    for (int a = 0; a < 3 && !in_region_plane; ++a) {
      for (double plane : region.planes()[a]) {
        bool all = true;
        for (auto x : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
          all = all && mesh.point(x)[a] == plane;
        }
        if (all) {
          in_region_plane = true;
          break;
        }
      }
    }
    if (!in_region_plane || on_surface(mesh, f, solid)) return true;
  }
  return false;
}

std::vector<Piece> split_components(const ExactMesh& mesh, const Region& region,
                                    const Solid& solid) {
  std::vector<ExactMesh> parts;
  PMP::split_connected_components(mesh, parts);
  std::vector<Piece> pieces(parts.size());
  for (std::size_t c = 0; c < parts.size(); ++c) pieces[c].mesh = std::move(parts[c]);
  for (Piece& p : pieces) p.carries_surface = carries_surface(p.mesh, region, solid);
  return pieces;
}

// The solid inside the region, or nullopt when CGAL cannot represent the result (it would
// not be a 2-manifold).
std::optional<ExactMesh> intersect(const Solid& solid, const Region& region) {
  bool manifold = true;
  const Mesh boundary = region.boundary(manifold);
  if (!manifold) return std::nullopt;
  ExactMesh clipper = cgal::to_surface_mesh<ExactMesh>(boundary);
  ExactMesh copy = solid.exact;
  ExactMesh out;
  if (!PMP::corefine_and_compute_intersection(copy, clipper, out)) return std::nullopt;
  return out;
}

struct RegionResult {
  std::vector<Block> blocks;
  BlocksStats stats;
};

void add_pieces(std::vector<Piece>& pieces, const ResolvedBox& box, int order, RegionResult& out) {
  for (Piece& p : pieces) {
    const double volume = CGAL::to_double(PMP::volume(p.mesh));
    if (!p.carries_surface) {
      ++out.stats.inner_pieces;
      out.stats.inner_volume += volume;
      continue;
    }
    Block block;
    block.mesh = cgal::from_surface_mesh(p.mesh);
    block.direction = box.direction;
    block.box = box.box;
    block.order = order;
    block.source = box.source;
    block.volume = volume;
    const int axis = axis_of(box.direction);
    double base =
        sign_of(box.direction) > 0 ? block.mesh.vertices[0][axis] : -block.mesh.vertices[0][axis];
    for (const Vec3& v : block.mesh.vertices)
      base = std::min(base, sign_of(box.direction) * v[axis]);
    block.base = sign_of(box.direction) * base;
    out.blocks.push_back(std::move(block));
  }
}

// The region's block pieces; a region whose pieces are not all height fields (or that CGAL
// cannot intersect) is cut into boxes, each of which is a sub-box of a valid box and so a
// valid height field (paper, Appendix B).
RegionResult region_blocks(const Solid& solid, const std::vector<ResolvedBox>& order, int i) {
  RegionResult out;
  std::vector<Box> earlier;
  for (int j = 0; j < i; ++j) earlier.push_back(order[j].box);
  const Region region(order[i].box, earlier);
  if (region.empty()) {
    ++out.stats.empty_regions;
    return out;
  }
  if (std::optional<ExactMesh> cut = intersect(solid, region)) {
    if (cut->is_empty()) {
      ++out.stats.empty_regions;
      return out;
    }
    std::vector<Piece> pieces = split_components(*cut, region, solid);
    const bool valid = std::all_of(pieces.begin(), pieces.end(), [&](const Piece& p) {
      return is_height_field(p.mesh, order[i].direction);
    });
    if (valid) {
      add_pieces(pieces, order[i], i, out);
      return out;
    }
  }
  ++out.stats.partitioned_regions;
  for (const Box& part : region.box_partition()) {
    const Region cell(part, {});
    std::optional<ExactMesh> cut = intersect(solid, cell);
    if (!cut) {
      throw SolverError("blocks: CGAL could not cut the solid with a box of region " +
                        std::to_string(i) + " (the result would not be a 2-manifold)");
    }
    if (cut->is_empty()) continue;
    std::vector<Piece> pieces = split_components(*cut, cell, solid);
    add_pieces(pieces, order[i], i, out);
  }
  return out;
}

}  // namespace

BlocksResult build_blocks(const Mesh& solid, const std::vector<ResolvedBox>& order,
                          WorkCounter* counter) {
  count_start(counter, static_cast<std::int64_t>(order.size()), "regions");
  Solid prepared;
  prepared.exact = cgal::to_surface_mesh<ExactMesh>(solid);
  prepared.inexact = cgal::to_surface_mesh<cgal::InexactMesh>(solid);
  prepared.side = std::make_unique<SideOfSolid>(prepared.inexact);
  (*prepared.side)(cgal::Epick::Point_3(0, 0, 0));  // builds its tree before the threads start
  std::vector<RegionResult> results(order.size());
  tbb::parallel_for(0, static_cast<int>(order.size()), [&](int i) {
    results[i] = region_blocks(prepared, order, i);
    count_add(counter);
  });
  BlocksResult result;
  for (RegionResult& r : results) {
    for (Block& b : r.blocks) result.blocks.push_back(std::move(b));
    result.stats.empty_regions += r.stats.empty_regions;
    result.stats.inner_pieces += r.stats.inner_pieces;
    result.stats.inner_volume += r.stats.inner_volume;
    result.stats.partitioned_regions += r.stats.partitioned_regions;
  }
  return result;
}

}  // namespace hfb
