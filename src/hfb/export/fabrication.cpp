#include "hfb/export/fabrication.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "hfb/core/error.hpp"
#include "hfb/export/assembly.hpp"
#include "hfb/export/chamber_fit.hpp"
#include "hfb/export/decomposition_writer.hpp"
#include "hfb/export/gltf.hpp"
#include "hfb/export/heightmap.hpp"
#include "hfb/export/json_values.hpp"
#include "hfb/export/threemf.hpp"
#include "hfb/mesh/io.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

using nlohmann::json;

json rows_json(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back(json::array({m(r, 0), m(r, 1), m(r, 2), m(r, 3)}));
  return rows;
}

std::string stock_text(const Vec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "%.3f x %.3f x %.3f mm", v.x(), v.y(), v.z());
  return text;
}

void write_json(const json& content, const fs::path& path) {
  std::ofstream file(path);
  file << content.dump(2) << '\n';
  if (!file) throw IoError("cannot write '" + path.string() + "'");
}

struct Posed {
  FabricationPose pose;
  LaidBlock laid;
};

std::vector<Posed> pose_blocks(const Decomposition& d, const DecomposeOptions& options) {
  const int count = static_cast<int>(d.blocks.blocks.size());
  std::vector<Posed> result;
  for (int i = 0; i < count; ++i) {
    const Block& b = d.blocks.blocks[i];
    Posed p;
    p.pose = fabrication_pose(b.mesh, b.direction, d.rotation, options.unit, options.chamber_mm,
                              chamber_tolerance_mm);
    p.laid = {fs::path(block_file_name(i, count)).stem().string(), b.direction,
              apply_pose(b.mesh, p.pose), p.pose.to_assembly_mm};
    result.push_back(std::move(p));
  }
  return result;
}

// --heightmap-resolution, or default_heightmap_pixels along the largest footprint side.
double pixels_per_mm(const std::vector<Posed>& blocks, const DecomposeOptions& options) {
  if (options.heightmap_pixels_per_mm) return *options.heightmap_pixels_per_mm;
  double longest = 0.0;
  for (const Posed& p : blocks) {
    longest = std::max({longest, p.pose.stock_mm.x(), p.pose.stock_mm.y()});
  }
  return longest > 0.0 ? default_heightmap_pixels / longest : 1.0;
}

// Each block's STL and height map (in parallel: the files do not depend on each other), and its
// "fabrication" entry.
void write_block_files(const std::vector<Posed>& blocks, double resolution, const fs::path& folder,
                       json& manifest) {
  fs::create_directories(folder / "fabrication");
  tbb::parallel_for(std::size_t{0}, blocks.size(), [&](std::size_t i) {
    const Posed& p = blocks[i];
    const std::string stem = "fabrication/" + p.laid.name;
    write_mesh(p.laid.mesh_mm, folder / (stem + ".stl"));
    const HeightMap map = height_map(p.laid.mesh_mm, p.pose.stock_mm, resolution);
    write_height_png(map, folder / (stem + "-height.png"));
    write_json(height_map_sidecar(map, p.laid.name + "-height.png"),
               folder / (stem + "-height.json"));
  });
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Posed& p = blocks[i];
    const std::string stem = "fabrication/" + p.laid.name;
    manifest["blocks"][i]["fabrication"] = {{"stl", stem + ".stl"},
                                            {"height_map", stem + "-height.png"},
                                            {"height_map_sidecar", stem + "-height.json"},
                                            {"stock_mm", vector_json(p.pose.stock_mm)},
                                            {"to_assembly_mm", rows_json(p.pose.to_assembly_mm)}};
  }
}

// The "chamber" section and the per-block verdicts; one warning per block that does not fit.
std::vector<std::string> check_chamber(const std::vector<Posed>& blocks, const Vec3& chamber_mm,
                                       json& manifest) {
  std::vector<std::string> warnings;
  json not_fitting = json::array();
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Vec3& stock = blocks[i].pose.stock_mm;
    const ChamberFit fit = check_chamber_fit(stock, chamber_mm, chamber_tolerance_mm);
    json& entry = manifest["blocks"][i]["fabrication"];
    entry["fits_chamber"] = fit.fits();
    if (fit.fits()) continue;
    entry["chamber_problem"] = fit.reason;
    not_fitting.push_back({{"block", i}, {"stock_mm", vector_json(stock)}, {"reason", fit.reason}});
    warnings.push_back(blocks[i].laid.name + " (stock " + stock_text(stock) +
                       ") does not fit the chamber " + stock_text(chamber_mm) + ": " + fit.reason);
  }
  manifest["chamber"] = {{"size_mm", vector_json(chamber_mm)},
                         {"tolerance_mm", chamber_tolerance_mm},
                         {"all_fit", not_fitting.empty()},
                         {"not_fitting", not_fitting}};
  return warnings;
}

// The thin blocks' indices, thinnest first (ties by index).
std::vector<int> thinnest_first(const std::vector<Posed>& blocks) {
  std::vector<int> thin;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i].pose.stock_mm.minCoeff() < thin_stock_mm) thin.push_back(static_cast<int>(i));
  }
  std::stable_sort(thin.begin(), thin.end(), [&](int a, int b) {
    return blocks[a].pose.stock_mm.minCoeff() < blocks[b].pose.stock_mm.minCoeff();
  });
  return thin;
}

// "N blocks are under 1 mm thin ...", naming the thinnest few, for more than
// listed_warnings of them.
std::string thin_summary(const std::vector<int>& thin, const std::vector<Posed>& blocks,
                         double volume_mm3, double fraction) {
  std::string text;
  char part[192];
  for (std::size_t k = 0; k < listed_warnings; ++k) {
    std::snprintf(part, sizeof part, "%s (%.3f mm)", blocks[thin[k]].laid.name.c_str(),
                  blocks[thin[k]].pose.stock_mm.minCoeff());
    text += (k == 0 ? "" : k + 1 == listed_warnings ? " and " : ", ") + std::string(part);
  }
  std::snprintf(part, sizeof part,
                "%zu blocks are under %.3g mm thin: hard to clamp and mill; together they hold "
                "%.3g mm^3, %.2g of all blocks; the thinnest: ",
                thin.size(), thin_stock_mm, volume_mm3, fraction);
  return part + text + " (decomposition.json: blocks[].fabrication.thin)";
}

// Per block "thin"; a warning per block whose stock has a side under thin_stock_mm, or one for
// all of them when there are more than listed_warnings.
std::vector<std::string> check_thin(const Decomposition& d, const std::vector<Posed>& blocks,
                                    Unit unit, json& manifest) {
  double total = 0.0;
  for (const Block& b : d.blocks.blocks) total += b.volume;
  const double mm3_per_unit3 = std::pow(millimetres_per_unit(unit), 3);
  const std::vector<int> thin = thinnest_first(blocks);
  for (std::size_t i = 0; i < blocks.size(); ++i)
    manifest["blocks"][i]["fabrication"]["thin"] = false;
  double thin_volume = 0.0;
  for (int i : thin) {
    manifest["blocks"][i]["fabrication"]["thin"] = true;
    thin_volume += d.blocks.blocks[i].volume;
  }
  const auto fraction = [&](double volume) { return total > 0.0 ? volume / total : 0.0; };
  if (thin.size() > listed_warnings) {
    return {thin_summary(thin, blocks, thin_volume * mm3_per_unit3, fraction(thin_volume))};
  }
  std::vector<int> by_index = thin;
  std::sort(by_index.begin(), by_index.end());
  std::vector<std::string> warnings;
  for (int i : by_index) {
    const Vec3& stock = blocks[i].pose.stock_mm;
    const double volume = d.blocks.blocks[i].volume;
    char text[192];
    std::snprintf(text, sizeof text,
                  "is %.3f mm thin, under %.3g mm: hard to clamp and mill; it holds %.3g mm^3, "
                  "%.2g of all blocks",
                  stock.minCoeff(), thin_stock_mm, volume * mm3_per_unit3, fraction(volume));
    warnings.push_back(blocks[i].laid.name + " (stock " + stock_text(stock) + ") " + text);
  }
  return warnings;
}

json steps_json(const std::vector<AssemblyStep>& steps) {
  json result = json::array();
  for (const AssemblyStep& s : steps) {
    result.push_back({{"block", s.block}, {"blocked_by", s.blocked_by}});
  }
  return result;
}

std::string names(const std::vector<int>& indices, const std::vector<Posed>& blocks) {
  std::string text;
  for (int i : indices) text += (text.empty() ? "" : ", ") + blocks[i].laid.name;
  return text;
}

// A warning per block that cannot slide into place, or one for all of them when there are
// more than listed_warnings, naming the first few in assembly order.
std::vector<std::string> stuck_warnings(const std::vector<AssemblyStep>& stuck,
                                        const std::vector<Posed>& blocks) {
  std::vector<std::string> warnings;
  if (stuck.size() <= listed_warnings) {
    for (const AssemblyStep& s : stuck) {
      warnings.push_back(blocks[s.block].laid.name + " cannot slide into place along " +
                         std::string(to_string(s.insertion)) +
                         " (milling frame): " + names(s.blocked_by, blocks) +
                         " block the way in every assembly order found");
    }
    return warnings;
  }
  std::string first;
  for (std::size_t k = 0; k < listed_warnings; ++k) {
    const AssemblyStep& s = stuck[k];
    first += (k == 0 ? "" : ", ") + blocks[s.block].laid.name + " along " +
             std::string(to_string(s.insertion)) + " (" + names(s.blocked_by, blocks) +
             " in the way)";
  }
  return {std::to_string(stuck.size()) +
          " blocks cannot slide into place in any assembly order found; the first: " + first +
          " (milling frame; decomposition.json: assembly.steps[].blocked_by)"};
}

// The "assembly" section and the per-block steps; warnings for the blocks that cannot slide in.
std::vector<std::string> plan(const Decomposition& d, const std::vector<Posed>& blocks,
                              json& manifest) {
  Box all;
  for (const Block& b : d.blocks.blocks) all.extend(bounding_box(b.mesh));
  const AssemblyPlan assembly = plan_assembly(
      d.blocks.blocks, assembly_tolerance_fraction * std::max(all.diagonal(), 1e-300));
  std::vector<AssemblyStep> stuck;
  json order = json::array();
  for (std::size_t k = 0; k < assembly.order.size(); ++k) {
    const AssemblyStep& s = assembly.order[k];
    const Direction insertion = s.insertion;
    json& entry = manifest["blocks"][s.block]["fabrication"];
    entry["assembly_step"] = k;
    entry["insertion_direction"] = std::string(to_string(insertion));
    entry["insertion_vector"] = vector_json(d.rotation.transpose() * unit_vector(insertion));
    order.push_back(s.block);
    if (!s.blocked_by.empty()) stuck.push_back(s);
  }
  const bool reordered =
      !std::equal(assembly.order.begin(), assembly.order.end(), assembly.inverse_processing.begin(),
                  [](const AssemblyStep& a, const AssemblyStep& b) { return a.block == b.block; });
  manifest["assembly"] = {
      {"order", order},
      {"collision_free", assembly.collision_free()},
      {"reordered", reordered},
      {"steps", steps_json(assembly.order)},
      {"inverse_processing_order", steps_json(assembly.inverse_processing)},
      {"tolerance", assembly.tolerance},
  };
  return stuck_warnings(stuck, blocks);
}

}  // namespace

std::vector<std::string> write_fabrication(const Decomposition& d, const DecomposeOptions& options,
                                           const fs::path& folder, json& manifest) {
  const std::vector<Posed> blocks = pose_blocks(d, options);
  const double resolution = pixels_per_mm(blocks, options);
  std::vector<LaidBlock> laid;
  laid.reserve(blocks.size());
  for (const Posed& p : blocks) laid.push_back(p.laid);
  tbb::parallel_invoke([&] { write_block_files(blocks, resolution, folder, manifest); },
                       [&] { write_threemf(laid, folder / "assembly.3mf"); },
                       [&] { write_glb(laid, folder / "assembly.glb"); });
  manifest["fabrication"] = {{"millimetres_per_model_unit", millimetres_per_unit(options.unit)},
                             {"height_map_pixels_per_mm", resolution},
                             {"stl", "fabrication/block-NN.stl"},
                             {"assembly_3mf", "assembly.3mf"},
                             {"assembly_glb", "assembly.glb"}};
  std::vector<std::string> warnings;
  if (options.chamber_mm) warnings = check_chamber(blocks, *options.chamber_mm, manifest);
  const std::vector<std::string> thin = check_thin(d, blocks, options.unit, manifest);
  warnings.insert(warnings.end(), thin.begin(), thin.end());
  const std::vector<std::string> stuck = plan(d, blocks, manifest);
  warnings.insert(warnings.end(), stuck.begin(), stuck.end());
  return warnings;
}

}  // namespace hfb
