// The validation report as a readable table and as JSON.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "hfb/validate/printf_string.hpp"
#include "hfb/validate/validate.hpp"

namespace hfb {
namespace {

using nlohmann::json;
using validate_detail::printf_string;

std::string block_label(const ValidationReport& r, int index) {
  if (index < 0) return "decomposition";
  const BlockReport& b = r.blocks[index];
  return printf_string("block %d (%s, component %d)", index, b.name.c_str(), b.component);
}

std::string topology_cell(const TopologyReport& t) {
  if (t.ok()) return "ok";
  std::string cell;
  const auto add = [&cell](const char* item) {
    cell += (cell.empty() ? "" : ",") + std::string(item);
  };
  if (!t.closed()) add("open");
  if (!t.manifold()) add("non-manifold");
  if (!t.consistently_oriented()) add("misoriented");
  if (t.consistently_oriented() && t.closed() && t.manifold() && !t.outward()) add("inward");
  if (t.degenerate_faces > 0) add("degenerate");
  if (t.self_intersecting_pairs > 0 || (!t.self_intersection_checked && cell.empty()))
    add("self-intersecting");
  return cell;
}

std::string height_field_cell(const HeightFieldReport& h) {
  if (h.ok()) return "ok";
  std::string cell;
  if (h.violating_faces > 0)
    cell = printf_string("%.3g%% %.1fdeg", 100.0 * h.violating_fraction, h.worst_overhang_deg);
  if (h.below_base_vertices > 0) cell += cell.empty() ? "below base" : ",below base";
  return cell;
}

json to_json(const Box& box) {
  return {{"min", {box.lo.x(), box.lo.y(), box.lo.z()}},
          {"max", {box.hi.x(), box.hi.y(), box.hi.z()}}};
}

json to_json(const TopologyReport& t) {
  return {{"ok", t.ok()},
          {"vertices", t.vertices},
          {"faces", t.faces},
          {"closed", t.closed()},
          {"manifold", t.manifold()},
          {"consistently_oriented", t.consistently_oriented()},
          {"outward", t.outward()},
          {"boundary_edges", t.boundary_edges},
          {"non_manifold_edges", t.non_manifold_edges},
          {"non_manifold_vertices", t.non_manifold_vertices},
          {"misoriented_edges", t.misoriented_edges},
          {"degenerate_faces", t.degenerate_faces},
          {"self_intersection_checked", t.self_intersection_checked},
          {"self_intersecting_pairs", t.self_intersecting_pairs}};
}

json to_json(const HeightFieldReport& h) {
  return {{"ok", h.ok()},
          {"direction", std::string(to_string(h.direction))},
          {"base", h.base},
          {"base_declared", h.base_declared},
          {"area", h.area},
          {"base_area", h.base_area},
          {"violating_faces", h.violating_faces},
          {"violating_area", h.violating_area},
          {"violating_fraction", h.violating_fraction},
          {"worst_overhang_deg", h.worst_overhang_deg},
          {"below_base_vertices", h.below_base_vertices},
          {"max_below_base", h.max_below_base}};
}

json to_json(const BlockReport& b) {
  return {{"name", b.name},
          {"input", b.input},
          {"component", b.component},
          {"direction", std::string(to_string(b.height_field.direction))},
          {"direction_inferred", b.direction_inferred},
          {"volume", b.volume},
          {"box", to_json(b.box)},
          {"topology", to_json(b.topology)},
          {"height_field", to_json(b.height_field)},
          {"containment",
           {{"samples", b.containment.samples},
            {"outside_samples", b.containment.outside_samples},
            {"outside_fraction", b.containment.outside_fraction},
            {"max_distance", b.containment.max_distance}}}};
}

json to_json_overlap(const ValidationReport& r) {
  json pairs = json::array();
  for (const OverlapPair& p : r.overlap.pairs) {
    pairs.push_back({{"blocks", {p.first, p.second}},
                     {"volume", p.overlap.volume},
                     {"computed", p.overlap.computed}});
  }
  return {{"pairs_tested", r.overlap.pairs_tested},
          {"skipped_blocks", r.overlap_skipped_blocks},
          {"total_volume", r.overlap.total_volume},
          {"relative", r.overlap_relative},
          {"pairs_not_computed", r.overlap.pairs_not_computed},
          {"pairs", pairs}};
}

json to_json(const ValidateOptions& o) {
  return {{"angle_tolerance_deg", o.angle_tolerance_deg},
          {"plane_tolerance", o.plane_tolerance},
          {"overlap_tolerance", o.overlap_tolerance},
          {"coverage_tolerance", o.coverage_tolerance},
          {"containment_tolerance", o.containment_tolerance},
          {"coverage_samples", o.coverage_samples},
          {"containment_samples", o.containment_samples},
          {"seed", o.seed},
          {"unit", std::string(to_string(o.unit))}};
}

}  // namespace

std::string to_text(const ValidationReport& r) {
  const std::string unit(to_string(r.options.unit));
  std::string text =
      printf_string("solid: volume %.6g %s^3, area %.6g %s^2, diagonal %.6g %s\n", r.solid_volume,
                    unit.c_str(), r.solid_area, unit.c_str(), r.diagonal, unit.c_str());
  text += printf_string("%4s  %-28s %4s %3s %8s %12s  %-22s %-20s %s\n", "#", "file", "comp", "dir",
                        "faces", "volume", "topology", "height field", "outside");
  for (int i = 0; i < static_cast<int>(r.blocks.size()); ++i) {
    const BlockReport& b = r.blocks[i];
    const std::string direction =
        std::string(to_string(b.height_field.direction)) + (b.direction_inferred ? "?" : "");
    const std::string outside =
        b.containment.outside_samples == 0
            ? "ok"
            : printf_string("%.3g%%", 100.0 * b.containment.outside_fraction);
    text += printf_string("%4d  %-28s %4d %3s %8d %12.6g  %-22s %-20s %s\n", i, b.name.c_str(),
                          b.component, direction.c_str(), b.topology.faces, b.volume,
                          topology_cell(b.topology).c_str(),
                          height_field_cell(b.height_field).c_str(), outside.c_str());
  }
  if (std::any_of(r.blocks.begin(), r.blocks.end(),
                  [](const BlockReport& b) { return b.direction_inferred; })) {
    text += "(? = direction inferred)\n";
  }
  text += printf_string(
      "blocks:      %d, smallest %.6g %s^3 (%.4g %% of the solid), all together %.6g %% of the "
      "solid\n",
      r.block_count, r.smallest_block_volume, unit.c_str(), 100.0 * r.smallest_block_relative,
      100.0 * r.total_block_relative);
  text += printf_string(
      "overlap:     %d pairs measured, total %.6g %s^3 (%.4g %% of the solid, tolerance %.4g "
      "%%)%s\n",
      r.overlap.pairs_tested, r.overlap.total_volume, unit.c_str(), 100.0 * r.overlap_relative,
      100.0 * r.options.overlap_tolerance,
      r.overlap_skipped_blocks > 0
          ? printf_string("; %d defective blocks not measured", r.overlap_skipped_blocks).c_str()
          : "");
  text += printf_string(
      "coverage:    %d samples on the solid, %d uncovered (%.4g %% of its area); distance to the "
      "blocks max %.3g, mean %.3g of the diagonal\n",
      r.coverage.samples, r.coverage.uncovered_samples, 100.0 * r.coverage.uncovered_fraction,
      r.coverage.max_distance_relative, r.coverage.mean_distance_relative);
  text += printf_string(
      "containment: %d samples on the blocks, %d outside the solid (%.4g %% of their area), "
      "up to %.3g of the diagonal\n",
      r.containment.samples, r.containment.outside_samples, 100.0 * r.containment.outside_fraction,
      r.containment.max_distance_relative);
  for (const Failure& f : r.failures) {
    text += printf_string("FAIL %s: %s\n", block_label(r, f.block).c_str(), f.message.c_str());
  }
  text += r.valid ? "verdict: VALID\n"
                  : printf_string("verdict: INVALID (%zu failure%s)\n", r.failures.size(),
                                  r.failures.size() == 1 ? "" : "s");
  return text;
}

std::string to_json(const ValidationReport& r) {
  json blocks = json::array();
  for (const BlockReport& b : r.blocks) blocks.push_back(to_json(b));
  json failures = json::array();
  for (const Failure& f : r.failures) {
    json entry = {{"kind", std::string(to_string(f.kind))}, {"message", f.message}};
    entry["block"] = f.block >= 0 ? json(f.block) : json(nullptr);
    failures.push_back(entry);
  }
  const json report = {
      {"valid", r.valid},
      {"options", to_json(r.options)},
      {"solid", {{"volume", r.solid_volume}, {"area", r.solid_area}, {"diagonal", r.diagonal}}},
      {"block_count", r.block_count},
      {"smallest_block_volume", r.smallest_block_volume},
      {"smallest_block_relative", r.smallest_block_relative},
      {"total_block_relative", r.total_block_relative},
      {"blocks", blocks},
      {"overlap", to_json_overlap(r)},
      {"coverage",
       {{"samples", r.coverage.samples},
        {"uncovered_samples", r.coverage.uncovered_samples},
        {"uncovered_fraction", r.coverage.uncovered_fraction},
        {"max_distance_relative", r.coverage.max_distance_relative},
        {"mean_distance_relative", r.coverage.mean_distance_relative}}},
      {"containment",
       {{"samples", r.containment.samples},
        {"outside_samples", r.containment.outside_samples},
        {"outside_fraction", r.containment.outside_fraction},
        {"max_distance_relative", r.containment.max_distance_relative}}},
      {"failures", failures}};
  return report.dump(2);
}

}  // namespace hfb
