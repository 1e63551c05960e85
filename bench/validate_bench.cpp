// Time of validate_decomposition and of its checks on a realistic case: a shared model cut
// into 8 blocks. Its bounding box is split into 4 columns (x and y through the middle);
// each column into a block S n C (C: the column's upper, inner half) and the L-shaped
// block S n (column \ C), so that the two blocks of a column touch along C's faces with
// overlapping bounding boxes, as blocks made by boxes and subtraction do.
//
// Usage: validate_bench [--benchmark_...] (model: $HFB_BENCH_MODEL, default
// ../shared/models/moai.obj next to the repository).
// GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's corefinement with Epeck.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/boost/graph/generators.h>
#pragma GCC diagnostic pop
#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include "hfb/mesh/cgal_mesh.hpp"
#include "hfb/validate/validate.hpp"

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using hfb::cgal::Epeck;
using hfb::cgal::ExactMesh;

struct Case {
  hfb::Mesh solid;
  std::vector<hfb::BlockInput> blocks;
};

std::string model_path() {
  if (const char* env = std::getenv("HFB_BENCH_MODEL")) return env;
  return std::string(HFB_SOURCE_DIR) + "/../shared/models/moai.obj";
}

ExactMesh read_exact(const std::string& path) {
  std::vector<Epeck::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  if (!CGAL::IO::read_polygon_soup(path, points, polygons) || polygons.empty()) {
    throw std::runtime_error("cannot read " + path);
  }
  PMP::orient_polygon_soup(points, polygons);
  ExactMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  PMP::triangulate_faces(mesh);
  if (PMP::volume(mesh) < 0) PMP::reverse_face_orientations(mesh);
  return mesh;
}

ExactMesh box_mesh(const Epeck::Iso_cuboid_3& box) {
  ExactMesh mesh;
  CGAL::make_hexahedron(box.vertex(0), box.vertex(1), box.vertex(2), box.vertex(3), box.vertex(4),
                        box.vertex(5), box.vertex(6), box.vertex(7), mesh);
  PMP::triangulate_faces(mesh);
  if (PMP::volume(mesh) < 0) PMP::reverse_face_orientations(mesh);
  return mesh;
}

ExactMesh clipped(ExactMesh mesh, const Epeck::Iso_cuboid_3& box) {
  PMP::clip(mesh, box, CGAL::parameters::clip_volume(true));
  return mesh;
}

Case make_case() {
  const ExactMesh solid = read_exact(model_path());
  const hfb::Mesh solid_doubles = hfb::cgal::from_surface_mesh(solid);
  const hfb::Box b = hfb::bounding_box(solid_doubles);
  const hfb::Vec3 lo = b.lo - 0.01 * b.extent();
  const hfb::Vec3 hi = b.hi + 0.01 * b.extent();
  // Cut planes at generic positions, away from the model's vertex coordinates.
  const hfb::Vec3 mid = b.lo + hfb::Vec3(0.5037, 0.4961, 0.5123).cwiseProduct(b.extent());
  Case c{solid_doubles, {}};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const hfb::Vec3 column_lo(i == 0 ? lo.x() : mid.x(), j == 0 ? lo.y() : mid.y(), lo.z());
      const hfb::Vec3 column_hi(i == 0 ? mid.x() : hi.x(), j == 0 ? mid.y() : hi.y(), hi.z());
      // C: the upper half of the column, the half of its width next to the middle in x.
      const double inner_x = 0.5 * (column_lo.x() + column_hi.x()) + 0.0131 * b.extent().x();
      const hfb::Vec3 c_lo(i == 0 ? inner_x : column_lo.x(), column_lo.y(), mid.z());
      const hfb::Vec3 c_hi(i == 0 ? column_hi.x() : inner_x, column_hi.y(), column_hi.z());
      const Epeck::Iso_cuboid_3 column(column_lo.x(), column_lo.y(), column_lo.z(), column_hi.x(),
                                       column_hi.y(), column_hi.z());
      const Epeck::Iso_cuboid_3 corner(c_lo.x(), c_lo.y(), c_lo.z(), c_hi.x(), c_hi.y(), c_hi.z());
      const ExactMesh in_column = clipped(solid, column);
      ExactMesh rest;
      ExactMesh column_copy = in_column;
      ExactMesh corner_mesh = box_mesh(corner);
      if (!PMP::corefine_and_compute_difference(column_copy, corner_mesh, rest)) {
        throw std::runtime_error("cannot subtract a box from a column");
      }
      const std::string name = "column-" + std::to_string(2 * i + j);
      c.blocks.push_back({hfb::cgal::from_surface_mesh(clipped(in_column, corner)),
                          std::nullopt,
                          name + "-corner",
                          {}});
      c.blocks.push_back({hfb::cgal::from_surface_mesh(rest), std::nullopt, name + "-rest", {}});
    }
  }
  return c;
}

const Case& bench_case() {
  static const Case c = [] {
    Case made = make_case();
    const hfb::ValidationReport report = hfb::validate_decomposition(made.solid, made.blocks);
    std::cerr << model_path() << ": " << made.solid.faces.size() << " faces, " << report.block_count
              << " blocks (not height fields: the timing is what matters)\n"
              << hfb::to_text(report);
    return made;
  }();
  return c;
}

std::vector<hfb::Mesh> block_meshes() {
  std::vector<hfb::Mesh> meshes;
  for (const hfb::BlockInput& b : bench_case().blocks) {
    for (hfb::Mesh& m : hfb::split_components(b.mesh)) meshes.push_back(std::move(m));
  }
  return meshes;
}

void BM_ValidateDecomposition(benchmark::State& state) {
  const Case& c = bench_case();
  for (auto _ : state) benchmark::DoNotOptimize(hfb::validate_decomposition(c.solid, c.blocks));
}
BENCHMARK(BM_ValidateDecomposition)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Topology(benchmark::State& state) {
  const std::vector<hfb::Mesh> blocks = block_meshes();
  for (auto _ : state) {
    for (const hfb::Mesh& b : blocks) benchmark::DoNotOptimize(hfb::check_topology(b));
  }
}
BENCHMARK(BM_Topology)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Overlaps(benchmark::State& state) {
  const std::vector<hfb::Mesh> blocks = block_meshes();
  for (auto _ : state) {
    const hfb::OverlapReport report = hfb::check_overlaps(blocks);
    state.counters["pairs"] = report.pairs_tested;
  }
}
BENCHMARK(BM_Overlaps)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Coverage(benchmark::State& state) {
  const std::vector<hfb::Mesh> blocks = block_meshes();
  const double tolerance = 1e-6 * hfb::bounding_box_diagonal(bench_case().solid);
  for (auto _ : state)
    benchmark::DoNotOptimize(hfb::check_coverage(bench_case().solid, blocks, tolerance));
}
BENCHMARK(BM_Coverage)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Containment(benchmark::State& state) {
  const std::vector<hfb::Mesh> blocks = block_meshes();
  const double tolerance = 1e-6 * hfb::bounding_box_diagonal(bench_case().solid);
  for (auto _ : state)
    benchmark::DoNotOptimize(hfb::check_containment(bench_case().solid, blocks, tolerance));
}
BENCHMARK(BM_Containment)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
