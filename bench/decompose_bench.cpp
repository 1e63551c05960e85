// The whole pipeline on every shared model (with the paper's settings, ../shared/models/
// paper.csv) and on every generated shape: speed (time per stage, wall time, peak memory),
// quality (blocks, smallest and total block volume, validator's verdict) and robustness (exit
// class of every run under a time limit). Each run is `hfblocks decompose` in a child process,
// killed at the time limit; its figures are read from OUTDIR/decomposition.json. Writes
// bench/results/<date>-<label>.md and .csv. Usage and columns: docs/bench.md.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <signal.h>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "hfb/core/error.hpp"
#include "hfb/core/random.hpp"
#include "hfb/mesh/io.hpp"
#include "hfb/mesh/load.hpp"
#include "hfb/orient/rotation.hpp"
#include "hfb/shapes/registry.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Settings {
  std::string label = "run";
  double time_limit_seconds = 120.0;     ///< per run, > 0; a run is killed after it
  std::vector<std::string> filters;      ///< run names must contain one of them; empty: all
  std::string orientation = "auto";      ///< --orientation of decompose: auto or none
  int orientations = 1;                  ///< --orientations of decompose, 1..13
  int turned = 0;                        ///< generated shapes with random parameters, turned
  int first_turned = 1;                  ///< number (and seed) of the first of them, >= 1
  bool turned_cavities = false;          ///< the turned shapes are shapes with cavities
  bool turned_unions = false;            ///< the turned shapes are overlapping parts
  double overhang_degrees = 0.0;         ///< --overhang of decompose, degrees [0, 89]
  double simplify = 0.0;                 ///< --simplify of decompose (0: not given), (0, 1]
  bool raw_models = false;               ///< paper.csv's file even where it used a smoothed one
  bool height_limits = true;             ///< false: every run without a height limit
  fs::path hfblocks = HFB_CLI_PATH;      ///< the CLI binary
  fs::path source_dir = HFB_SOURCE_DIR;  ///< the repository root
  fs::path work_dir = HFB_BENCH_WORK_DIR;
};

// The paper's figures for one model (paper.csv); absent for generated shapes.
struct PaperFigures {
  int blocks = 0;
  double growth = 0.0, cover = 0.0, resolve = 0.0, csg = 0.0;  ///< seconds, paper's machine
};

struct Job {
  std::string name;
  fs::path input;
  std::optional<double> max_height;  ///< fraction of the bounding-box diagonal
  std::optional<PaperFigures> paper;
  std::string note;  ///< how the input was made, for the tables
};

struct ChildResult {
  int exit_code = -1;  ///< when it exited
  int signal = 0;      ///< when a signal ended it
  bool timed_out = false;
  double wall_seconds = 0.0;
  double peak_megabytes = 0.0;
};

struct RunResult {
  Job job;
  std::optional<std::size_t> faces;
  ChildResult child;
  std::optional<json> decomposition;  ///< decomposition.json when written
};

const std::vector<std::string> stages = {"orient",  "fields", "grow",  "cover",
                                         "resolve", "blocks", "merge", "validate"};

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(line);
  std::string part;
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!line.empty() && line.back() == separator) parts.emplace_back();
  return parts;
}

// Runs `args` (argv[0] a path) with stdout and stderr to `log`, in its own process group;
// kills the group at the time limit. Peak memory is the child's maximum resident set.
ChildResult run_child(const std::vector<std::string>& args, const fs::path& log,
                      double time_limit_seconds) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw hfb::IoError("cannot start '" + args[0] + "': fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    if (!std::freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), 2) < 0) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  ChildResult result;
  int status = 0;
  rusage usage{};
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  while (wait4(pid, &status, WNOHANG, &usage) == 0) {
    if (elapsed() > time_limit_seconds) {
      result.timed_out = true;
      kill(-pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  result.wall_seconds = elapsed();
  result.peak_megabytes = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::string exit_class(const ChildResult& c) {
  if (c.timed_out) return "timeout";
  if (c.signal != 0) return "signal " + std::to_string(c.signal);
  switch (c.exit_code) {
    case 0:
      return "ok";
    case 1:
      return "internal error";
    case 2:
      return "usage";
    case 3:
      return "unusable input";
    case 4:
      return "invalid result";
    case 5:
      return "i/o error";
    case 6:
      return "solver error";
    default:
      return "exit " + std::to_string(c.exit_code);
  }
}

std::optional<double> number_field(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return std::stod(text);
}

// A number as a command-line argument (the stream's shortest form, no precision lost to
// formatting for the tables).
std::string argument(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// The jobs without their height limits, each input once: where the paper also ran an input
// without a limit (cube-spike-unlimited), that run, with its figures; else the run's own,
// noted.
std::vector<Job> without_height_limits(const std::vector<Job>& jobs) {
  std::vector<Job> kept;
  for (const Job& job : jobs) {
    const auto unlimited_run = [&job](const Job& other) {
      return other.input == job.input && !other.max_height;
    };
    if (job.max_height && std::any_of(jobs.begin(), jobs.end(), unlimited_run)) continue;
    kept.push_back(job);
    if (job.max_height) {
      kept.back().note = "without the paper's height limit " + argument(*job.max_height);
      kept.back().max_height.reset();
    }
  }
  return kept;
}

// paper.csv: one job per row; the smoothed file when the paper decomposed that one, unless `raw`.
std::vector<Job> paper_jobs(const fs::path& models, bool raw) {
  std::ifstream csv(models / "paper.csv");
  std::string line;
  if (!std::getline(csv, line))
    throw hfb::IoError("cannot read " + (models / "paper.csv").string());
  std::map<std::string, std::size_t> column;
  const std::vector<std::string> header = split(line, ',');
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  std::vector<Job> jobs;
  while (std::getline(csv, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line, ',');
    const auto cell = [&](const std::string& name) { return cells.at(column.at(name)); };
    const std::string file =
        raw || cell("smooth_file").empty() ? cell("file") : cell("smooth_file");
    PaperFigures paper{std::stoi(cell("paper_blocks")), std::stod(cell("paper_s_growth")),
                       std::stod(cell("paper_s_cover")), std::stod(cell("paper_s_resolve")),
                       std::stod(cell("paper_s_csg"))};
    jobs.push_back(
        {cell("model"), models / file, number_field(cell("max_height_diag_fraction")), paper, {}});
  }
  return jobs;
}

bool selected(const Settings& s, const std::string& name) {
  if (s.filters.empty()) return true;
  for (const std::string& f : s.filters) {
    if (name.find(f) != std::string::npos) return true;
  }
  return false;
}

// Every generated shape with its default parameters, written by `hfblocks generate`.
std::vector<Job> shape_jobs(const Settings& s) {
  const fs::path folder = s.work_dir / "shapes";
  fs::create_directories(folder);
  std::vector<Job> jobs;
  for (const hfb::shapes::ShapeInfo& shape : hfb::shapes::list_shapes()) {
    if (!selected(s, "shape " + shape.name)) continue;
    const fs::path file = folder / (shape.name + ".obj");
    const ChildResult made =
        run_child({s.hfblocks.string(), "generate", shape.name, "-o", file.string()},
                  folder / (shape.name + ".log"), s.time_limit_seconds);
    if (made.exit_code != 0) {
      std::cerr << "decompose_bench: 'hfblocks generate " << shape.name << "' failed ("
                << exit_class(made) << "); skipped\n";
      continue;
    }
    jobs.push_back({"shape " + shape.name, file, std::nullopt, std::nullopt, {}});
  }
  return jobs;
}

// A shape with parameters drawn for a turned case.
struct TurnedShape {
  std::string name;
  std::map<std::string, std::string> parameters;
};

// Parameter values drawn uniformly, as text for `generate -p`.
struct ParameterDraw {
  hfb::SplitMix64& rng;

  [[nodiscard]] std::string integer(int lo, int hi) const {
    return std::to_string(lo + static_cast<int>(rng.below(hi - lo + 1)));
  }
  [[nodiscard]] std::string real(double lo, double hi) const {
    std::ostringstream text;
    text.precision(3);
    text << lo + (hi - lo) * rng.uniform();
    return text.str();
  }
};

TurnedShape draw_shape(hfb::SplitMix64& rng) {
  const ParameterDraw draw{rng};
  switch (rng.below(9)) {
    case 0:
      return {"sphere", {{"subdivisions", draw.integer(2, 4)}}};
    case 1:
      return {"noisy-sphere",
              {{"subdivisions", draw.integer(2, 4)},
               {"seed", draw.integer(0, 99999)},
               {"amplitude", draw.real(0.0, 0.25)}}};
    case 2:
      return {"torus",
              {{"minor_radius", draw.real(0.2, 0.7)},
               {"major_segments", draw.integer(12, 72)},
               {"minor_segments", draw.integer(6, 24)}}};
    case 3:
      return {"blob", {{"seed", draw.integer(0, 99999)}, {"resolution", draw.integer(12, 40)}}};
    case 4:
      return {"mushroom",
              {{"dome_height", draw.real(0.0, 0.4)}, {"resolution", draw.integer(6, 24)}}};
    case 5:
      return {"stairs", {{"steps", draw.integer(1, 7)}, {"resolution", draw.integer(6, 24)}}};
    case 6:
      return {"l-shape", {{"thickness", draw.real(0.2, 0.8)}, {"resolution", draw.integer(6, 24)}}};
    case 7:
      return {"holed-slab", {{"holes", draw.integer(1, 5)}, {"resolution", draw.integer(16, 44)}}};
    default:
      return {"spiky-cube", {{"spikes", draw.integer(1, 3)}, {"resolution", draw.integer(6, 16)}}};
  }
}

// A shape with cavities and parameters drawn for a turned case (--turned-cavities).
TurnedShape draw_shape_with_cavities(hfb::SplitMix64& rng) {
  const ParameterDraw draw{rng};
  if (rng.below(2) == 0) {
    return {"hollow-box", {{"wall", draw.real(0.15, 0.85)}, {"resolution", draw.integer(2, 12)}}};
  }
  return {"hollow-sphere",
          {{"cavity_radius", draw.real(0.2, 0.85)}, {"subdivisions", draw.integer(1, 3)}}};
}

// Three numbers from `rng`, each an angle (degrees, a multiple of 90 when `square`) or a
// rotation angle in [0, 360), as text for parse_rotation.
std::string draw_angles(hfb::SplitMix64& rng, bool square) {
  std::ostringstream angles;
  for (int axis = 0; axis < 3; ++axis) {
    const auto angle =
        square ? 90 * static_cast<int>(rng.below(4)) : static_cast<int>(rng.below(360));
    angles << (axis ? "," : "") << angle;
  }
  return angles.str();
}

// 2 to 4 drawn shapes, each scaled by 0.5 to 1.2, turned (by multiples of 90 degrees in 2 of
// 5 cases, else at random), moved by up to 0.8 along each axis and written as separate closed
// parts of one mesh: they overlap or touch, as the shells of a model built from parts do.
hfb::Mesh draw_union(hfb::SplitMix64& rng, std::string& note) {
  const int parts = 2 + static_cast<int>(rng.below(3));
  const bool square = rng.uniform() < 0.4;
  hfb::Mesh all;
  for (int i = 0; i < parts; ++i) {
    const TurnedShape shape = draw_shape(rng);
    const double scale = 0.5 + 0.7 * rng.uniform();
    hfb::Vec3 shift;
    for (int axis = 0; axis < 3; ++axis) shift[axis] = -0.8 + 1.6 * rng.uniform();
    const std::string angles = draw_angles(rng, square);
    hfb::Mesh part = hfb::apply_rotation(hfb::shapes::generate_shape(shape.name, shape.parameters),
                                         hfb::parse_rotation(angles));
    const auto offset = static_cast<int>(all.vertices.size());
    for (const hfb::Vec3& v : part.vertices) all.vertices.push_back(scale * v + shift);
    for (hfb::Triangle t : part.faces)
      all.faces.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    note += (i ? " + " : "") + shape.name + " turned " + angles;
  }
  return all;
}

// `s.turned` cases that no model on the project's machine resembles by construction: a
// generated shape with random parameters, turned by a random rotation in floating point (as a
// model exported in another frame is), each from its own seed (the case number).
std::vector<Job> turned_jobs(const Settings& s) {
  const fs::path folder = s.work_dir / "turned";
  fs::create_directories(folder);
  std::vector<Job> jobs;
  for (int k = s.first_turned; k < s.first_turned + s.turned; ++k) {
    hfb::SplitMix64 rng(static_cast<std::uint64_t>(k));
    if (s.turned_unions) {
      const std::string name = "union " + std::to_string(k);
      if (!selected(s, name)) continue;
      Job job{
          name, folder / ("union-" + std::to_string(k) + ".obj"), std::nullopt, std::nullopt, {}};
      hfb::write_mesh(draw_union(rng, job.note), job.input);
      jobs.push_back(std::move(job));
      continue;
    }
    const TurnedShape shape = s.turned_cavities ? draw_shape_with_cavities(rng) : draw_shape(rng);
    const std::string name = "turned " + std::to_string(k) + " " + shape.name;
    if (!selected(s, name)) continue;
    const std::string angles = draw_angles(rng, false);
    const fs::path file = folder / (std::to_string(k) + "-" + shape.name + ".obj");
    hfb::write_mesh(hfb::apply_rotation(hfb::shapes::generate_shape(shape.name, shape.parameters),
                                        hfb::parse_rotation(angles)),
                    file);
    Job job{name, file, std::nullopt, std::nullopt, {}};
    for (const auto& [key, value] : shape.parameters)
      job.note.append(key).append("=").append(value).append(" ");
    job.note += "turned " + angles;
    jobs.push_back(std::move(job));
  }
  return jobs;
}

std::optional<std::size_t> face_count(const fs::path& input) {
  try {
    return hfb::load_solid(input).mesh.faces.size();
  } catch (const hfb::Error& error) {
    std::cerr << "decompose_bench: " << error.what() << '\n';
    return std::nullopt;
  }
}

RunResult run_job(const Settings& s, const Job& job) {
  std::string folder_name = job.name;
  std::replace(folder_name.begin(), folder_name.end(), ' ', '-');
  const fs::path outdir = s.work_dir / "out" / folder_name;
  fs::remove_all(outdir);
  fs::create_directories(outdir.parent_path());
  std::vector<std::string> args = {s.hfblocks.string(),
                                   "decompose",
                                   job.input.string(),
                                   "-o",
                                   outdir.string(),
                                   "--orientation",
                                   s.orientation,
                                   "--orientations",
                                   std::to_string(s.orientations)};
  if (job.max_height) args.insert(args.end(), {"--max-height", argument(*job.max_height)});
  if (s.overhang_degrees > 0.0) {
    args.insert(args.end(), {"--overhang", argument(s.overhang_degrees)});
  }
  if (s.simplify > 0.0) args.insert(args.end(), {"--simplify", argument(s.simplify)});
  RunResult result;
  result.job = job;
  result.faces = face_count(job.input);
  std::cerr << "decompose_bench: " << job.name << " ... " << std::flush;
  result.child = run_child(args, s.work_dir / "out" / (folder_name + ".log"), s.time_limit_seconds);
  std::cerr << exit_class(result.child) << " after " << result.child.wall_seconds << " s\n";
  const fs::path manifest = outdir / "decomposition.json";
  if (!result.child.timed_out && fs::exists(manifest)) {
    std::ifstream file(manifest);
    result.decomposition = json::parse(file);
  }
  return result;
}

// --- Formatting ---------------------------------------------------------------------------

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::string general(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::optional<double> figure(const RunResult& r, const std::string& name) {
  if (!r.decomposition) return std::nullopt;
  const json& figures = (*r.decomposition)["figures"];
  if (!figures.contains(name)) return std::nullopt;
  return figures[name].get<double>();
}

std::optional<double> stage_seconds(const RunResult& r, const std::string& stage) {
  if (!r.decomposition) return std::nullopt;
  const json& timings = (*r.decomposition)["timings_seconds"];
  if (!timings.contains(stage)) return std::nullopt;
  return timings[stage].get<double>();
}

// The largest distance of the blocks' surface from the input, fraction of the diagonal: absent
// when the blocks are exact (no smoothed, blunted or simplified surface) or not written.
std::optional<double> deviation(const RunResult& r) {
  if (!r.decomposition || !r.decomposition->contains("faithfulness")) return std::nullopt;
  return (*r.decomposition)["faithfulness"]["deviation"]["max_relative"].get<double>();
}

std::string verdict(const RunResult& r) {
  if (!r.decomposition || !r.decomposition->contains("validation")) return "-";
  return (*r.decomposition)["validation"]["valid"].get<bool>() ? "valid" : "INVALID";
}

std::string or_dash(const std::optional<double>& value, int digits = -1) {
  if (!value) return "-";
  return digits < 0 ? general(*value) : fixed(*value, digits);
}

std::string tried_orientations(const RunResult& r) {
  if (!r.decomposition || !r.decomposition->contains("orientation_candidates")) return "-";
  std::string text;
  for (const json& c : (*r.decomposition)["orientation_candidates"]) {
    if (!text.empty()) text += " ";
    text += !c["completed"].get<bool>()
                ? "error"
                : std::to_string(c["blocks"].get<int>()) + (c["valid"].get<bool>() ? "" : "!");
    if (c["chosen"].get<bool>()) text += "*";
  }
  return text;
}

std::optional<double> paper_seconds(const RunResult& r, const std::string& stage) {
  if (!r.job.paper) return std::nullopt;
  if (stage == "grow") return r.job.paper->growth;
  if (stage == "cover") return r.job.paper->cover;
  if (stage == "resolve") return r.job.paper->resolve;
  if (stage == "blocks") return r.job.paper->csg;
  return std::nullopt;
}

std::string today() {
  const std::time_t now = std::time(nullptr);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", std::localtime(&now));
  return text;
}

std::string source_commit(const Settings& s) {
  const std::string command = "git -C '" + s.source_dir.string() + "' rev-parse --short HEAD";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return "unknown";
  char text[64] = {};
  const bool read = std::fgets(text, sizeof text, pipe) != nullptr;
  pclose(pipe);
  std::string commit = read ? text : "unknown";
  while (!commit.empty() && std::isspace(static_cast<unsigned char>(commit.back())))
    commit.pop_back();
  return commit;
}

void write_markdown(const Settings& s, const std::vector<RunResult>& runs, const fs::path& path,
                    const std::string& models_note) {
  std::ofstream md(path);
  md << "# decompose benchmark: " << s.label << ", " << today() << "\n\n"
     << "Commit " << source_commit(s) << "; `hfblocks decompose --orientation " << s.orientation
     << " --orientations " << s.orientations
     << (s.overhang_degrees > 0.0 ? " --overhang " + general(s.overhang_degrees) : "")
     << (s.simplify > 0.0 ? " --simplify " + general(s.simplify) : "") << "` per run"
     << (s.raw_models ? ", the raw models (paper.csv's file, not its smooth_file)" : "")
     << (s.height_limits ? "" : ", no height limits") << ", time limit "
     << general(s.time_limit_seconds) << " s. " << models_note
     << " Machine: README.md. Columns: docs/bench.md. Paper figures (in parentheses) are "
        "from its Table 1, on a 4-core i7-4790K.\n\n";

  md << "## Quality\n\n"
     << "| run | input | faces | max height | blocks | paper blocks | smallest block | total "
        "block volume | deviation | orientations tried (blocks) | verdict |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RunResult& r : runs) {
    const std::optional<double> blocks = figure(r, "blocks");
    md << "| " << r.job.name << " | " << r.job.input.filename().string() << " | "
       << (r.faces ? std::to_string(*r.faces) : "-") << " | "
       << (r.job.max_height ? general(*r.job.max_height) : "none") << " | "
       << (blocks ? std::to_string(static_cast<int>(*blocks)) : "-") << " | "
       << (r.job.paper ? std::to_string(r.job.paper->blocks) : "-") << " | "
       << or_dash(figure(r, "smallest_block_relative")) << " | "
       << or_dash(figure(r, "total_block_relative"), 4) << " | "
       << (r.decomposition && !deviation(r) ? "exact" : or_dash(deviation(r))) << " | "
       << tried_orientations(r) << " | " << verdict(r) << " |\n";
  }

  md << "\n## Speed\n\nSeconds; ours (paper).\n\n| run |";
  for (const std::string& stage : stages) md << ' ' << stage << " |";
  md << " stages total | wall | peak memory (MB) |\n|---|";
  for (std::size_t i = 0; i < stages.size() + 3; ++i) md << "---|";
  md << '\n';
  for (const RunResult& r : runs) {
    md << "| " << r.job.name << " |";
    for (const std::string& stage : stages) {
      const std::optional<double> paper = paper_seconds(r, stage);
      md << ' ' << or_dash(stage_seconds(r, stage), 2)
         << (paper ? " (" + general(*paper) + ")" : "") << " |";
    }
    md << ' ' << or_dash(stage_seconds(r, "total"), 2) << " | " << fixed(r.child.wall_seconds, 2)
       << " | " << fixed(r.child.peak_megabytes, 0) << " |\n";
  }

  md << "\n## Robustness\n\n| run | exit code | class | wall (s) |\n|---|---|---|---|\n";
  std::map<std::string, int> classes;
  for (const RunResult& r : runs) {
    ++classes[exit_class(r.child)];
    md << "| " << r.job.name << " | "
       << (r.child.exit_code >= 0 ? std::to_string(r.child.exit_code) : "-") << " | "
       << exit_class(r.child) << " | " << fixed(r.child.wall_seconds, 2) << " |\n";
  }
  md << "\nRuns: " << runs.size();
  for (const auto& [name, count] : classes) md << "; " << name << ": " << count;
  md << ".\n";

  bool notes = false;
  for (const RunResult& r : runs) {
    if (r.job.note.empty()) continue;
    if (!notes) {
      md << "\n## Inputs made for this run\n\n| run | parameters, rotation (degrees) "
            "|\n|---|---|\n";
    }
    notes = true;
    md << "| " << r.job.name << " | " << r.job.note << " |\n";
  }
}

void write_csv(const Settings& s, const std::vector<RunResult>& runs, const fs::path& path) {
  std::ofstream csv(path);
  csv << "run,input,faces,max_height_diag_fraction,orientation,orientations,overhang_degrees,"
         "exit_code,exit_class,"
         "verdict,blocks,paper_blocks,smallest_block_relative,total_block_relative,"
         "orientations_tried";
  for (const std::string& stage : stages) csv << ",s_" << stage;
  csv << ",s_stages_total,paper_s_growth,paper_s_cover,paper_s_resolve,paper_s_csg,wall_seconds,"
         "peak_memory_mb,deviation_max_relative\n";
  const auto cell = [](const std::optional<double>& v) {
    if (!v) return std::string();
    std::ostringstream text;
    text.precision(6);
    text << *v;
    return text.str();
  };
  for (const RunResult& r : runs) {
    csv << r.job.name << ',' << r.job.input.filename().string() << ','
        << (r.faces ? std::to_string(*r.faces) : "") << ',' << cell(r.job.max_height) << ','
        << s.orientation << ',' << s.orientations << ',' << s.overhang_degrees << ','
        << (r.child.exit_code >= 0 ? std::to_string(r.child.exit_code) : "") << ','
        << exit_class(r.child) << ',' << verdict(r) << ',' << cell(figure(r, "blocks")) << ','
        << (r.job.paper ? std::to_string(r.job.paper->blocks) : "") << ','
        << cell(figure(r, "smallest_block_relative")) << ','
        << cell(figure(r, "total_block_relative")) << ',' << tried_orientations(r);
    for (const std::string& stage : stages) csv << ',' << cell(stage_seconds(r, stage));
    csv << ',' << cell(stage_seconds(r, "total"));
    for (const char* stage : {"grow", "cover", "resolve", "blocks"})
      csv << ',' << cell(paper_seconds(r, stage));
    csv << ',' << cell(r.child.wall_seconds) << ',' << cell(r.child.peak_megabytes) << ','
        << cell(deviation(r)) << '\n';
  }
}

// Seconds a fixed single-thread workload takes (sorting 2^22 pseudo-random doubles, 4 times):
// the machine's cores are shared with other jobs and its speed varies by a factor of 2 to 3
// over hours, so each result records how fast the machine was, before and after its runs.
double reference_seconds() {
  hfb::SplitMix64 rng(1);
  std::vector<double> values(std::size_t{1} << 22);
  const auto start = std::chrono::steady_clock::now();
  for (int round = 0; round < 4; ++round) {
    for (double& v : values) v = rng.uniform();
    std::sort(values.begin(), values.end());
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Runs every selected job and writes the result files.
void run_benchmark(const Settings& s) {
  const fs::path models = s.source_dir.parent_path() / "shared" / "models";
  std::vector<Job> jobs;
  std::string models_note;
  if (fs::exists(models / "paper.csv")) {
    jobs = paper_jobs(models, s.raw_models);
    models_note =
        "Models: " + fs::weakly_canonical(models).string() + " with paper.csv's settings.";
  } else {
    std::cerr << "decompose_bench: " << models.string()
              << "/paper.csv not found: the shared models are skipped\n";
    models_note = "The shared models were not found and are skipped.";
  }
  if (!s.height_limits) jobs = without_height_limits(jobs);
  for (Job& job : shape_jobs(s)) jobs.push_back(std::move(job));
  for (Job& job : turned_jobs(s)) jobs.push_back(std::move(job));

  const double reference_before = reference_seconds();
  std::vector<RunResult> runs;
  for (const Job& job : jobs) {
    if (selected(s, job.name)) runs.push_back(run_job(s, job));
  }
  const std::string speed_note =
      "Machine speed: a reference workload (bench/decompose_bench.cpp, "
      "reference_seconds) took " +
      general(reference_before) + " s before the runs and " + general(reference_seconds()) +
      " s after them.";
  const fs::path results = s.source_dir / "bench" / "results";
  fs::create_directories(results);
  const std::string stem = today() + "-" + s.label;
  write_markdown(s, runs, results / (stem + ".md"), models_note + " " + speed_note);
  write_csv(s, runs, results / (stem + ".csv"));
  std::cout << "wrote " << (results / (stem + ".md")).string() << " and .csv\n";
}

// Parses the command line and runs the benchmark; returns the exit code.
int run_command_line(int argc, char** argv) {
  Settings s;
  CLI::App app{
      "Runs hfblocks decompose on the shared models and the generated shapes and "
      "writes bench/results/<date>-<label>.md and .csv (docs/bench.md)."};
  app.add_option("--label", s.label, "Name of this run in the result file names")
      ->default_str("run");
  app.add_option("--time-limit", s.time_limit_seconds, "Seconds per run before it is killed, > 0")
      ->check(CLI::PositiveNumber)
      ->default_str("120");
  app.add_option("--models", s.filters,
                 "Run only names containing one of these (e.g. moai,shape), comma-separated")
      ->delimiter(',');
  app.add_option("--orientation", s.orientation, "decompose --orientation: auto or none")
      ->check(CLI::IsMember({"auto", "none"}))
      ->default_str("auto");
  app.add_option("--orientations", s.orientations, "decompose --orientations K, 1..13")
      ->check(CLI::Range(1, 13))
      ->default_str("1");
  app.add_option("--turned", s.turned,
                 "Also N generated shapes with random parameters, turned at random, 0..1000")
      ->check(CLI::Range(0, 1000))
      ->default_str("0");
  app.add_option("--first-turned", s.first_turned,
                 "Number (and seed) of the first turned shape: cases K..K+N-1, 1..100000")
      ->check(CLI::Range(1, 100000))
      ->default_str("1");
  app.add_flag("--turned-cavities", s.turned_cavities,
               "The turned shapes are shapes with cavities (hollow box, hollow sphere), drawn "
               "the same way");
  app.add_flag("--turned-unions", s.turned_unions,
               "The turned cases are 2 to 4 drawn shapes, scaled, turned and moved into each "
               "other as separate parts of one mesh (decomposed as their union)")
      ->excludes("--turned-cavities");
  app.add_option("--overhang", s.overhang_degrees,
                 "decompose --overhang DEG: the overhang allowed (validated with it), [0, 89]; "
                 "shows what the paper's tolerance buys")
      ->check(CLI::Range(0.0, 89.0))
      ->default_str("0");
  app.add_option("--simplify", s.simplify,
                 "decompose --simplify DEV: the input as it is and smoothed, the fewest blocks "
                 "within DEV of the diagonal, (0, 1]; stage times are those of the result kept")
      ->check(CLI::PositiveNumber & CLI::Range(0.0, 1.0));
  app.add_flag("--raw-models", s.raw_models,
               "Decompose paper.csv's file even where the paper decomposed its smooth_file");
  app.add_flag(
      "--no-height-limits", [&s](std::int64_t) { s.height_limits = false; },
      "Run every model without paper.csv's height limit (the runs that then repeat "
      "one before are left out)");
  app.add_option("--hfblocks", s.hfblocks, "The hfblocks binary")->default_str(HFB_CLI_PATH);
  CLI11_PARSE(app, argc, argv);
  s.work_dir /= s.label;  // runs with different labels may go on at the same time
  run_benchmark(s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run_command_line(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "decompose_bench: error: " << e.what() << '\n';
    return 1;
  }
}
