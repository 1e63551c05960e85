// hfblocks decompose --smooth / --smooth-mesh end to end (paper 4.5).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hfb/mesh/io.hpp"
#include "hfb/shapes/shapes.hpp"

#include "support/meshes.hpp"
#include "support/support.hpp"

namespace fs = std::filesystem;

namespace hfb {
namespace {

using test::run_cli;

struct Inputs {
  fs::path noisy;
  fs::path smoothed;  // the same connectivity
  fs::path other;     // a different mesh
};

Inputs write_inputs(const std::string& name) {
  const fs::path dir = test::scratch_dir(name);
  Inputs in{dir / "noisy.obj", dir / "smoothed.obj", dir / "other.obj"};
  const Mesh noisy = shapes::noisy_sphere({1.0, 3, 0.2, 1});
  write_mesh(noisy, in.noisy);
  write_mesh(shapes::sphere({1.0, 3}), in.smoothed);  // the sphere the noise was added to
  write_mesh(shapes::sphere({1.0, 2}), in.other);
  return in;
}

TEST(CliSmooth, TaubinSmoothingReportsTheDeviationAndValidates) {
  const Inputs in = write_inputs("cli_smooth_taubin");
  const fs::path out = in.noisy.parent_path() / "out";
  const auto run =
      run_cli({"decompose", in.noisy.string(), "-o", out.string(), "--orientation", "none",
               "--smooth", "20", "--smooth-lambda", "0.5", "--smooth-mu", "-0.53"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.err.find("deviation from the input: mean"), std::string::npos) << run.err;
  const auto json = nlohmann::json::parse(test::read_file(out / "decomposition.json"));
  const auto& f = json.at("faithfulness");
  EXPECT_EQ(f.at("smoothed_mesh"), "taubin");
  EXPECT_TRUE(f.at("restored").get<bool>());
  EXPECT_GT(f.at("deviation").at("mean_relative").get<double>(), 0.0);
  EXPECT_LT(f.at("deviation").at("mean_relative").get<double>(),
            f.at("smoothed_deviation").at("mean_relative").get<double>());
  EXPECT_GE(f.at("not_fully_restored_fraction").get<double>(), 0.0);
  EXPECT_EQ(json.at("options").at("smooth").at("iterations"), 20);
  // The blocks are a valid decomposition of the restored surface written next to them.
  const auto check = run_cli({"validate", (out / "restored.obj").string(), out.string()});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

TEST(CliSmooth, AGivenSmoothedMeshIsUsed) {
  const Inputs in = write_inputs("cli_smooth_given");
  const fs::path out = in.noisy.parent_path() / "out";
  const auto run = run_cli({"decompose", in.noisy.string(), "-o", out.string(), "--orientation",
                            "none", "--smooth-mesh", in.smoothed.string()});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto json = nlohmann::json::parse(test::read_file(out / "decomposition.json"));
  EXPECT_EQ(json.at("faithfulness").at("smoothed_mesh"), "given");
}

TEST(CliSmooth, ASmoothedMeshWithOtherConnectivityExitsThreeWithCounts) {
  const Inputs in = write_inputs("cli_smooth_mismatch");
  const auto run =
      run_cli({"decompose", in.noisy.string(), "-o", (in.noisy.parent_path() / "out").string(),
               "--smooth-mesh", in.other.string()});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("162 vertices and 320 faces"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("642 vertices and 1280 faces"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(in.noisy.parent_path() / "out"));
}

TEST(CliSmooth, OptionsThatMakeNoSenseTogetherExitTwo) {
  const Inputs in = write_inputs("cli_smooth_usage");
  const std::string out = (in.noisy.parent_path() / "out").string();
  EXPECT_EQ(
      run_cli({"decompose", in.noisy.string(), "-o", out, "--smooth-lambda", "0.4"}).exit_code, 2);
  EXPECT_EQ(run_cli({"decompose", in.noisy.string(), "-o", out, "--smooth", "5", "--smooth-mesh",
                     in.smoothed.string()})
                .exit_code,
            2);
  EXPECT_EQ(
      run_cli({"decompose", in.noisy.string(), "-o", out, "--smooth", "5", "--smooth-mu", "-0.3"})
          .exit_code,
      2);
  EXPECT_EQ(run_cli({"decompose", in.noisy.string(), "-o", out, "--smooth", "0"}).exit_code, 2);
  for (const char* other : {"--smooth", "--smooth-mesh"}) {
    const std::string value = other == std::string("--smooth") ? "5" : in.smoothed.string();
    EXPECT_EQ(
        run_cli({"decompose", in.noisy.string(), "-o", out, "--simplify", "0.01", other, value})
            .exit_code,
        2)
        << other;
  }
  EXPECT_EQ(run_cli({"decompose", in.noisy.string(), "-o", out, "--simplify", "0.01",
                     "--stop-after", "boxes"})
                .exit_code,
            2);
  for (const char* deviation : {"0", "1.5", "-0.1"}) {
    EXPECT_EQ(
        run_cli({"decompose", in.noisy.string(), "-o", out, "--simplify", deviation}).exit_code, 2)
        << deviation;
  }
  EXPECT_FALSE(fs::exists(out));
}

// --simplify: the noisy sphere as it is and smoothed at three scales; the fewest blocks within
// the deviation are written, with a warning saying what they cost, every trial in the json.
TEST(CliSmooth, SimplifyKeepsFewerBlocksOfASmoothedSurfaceAndSaysSo) {
  const Inputs in = write_inputs("cli_smooth_simplify");
  const fs::path out = in.noisy.parent_path() / "out";
  const auto run = run_cli({"decompose", in.noisy.string(), "-o", out.string(), "--simplify",
                            "0.02", "--candidate-sets", "2"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.err.find("warning: --simplify: the blocks are those of the surface smoothed at "
                         "scale"),
            std::string::npos)
      << run.err;
  const auto json = nlohmann::json::parse(test::read_file(out / "decomposition.json"));
  const auto& trials = json.at("simplify_trials");
  ASSERT_EQ(trials.size(), 4U);
  EXPECT_EQ(trials[0].at("iterations"), 0);
  int chosen = -1;
  for (int i = 0; i < 4; ++i) {
    if (trials[i].at("chosen").get<bool>()) chosen = i;
  }
  ASSERT_GT(chosen, 0);
  EXPECT_LT(trials[chosen].at("blocks").get<int>(), trials[0].at("blocks").get<int>());
  EXPECT_EQ(trials[chosen].at("blocks").get<std::size_t>(), json.at("blocks").size());
  EXPECT_LE(trials[chosen].at("deviation").get<double>(), 0.02);
  EXPECT_EQ(json.at("options").at("simplify").at("max_deviation"), 0.02);
  EXPECT_EQ(json.at("faithfulness").at("smoothed_mesh"), "taubin");
  const auto check = run_cli({"validate", (out / "restored.obj").string(), out.string()});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

// A blob with one sharp fold (bench case "turned 78"): blunted by default, with a warning that
// says what moved and how far the blocks' surface is from the input; --no-blunt refuses it.
TEST(CliSmooth, ASharpFoldIsBluntedWithAWarningOrRefusedWithNoBlunt) {
  const fs::path dir = test::scratch_dir("cli_smooth_blunt");
  const fs::path input = dir / "folded.obj";
  write_mesh(test::folded_blob(), input);
  const fs::path out = dir / "out";
  const auto run =
      run_cli({"decompose", input.string(), "-o", out.string(), "--candidate-sets", "2"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.err.find("warning: 1 triangle(s) lay on sharp folds"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("--no-blunt refuses"), std::string::npos) << run.err;
  const auto json = nlohmann::json::parse(test::read_file(out / "decomposition.json"));
  const auto& f = json.at("faithfulness");
  EXPECT_EQ(f.at("smoothed_mesh"), "blunted");
  EXPECT_GE(f.at("blunting").at("rounds").get<int>(), 1);
  EXPECT_EQ(f.at("blunting").at("folded_faces"), 1);
  EXPECT_GT(f.at("blunting").at("moved_vertices").get<int>(), 0);
  EXPECT_EQ(json.at("options").at("blunt").at("rounds"), 6);
  const auto check = run_cli({"validate", (out / "restored.obj").string(), out.string()});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  // Against the input itself the blunted fold is not covered; the note says what to do.
  const auto against_input = run_cli({"validate", input.string(), out.string()});
  EXPECT_EQ(against_input.exit_code, 4) << against_input.out << against_input.err;
  EXPECT_NE(against_input.err.find("note: these blocks were cut from a copy of the input (blunted"),
            std::string::npos)
      << against_input.err;
  EXPECT_NE(against_input.err.find("restored.obj; validate them against that file"),
            std::string::npos)
      << against_input.err;

  const auto refused = run_cli({"decompose", input.string(), "-o", (dir / "refused").string(),
                                "--candidate-sets", "2", "--no-blunt"});
  EXPECT_EQ(refused.exit_code, 3) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("cannot be covered by any valid box"), std::string::npos)
      << refused.err;
}

// The rotation `json` records, as the 9 comma-separated numbers --rotation takes.
std::string rotation_argument(const nlohmann::json& json) {
  std::string text;
  for (const auto& row : json.at("rotation")) {
    for (const auto& value : row) {
      char number[32];
      std::snprintf(number, sizeof number, "%.17g", value.get<double>());
      text += (text.empty() ? "" : ",") + std::string(number);
    }
  }
  return text;
}

// --max-deviation reaches the options; blocks kept beyond it (none closer found, in the frame
// of the default run) are said to be so; it makes no sense with --no-blunt, nor at 0.
TEST(CliSmooth, MaxDeviationIsPassedOnAndBlocksBeyondItAreReported) {
  const fs::path dir = test::scratch_dir("cli_smooth_max_deviation");
  const fs::path input = dir / "folded.obj";
  write_mesh(test::folded_blob(), input);
  const fs::path first = dir / "first";
  ASSERT_EQ(run_cli({"decompose", input.string(), "-o", first.string(), "--candidate-sets", "2"})
                .exit_code,
            0);
  const auto first_json = nlohmann::json::parse(test::read_file(first / "decomposition.json"));
  EXPECT_EQ(first_json.at("options").at("blunt").at("refined_max_deviation"), 0.02);

  const fs::path out = dir / "out";
  const auto run =
      run_cli({"decompose", input.string(), "-o", out.string(), "--candidate-sets", "2",
               "--rotation", rotation_argument(first_json), "--max-deviation", "1e-9"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.err.find("that is over --max-deviation 1e-09: neither smoothing"),
            std::string::npos)
      << run.err;
  const auto json = nlohmann::json::parse(test::read_file(out / "decomposition.json"));
  EXPECT_EQ(json.at("options").at("blunt").at("refined_max_deviation"), 1e-9);
  EXPECT_LE(json.at("faithfulness").at("deviation").at("max_relative").get<double>(),
            first_json.at("faithfulness").at("deviation").at("max_relative").get<double>());

  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--max-deviation", "0"},
        std::vector<std::string>{"--max-deviation", "0.05", "--no-blunt"}}) {
    std::vector<std::string> args = {"decompose", input.string(), "-o", (dir / "x").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(run_cli(args).exit_code, 2) << extra.front() << " " << extra[1];
  }
}

}  // namespace
}  // namespace hfb
