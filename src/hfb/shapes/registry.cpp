#include "hfb/shapes/registry.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <type_traits>

#include "hfb/core/error.hpp"
#include "hfb/shapes/option_checks.hpp"
#include "hfb/shapes/shapes.hpp"

namespace hfb::shapes {
namespace {

// "a, b, c" from the names of `items`.
template <class Items, class Name>
std::string join_names(const Items& items, Name name_of) {
  std::string joined;
  for (const auto& item : items) {
    if (!joined.empty()) joined += ", ";
    joined += name_of(item);
  }
  return joined;
}

template <class Number>
Number parse_number(const std::string& shape, const std::string& name, const std::string& text) {
  Number value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  bool ok = error == std::errc() && end == text.data() + text.size() && !text.empty();
  if constexpr (std::is_floating_point_v<Number>) ok = ok && std::isfinite(value);
  if (!ok) {
    const char* kind = std::is_floating_point_v<Number> ? "a number"
                       : std::is_signed_v<Number>       ? "an integer"
                                                        : "a non-negative integer";
    throw UsageError(shape + ": parameter " + name + " = '" + text + "' is not " + kind);
  }
  return value;
}

template <class Number>
std::string format_default(Number value) {
  if constexpr (std::is_floating_point_v<Number>) {
    return detail::format_number(value);
  } else {
    return std::to_string(value);
  }
}

// One parameter: a field of the options struct, settable from text.
template <class Options>
struct Field {
  ShapeParameter info;
  std::function<void(Options&, const std::string& shape, const std::string& text)> set;
};

template <class Options, class Number>
Field<Options> field(const char* name, Number Options::*member, const char* description) {
  return {{name, format_default(Options{}.*member), description},
          [member, name](Options& options, const std::string& shape, const std::string& text) {
            options.*member = parse_number<Number>(shape, name, text);
          }};
}

struct Entry {
  ShapeInfo info;
  std::function<Mesh(const std::map<std::string, std::string>&)> generate;
};

template <class Options>
Entry make_entry(const char* name, const char* description, std::vector<Field<Options>> fields,
                 Mesh (*generate)(const Options&)) {
  Entry entry;
  entry.info.name = name;
  entry.info.description = description;
  for (const Field<Options>& f : fields) entry.info.parameters.push_back(f.info);
  entry.generate = [shape = std::string(name), fields,
                    generate](const std::map<std::string, std::string>& given) {
    Options options{};
    for (const auto& [key, text] : given) {
      const auto found = std::find_if(fields.begin(), fields.end(),
                                      [&name = key](const auto& f) { return name == f.info.name; });
      if (found == fields.end()) {
        std::string message = shape;
        message += ": unknown parameter '" + key + "'; valid parameters: ";
        message += join_names(fields, [](const auto& f) { return f.info.name; });
        throw UsageError(message);
      }
      found->set(options, shape, text);
    }
    return generate(options);
  };
  return entry;
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      make_entry<BoxOptions>(
          "box", "axis-aligned box with its minimum corner at the origin",
          {field("size_x", &BoxOptions::size_x, "extent along x, model units, (0, 1e6]"),
           field("size_y", &BoxOptions::size_y, "extent along y, model units, (0, 1e6]"),
           field("size_z", &BoxOptions::size_z, "extent along z, model units, (0, 1e6]"),
           field("resolution", &BoxOptions::resolution,
                 "grid cells along the longest side, [1, 1000]")},
          &box),
      make_entry<LShapeOptions>(
          "l-shape", "L profile in the xz plane (foot along x, upright along z) extruded along y",
          {field("width", &LShapeOptions::width, "foot length along x, model units, (0, 1e6]"),
           field("height", &LShapeOptions::height, "upright height along z, model units, (0, 1e6]"),
           field("depth", &LShapeOptions::depth, "extrusion along y, model units, (0, 1e6]"),
           field("thickness", &LShapeOptions::thickness,
                 "thickness of foot and upright, model units, (0, min(width, height))"),
           field("resolution", &LShapeOptions::resolution,
                 "grid cells along the longest side, [1, 1000]")},
          &l_shape),
      make_entry<StairsOptions>(
          "stairs", "staircase profile in the xz plane, rising along +x, extruded along y",
          {field("steps", &StairsOptions::steps, "number of steps, [1, 1000]"),
           field("tread", &StairsOptions::tread, "step length along x, model units, (0, 1e6]"),
           field("rise", &StairsOptions::rise, "step height along z, model units, (0, 1e6]"),
           field("depth", &StairsOptions::depth, "extrusion along y, model units, (0, 1e6]"),
           field("resolution", &StairsOptions::resolution,
                 "grid cells along the longest side, [1, 1000]")},
          &stairs),
      make_entry<MushroomOptions>(
          "mushroom", "square stem under a wider, domed square cap that overhangs it on all sides",
          {field("stem_width", &MushroomOptions::stem_width,
                 "stem side length, model units, (0, cap_width)"),
           field("stem_height", &MushroomOptions::stem_height, "model units, (0, 1e6]"),
           field("cap_width", &MushroomOptions::cap_width,
                 "cap side length, model units, (stem_width, 1e6]"),
           field("cap_height", &MushroomOptions::cap_height,
                 "cap thickness at its edges, model units, (0, 1e6]"),
           field("dome_height", &MushroomOptions::dome_height,
                 "rise of the cap's top at its centre (0: flat), model units, [0, 1e6]"),
           field("resolution", &MushroomOptions::resolution,
                 "grid cells along the longest side, [1, 1000]")},
          &mushroom),
      make_entry<HoledSlabOptions>(
          "holed-slab", "slab with a row of square through-holes (genus = holes, default 3)",
          {field("width", &HoledSlabOptions::width,
                 "extent along x, model units, (holes * hole_size, 1e6]"),
           field("depth", &HoledSlabOptions::depth,
                 "extent along y, model units, (hole_size, 1e6]"),
           field("thickness", &HoledSlabOptions::thickness,
                 "extent along z, model units, (0, 1e6]"),
           field("holes", &HoledSlabOptions::holes,
                 "number of through-holes (the genus), [1, 100]"),
           field("hole_size", &HoledSlabOptions::hole_size,
                 "side of each square hole, model units, (0, 1e6]"),
           field("resolution", &HoledSlabOptions::resolution,
                 "grid cells along the longest side, [1, 1000]")},
          &holed_slab),
      make_entry<HollowBoxOptions>(
          "hollow-box", "cube with a cubic cavity in its middle (two components)",
          {field("size", &HollowBoxOptions::size, "side length, model units, (0, 1e6]"),
           field("wall", &HollowBoxOptions::wall, "wall thickness, model units, (0, size / 2)"),
           field("resolution", &HollowBoxOptions::resolution,
                 "grid cells along a side, [1, 1000]")},
          &hollow_box),
      make_entry<SpikyCubeOptions>(
          "spiky-cube", "cube with square-pyramid spikes on its faces (the paper's Figure 6)",
          {field("size", &SpikyCubeOptions::size, "cube side length, model units, (0, 1e6]"),
           field("spikes", &SpikyCubeOptions::spikes,
                 "spikes along each side of a face (spikes^2 per face), [1, 50]"),
           field("spike_height", &SpikyCubeOptions::spike_height,
                 "pyramid height, model units, (0, 1e6]"),
           field("spike_base", &SpikyCubeOptions::spike_base,
                 "pyramid base side / tile side, (0, 1)"),
           field("resolution", &SpikyCubeOptions::resolution,
                 "grid cells along a cube side, [1, 1000]")},
          &spiky_cube),
      make_entry<SphereOptions>("sphere",
                                "icosphere centred at the origin (20 * 4^subdivisions faces)",
                                {field("radius", &SphereOptions::radius, "model units, (0, 1e6]"),
                                 field("subdivisions", &SphereOptions::subdivisions, "[0, 9]")},
                                &sphere),
      make_entry<HollowSphereOptions>(
          "hollow-sphere", "sphere around a spherical cavity (two components)",
          {field("radius", &HollowSphereOptions::radius, "model units, (0, 1e6]"),
           field("cavity_radius", &HollowSphereOptions::cavity_radius,
                 "model units, (0, the outer faces' least distance to the centre)"),
           field("subdivisions", &HollowSphereOptions::subdivisions,
                 "of both icospheres (40 * 4^subdivisions faces), [0, 9]")},
          &hollow_sphere),
      make_entry<NoisySphereOptions>(
          "noisy-sphere",
          "icosphere with every vertex moved along its normal by a random amount (high-frequency "
          "detail for --smooth)",
          {field("radius", &NoisySphereOptions::radius, "model units, (0, 1e6]"),
           field("subdivisions", &NoisySphereOptions::subdivisions, "[0, 9]"),
           field("amplitude", &NoisySphereOptions::amplitude,
                 "displacement, fraction of the mean edge length, [0, 0.3]"),
           field("seed", &NoisySphereOptions::seed,
                 "of the displacements; same seed, same mesh, [0, 2^64)")},
          &noisy_sphere),
      make_entry<TorusOptions>("torus", "torus (genus 1) around the z axis, centred at the origin",
                               {field("major_radius", &TorusOptions::major_radius,
                                      "tube centre to z axis, model units, (0, 1e6]"),
                                field("minor_radius", &TorusOptions::minor_radius,
                                      "tube radius, model units, (0, major_radius)"),
                                field("major_segments", &TorusOptions::major_segments,
                                      "segments around the z axis, [3, 4000]"),
                                field("minor_segments", &TorusOptions::minor_segments,
                                      "segments around the tube, [3, 4000]")},
                               &torus),
      make_entry<BlobOptions>(
          "blob",
          "organic metaball body with a head, a thin ear and a thin arm (CGAL surface mesher)",
          {field("thickness", &BlobOptions::thickness,
                 "ear thickness and arm diameter, model units, [0.08, 0.4]"),
           field("resolution", &BlobOptions::resolution,
                 "facet circumradius at most 2 / resolution model units, [4, 400]"),
           field("seed", &BlobOptions::seed,
                 "initial surface samples; same seed, same mesh, [0, 2^64)")},
          &blob),
  };
  return all;
}

}  // namespace

std::vector<ShapeInfo> list_shapes() {
  std::vector<ShapeInfo> infos;
  for (const Entry& entry : entries()) infos.push_back(entry.info);
  return infos;
}

Mesh generate_shape(const std::string& name, const std::map<std::string, std::string>& parameters) {
  for (const Entry& entry : entries()) {
    if (entry.info.name == name) return entry.generate(parameters);
  }
  throw UsageError("unknown shape '" + name + "'; valid shapes: " +
                   join_names(entries(), [](const Entry& e) { return e.info.name; }));
}

}  // namespace hfb::shapes
