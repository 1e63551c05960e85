// validate_decomposition: runs every check in the milling frame and turns the figures into
// failures and a verdict.
#include "hfb/validate/validate.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "hfb/core/error.hpp"
#include "hfb/mesh/check.hpp"
#include "hfb/validate/printf_string.hpp"
#include "hfb/validate/rotation_check.hpp"

namespace hfb {
namespace {

using validate_detail::printf_string;

void require_range(double value, double lo, double hi, const char* name) {
  if (!(value >= lo && value <= hi)) {
    throw UsageError(
        printf_string("validate option %s = %g is outside [%g, %g]", name, value, lo, hi));
  }
}

Mesh rotated(const Mesh& mesh, const Eigen::Matrix3d& rotation) {
  Mesh out = mesh;
  for (Vec3& p : out.vertices) p = rotation * p;
  return out;
}

void require_rotation(const Eigen::Matrix3d& rotation) {
  if (const auto problem = validate_detail::rotation_problem(rotation)) {
    throw InputError("the rotation to the milling frame " + *problem);
  }
}

/// Throws InputError when the solid is not what every stage requires (mesh/check.hpp).
void require_usable_solid(const Mesh& solid) {
  const SolidCheck check = check_solid(solid);
  if (!check.usable()) throw InputError("the solid is not usable: " + describe_problems(check));
}

/// Throws InputError when a face names a missing vertex or uses a non-finite coordinate:
/// nothing below can work on such a mesh.
void require_well_formed(const Mesh& mesh, const std::string& what) {
  const int vertex_count = static_cast<int>(mesh.vertices.size());
  for (const Triangle& t : mesh.faces) {
    for (int v : t) {
      if (v < 0 || v >= vertex_count) {
        throw InputError(
            printf_string("%s: a face uses vertex %d of %d", what.c_str(), v, vertex_count));
      }
      if (!mesh.vertices[v].allFinite()) {
        throw InputError(
            printf_string("%s: vertex %d has a non-finite coordinate", what.c_str(), v));
      }
    }
  }
}

struct Component {
  Mesh mesh;     ///< in the milling frame
  Mesh written;  ///< as given (in its file's frame): what the topology is checked on
  int input;
  int index;
};

BlockReport check_block(const Component& c, const BlockInput& input, double plane_tolerance,
                        double angle_tolerance_deg) {
  BlockReport report;
  report.name = input.name;
  report.input = c.input;
  report.component = c.index;
  report.topology = check_topology(c.written);
  if (input.direction) {
    report.height_field = check_height_field(c.mesh, *input.direction, plane_tolerance,
                                             angle_tolerance_deg, input.base);
  } else {
    report.height_field = infer_direction(c.mesh, plane_tolerance, angle_tolerance_deg);
    report.direction_inferred = true;
  }
  report.box = bounding_box(c.mesh);
  report.volume = report.topology.volume;
  return report;
}

void add_topology_failures(const BlockReport& b, int index, std::vector<Failure>& failures) {
  const TopologyReport& t = b.topology;
  const auto fail = [&](FailureKind kind, const std::string& message) {
    failures.push_back({kind, index, message});
  };
  if (!t.closed())
    fail(FailureKind::open, printf_string("open: %d boundary edges", t.boundary_edges));
  if (!t.manifold()) {
    fail(FailureKind::non_manifold,
         printf_string("not a manifold: %d non-manifold edges, %d non-manifold vertices",
                       t.non_manifold_edges, t.non_manifold_vertices));
  }
  if (!t.consistently_oriented()) {
    fail(FailureKind::misoriented,
         printf_string("inconsistent orientation: %d edges whose two faces run the same way",
                       t.misoriented_edges));
  } else if (t.closed() && t.manifold() && !t.outward()) {
    fail(FailureKind::inward, printf_string("inward: encloses a signed volume of %.6g", t.volume));
  }
  if (t.degenerate_faces > 0) {
    fail(FailureKind::degenerate_faces,
         printf_string("%d faces with zero area", t.degenerate_faces));
  }
  if (t.self_intersecting_pairs > 0) {
    fail(
        FailureKind::self_intersecting,
        printf_string("self-intersecting: %d pairs of faces intersect", t.self_intersecting_pairs));
  } else if (!t.self_intersection_checked && t.closed() && t.manifold() &&
             t.consistently_oriented()) {
    fail(FailureKind::self_intersecting, "self-intersection could not be checked");
  }
}

void add_height_field_failures(const BlockReport& b, int index, std::vector<Failure>& failures) {
  const HeightFieldReport& h = b.height_field;
  const std::string direction(to_string(h.direction));
  if (h.violating_faces > 0) {
    failures.push_back(
        {FailureKind::not_height_field, index,
         printf_string(
             "not a height field along %s%s: %d faces (area %.6g, %.4g %% of the block) face "
             "against it above the base, worst overhang %.3f deg",
             direction.c_str(), b.direction_inferred ? " (inferred, least violating)" : "",
             h.violating_faces, h.violating_area, 100.0 * h.violating_fraction,
             h.worst_overhang_deg)});
  }
  if (h.below_base_vertices > 0) {
    failures.push_back(
        {FailureKind::below_base, index,
         printf_string("%d vertices lie below the declared base (%s at %.9g) by up to %.6g",
                       h.below_base_vertices, direction.c_str(), h.base, h.max_below_base)});
  }
}

void add_global_failures(ValidationReport& r) {
  const ValidateOptions& o = r.options;
  if (r.blocks.empty()) r.failures.push_back({FailureKind::no_blocks, -1, "no blocks"});
  if (r.overlap_relative > o.overlap_tolerance) {
    for (const OverlapPair& p : r.overlap.pairs) {
      if (p.overlap.volume <= 0.0) continue;
      // A pair no boolean could measure is known by its bound alone.
      const bool bound_only = !p.overlap.computed;
      r.failures.push_back(
          {FailureKind::overlap, p.first,
           printf_string("%s block %d by a volume of %s%.6g (%.4g %% of the solid; "
                         "all overlaps together %.4g %%, tolerance %.4g %%)%s",
                         bound_only ? "may overlap" : "overlaps", p.second,
                         bound_only ? "up to " : "", p.overlap.volume,
                         100.0 * p.overlap.volume / r.solid_volume, 100.0 * r.overlap_relative,
                         100.0 * o.overlap_tolerance,
                         bound_only ? "; no exact boolean could measure it" : "")});
    }
  }
  for (const OverlapPair& p : r.overlap.pairs) {
    if (p.overlap.computed || p.overlap.upper_bound) continue;
    r.failures.push_back(
        {FailureKind::overlap_not_computed, p.first,
         printf_string("its overlap with block %d could not be computed exactly", p.second)});
  }
  const CoverageReport& c = r.coverage;
  if (c.uncovered_samples > 0) {
    r.failures.push_back(
        {FailureKind::uncovered, -1,
         printf_string("the blocks do not cover the solid's surface: %d of %d samples (%.4g %% "
                       "of its area) are farther than %.3g of the diagonal from every block "
                       "surface, up to %.4g of the diagonal",
                       c.uncovered_samples, c.samples, 100.0 * c.uncovered_fraction,
                       o.coverage_tolerance, c.max_distance_relative)});
  }
  for (int i = 0; i < static_cast<int>(r.blocks.size()); ++i) {
    const BlockContainment& b = r.blocks[i].containment;
    if (b.outside_samples == 0) continue;
    r.failures.push_back(
        {FailureKind::outside_solid, i,
         printf_string("lies outside the solid: %d of %d samples (%.4g %% of its surface) are "
                       "outside by more than %.3g of the diagonal, up to %.4g of the diagonal",
                       b.outside_samples, b.samples, 100.0 * b.outside_fraction,
                       o.containment_tolerance, b.max_distance / r.diagonal)});
  }
}

void fill_overlaps(const std::vector<Component>& components, ValidationReport& report) {
  std::vector<Mesh> usable;
  std::vector<Mesh> written;  // as given: rotating may fold a block (validate_decomposition)
  std::vector<int> block_of;
  for (int i = 0; i < static_cast<int>(components.size()); ++i) {
    if (!report.blocks[i].topology.ok()) continue;
    usable.push_back(components[i].mesh);
    written.push_back(components[i].written);
    block_of.push_back(i);
  }
  report.overlap_skipped_blocks = static_cast<int>(components.size() - usable.size());
  report.overlap = check_overlaps(usable, report.options.plane_tolerance * report.diagonal,
                                  report.options.overlap_tolerance * report.solid_volume, written);
  for (OverlapPair& p : report.overlap.pairs) {
    p.first = block_of[p.first];
    p.second = block_of[p.second];
  }
  report.overlap_relative = report.overlap.total_volume / report.solid_volume;
}

// Each block's own checks (topology, height field), then their overlaps.
void check_blocks(const std::vector<Component>& components, const std::vector<BlockInput>& inputs,
                  ValidationReport& report, WorkCounter* counter) {
  const ValidateOptions& o = report.options;
  const double plane_tolerance = o.plane_tolerance * report.diagonal;
  tbb::parallel_for(std::size_t{0}, components.size(), [&](std::size_t i) {
    const Component& c = components[i];
    report.blocks[i] = check_block(c, inputs[c.input], plane_tolerance, o.angle_tolerance_deg);
    count_add(counter);
  });
  fill_overlaps(components, report);
  count_add(counter);
}

// The solid's own check, then coverage beside containment.
void check_against_solid(const Mesh& solid, const std::vector<Mesh>& meshes,
                         ValidationReport& report, WorkCounter* counter) {
  const ValidateOptions& o = report.options;
  require_usable_solid(solid);
  count_add(counter);
  tbb::parallel_invoke(
      [&] {
        report.coverage = check_coverage(solid, meshes, o.coverage_tolerance * report.diagonal,
                                         {o.coverage_samples, o.seed});
        count_add(counter);
      },
      [&] {
        report.containment =
            check_containment(solid, meshes, o.containment_tolerance * report.diagonal,
                              {o.containment_samples, o.seed});
        count_add(counter);
      });
}

void fill_volume_figures(ValidationReport& report) {
  report.block_count = static_cast<int>(report.blocks.size());
  double total = 0.0;
  double smallest = std::numeric_limits<double>::infinity();
  for (const BlockReport& b : report.blocks) {
    total += b.volume;
    smallest = std::min(smallest, b.volume);
  }
  report.smallest_block_volume = report.blocks.empty() ? 0.0 : smallest;
  report.smallest_block_relative = report.smallest_block_volume / report.solid_volume;
  report.total_block_relative = total / report.solid_volume;
}

}  // namespace

std::string_view to_string(FailureKind kind) {
  static constexpr std::array<std::string_view, 14> names = {
      "no_blocks",        "empty_input",       "open",
      "non_manifold",     "misoriented",       "inward",
      "degenerate_faces", "self_intersecting", "not_height_field",
      "below_base",       "overlap",           "overlap_not_computed",
      "uncovered",        "outside_solid"};
  return names[static_cast<int>(kind)];
}

void check_options(const ValidateOptions& o) {
  require_range(o.angle_tolerance_deg, 0.0, 89.999999, "angle_tolerance_deg");
  require_range(o.plane_tolerance, 0.0, 1e-3, "plane_tolerance");
  require_range(o.overlap_tolerance, 0.0, 1e-3, "overlap_tolerance");
  require_range(o.coverage_tolerance, 0.0, 1e-2, "coverage_tolerance");
  require_range(o.containment_tolerance, 0.0, 1e-2, "containment_tolerance");
  require_range(o.coverage_samples, 0, 1e7, "coverage_samples");
  require_range(o.containment_samples, 0, 1e7, "containment_samples");
}

ValidationReport validate_decomposition(const Mesh& input_solid,
                                        const std::vector<BlockInput>& inputs,
                                        const ValidateOptions& options,
                                        const Eigen::Matrix3d& rotation, WorkCounter* counter) {
  check_options(options);
  require_rotation(rotation);
  require_well_formed(input_solid, "the solid");
  for (const BlockInput& input : inputs) require_well_formed(input.mesh, "block " + input.name);
  const Mesh solid = merge_coincident_vertices(rotated(input_solid, rotation));

  ValidationReport report;
  report.options = options;
  report.diagonal = bounding_box_diagonal(solid);
  report.solid_volume = signed_volume(solid);
  report.solid_area = surface_area(solid);

  std::vector<Component> components;
  for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
    // Split and checked as given: rotating rounds again, which can fold a surface whose
    // vertices lie a few ulps apart, a defect of the copy that the file does not have.
    std::vector<Mesh> parts = split_components(inputs[i].mesh);
    for (int k = 0; k < static_cast<int>(parts.size()); ++k)
      components.push_back({rotated(parts[k], rotation), std::move(parts[k]), i, k});
  }
  report.blocks.resize(components.size());
  count_start(counter, static_cast<std::int64_t>(components.size()) + 4, "checks");
  std::vector<Mesh> meshes;
  meshes.reserve(components.size());
  for (const Component& c : components) meshes.push_back(c.mesh);
  // The checks of the blocks and those against the solid are independent, and each has serial
  // parts (tree builds, sampling, the overlap scan): run side by side, they keep both cores busy.
  tbb::parallel_invoke([&] { check_blocks(components, inputs, report, counter); },
                       [&] { check_against_solid(solid, meshes, report, counter); });
  for (std::size_t i = 0; i < components.size(); ++i)
    report.blocks[i].containment = report.containment.blocks[i];
  fill_volume_figures(report);

  for (int i = 0; i < static_cast<int>(report.blocks.size()); ++i) {
    add_topology_failures(report.blocks[i], i, report.failures);
    add_height_field_failures(report.blocks[i], i, report.failures);
  }
  for (const BlockInput& input : inputs) {
    if (input.mesh.faces.empty()) {
      report.failures.push_back(
          {FailureKind::empty_input, -1, "block input " + input.name + " has no faces"});
    }
  }
  add_global_failures(report);
  report.valid = report.failures.empty();
  return report;
}

}  // namespace hfb
