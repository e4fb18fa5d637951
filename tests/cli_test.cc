// The `bunnysim` command line end to end: exit codes, messages, run folders, determinism,
// Ctrl-C, bad input, a client on `--dxl-pty`, and the videos of a run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <thread>

#include "cli_runner.h"
#include "sim/record/sha256.h"

namespace bunnysim::testing {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const std::string& path) {
  return nlohmann::json::parse(read_file(path));
}

std::vector<std::string> files_matching(const std::string& dir, const std::string& prefix,
                                        const std::string& extension) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && entry.path().extension() == extension) {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

const char* const kCsvFiles[] = {"base.csv", "links.csv", "joint_positions.csv",
                                 "joint_velocities.csv", "joint_torques.csv"};

TEST(CliTest, VersionAndHelp) {
  const CommandResult version = run_bunnysim({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("bunnysim 0.1.0"), std::string::npos) << version.out;
  for (const char* sub : {"run", "check"}) {
    const CommandResult help = run_bunnysim({sub, "--help"});
    EXPECT_EQ(help.exit_code, 0) << sub;
    EXPECT_NE(help.out.find("Usage"), std::string::npos) << sub << ": " << help.out;
  }
  EXPECT_NE(run_bunnysim({"run", "--help"}).out.find("--duration"), std::string::npos);
}

TEST(CliTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run_bunnysim({}).exit_code, 2);
  EXPECT_EQ(run_bunnysim({"run"}).exit_code, 2);
  EXPECT_EQ(run_bunnysim({"run", "scenes/stand.yaml", "--duration", "-1"}).exit_code, 2);
  EXPECT_EQ(run_bunnysim({"fly"}).exit_code, 2);
}

TEST(CliTest, CheckAcceptsTheShippedModelAndScenes) {
  for (const std::string file : {"models/bunny.urdf", "scenes/stand.yaml", "scenes/football.yaml",
                                 "scenes/football_2024.yaml"}) {
    const CommandResult result = run_bunnysim({"check", file});
    EXPECT_EQ(result.exit_code, 0) << file << ": " << result.err;
    EXPECT_NE(result.out.find("OK"), std::string::npos) << result.out;
  }
}

// Every malformed URDF and scene: a message naming the file, a non-zero exit, no crash, and no
// run folder left behind.
TEST(CliTest, BadInputIsRejectedWithTheFileNamedAndNothingWritten) {
  std::vector<std::string> bad = files_matching("tests/data/urdf", "bad_", ".urdf");
  const std::vector<std::string> bad_scenes = files_matching("tests/data/scenes", "bad_", ".yaml");
  ASSERT_GE(bad.size(), 10U);
  ASSERT_GE(bad_scenes.size(), 10U);
  bad.insert(bad.end(), bad_scenes.begin(), bad_scenes.end());
  bad.push_back("tests/data/scenes/model_errors/unknown_joint.yaml");
  bad.push_back("tests/data/scenes/model_errors/bad_model.yaml");
  bad.push_back("tests/data/scenes/model_errors/joint_out_of_limits.yaml");
  bad.push_back("no/such/file.yaml");
  bad.push_back("no/such/robot.urdf");
  ScratchDir scratch("bad_input");
  for (const std::string& file : bad) {
    const CommandResult check = run_bunnysim({"check", file});
    EXPECT_EQ(check.exit_code, 1) << file;
    const std::string name = fs::path(file).filename().string();
    EXPECT_NE(check.err.find(name), std::string::npos) << file << " -> " << check.err;
    EXPECT_EQ(check.err.find("internal error"), std::string::npos) << check.err;
    if (fs::path(file).extension() != ".yaml") continue;
    const std::string out = scratch.sub(name);
    const CommandResult run = run_bunnysim({"run", file, "--out", out, "--progress", "none"});
    EXPECT_EQ(run.exit_code, 1) << file;
    EXPECT_FALSE(fs::exists(out)) << file << " left a run folder";
  }
}

/// Runs bunnysim with `args` in the background; a run still going after `timeout_ms` (a hang) is
/// killed and fails the test.
CommandResult run_within(const std::vector<std::string>& args, int timeout_ms = 60'000) {
  BackgroundRun run(args);
  const std::optional<CommandResult> result = run.wait(timeout_ms);
  if (!result) {
    ADD_FAILURE() << "bunnysim " << args.at(0) << " " << args.at(1) << " still runs after "
                  << timeout_ms << " ms";
    return {};
  }
  return *result;
}

/// models/bunny.urdf with `from` replaced by `to` (once), written to `path` with its mesh paths
/// made absolute so that the copy loads from any folder.
void write_bunny_variant(const std::string& path, const std::string& from, const std::string& to) {
  std::string urdf = read_file("models/bunny.urdf");
  ASSERT_NE(urdf.find(from), std::string::npos) << from;
  urdf.replace(urdf.find(from), from.size(), to);
  const std::string relative = "filename=\"../meshes/";
  const std::string absolute = "filename=\"" + fs::absolute("meshes").string() + "/";
  for (auto at = urdf.find(relative); at != std::string::npos; at = urdf.find(relative, at)) {
    urdf.replace(at, relative.size(), absolute);
  }
  std::ofstream(path) << urdf;
}

// Inputs a fuzzing campaign found to crash (stack overflow, bad_alloc, uncaught exceptions, ODE
// aborting the process) or hang `check` and `run`: each now exits 1 with an error naming the
// file, and `check` and `run` of a scene report the same error.
TEST(CliTest, FuzzedScenesAndModelsFailCleanlyInCheckAndRun) {
  ScratchDir scratch("fuzzed");
  const std::string model = fs::absolute("models/bunny.urdf").string();
  struct Case {
    std::string name;  ///< file in the scratch folder
    std::string text;  ///< its content (a scene), or "" for a URDF written by write_bunny_variant
    std::string from, to;
    std::string phrase;  ///< part of the error
  };
  std::string bomb = "l0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    bomb += "l" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i)
      bomb += (i > 0 ? ", *a" : "*a") + std::to_string(level - 1);
    bomb += "]\n";
  }
  const std::string camera = "width=\"640\" height=\"480\"";
  const std::vector<Case> cases = {
      {"self_alias.yaml", "a: &a [*a]\nrobot: { model: " + model + " }\n", "", "",
       "self_alias.yaml:1:8: the alias '*a' is inside the value it refers to"},
      {"robot_alias.yaml", "robot: &r\n  model: " + model + "\n  pose: *r\n", "", "",
       "robot_alias.yaml:3:9: the alias '*r' is inside the value it refers to"},
      {"bomb.yaml", bomb + "robot: { model: " + model + " }\n", "", "",
       "bomb.yaml:5:45: the alias '*a3' brings the values copied by aliases to more than 100000"},
      {"str.yaml", "duration_s: !!str 5\nrobot: { model: " + model + " }\n", "", "",
       "str.yaml:1:13: duration_s: expected a number, got the string \"5\" (tagged !!str)"},
      {"loop.urdf", "", "</robot>",
       "<joint name=\"loop\" type=\"fixed\"><parent link=\"l_foot\"/><child link=\"l_hip\"/>"
       "</joint>\n</robot>",
       "joint 'loop': link 'l_hip' already has parent joint 'l_hip_roll'"},
      {"huge_camera.urdf", "", camera, "width=\"100000\" height=\"100000\"",
       "image size 100000x100000 is too large (expected width, height at most 2048)"},
      {"long_camera.urdf", "", camera, "width=\"2147483647\" height=\"2\"",
       "image size 2147483647x2 is too large"},
      {"slow_camera.urdf", "", "fps=\"30\"", "fps=\"1e-9\"",
       "fps 1e-09 is out of range for image size 640x480 (expected 0.01 to 30.0117"},
      {"fast_camera.urdf", "", "fps=\"30\"", "fps=\"60\"", "fps 60 is out of range"},
      {"far_origin.urdf", "", "<origin xyz=\"0.000000 0.000000 -0.050000\" rpy=\"0 0 0\"/>",
       "<origin xyz=\"1e300 0 0\" rpy=\"0 0 0\"/>",
       "joint 'l_hip_roll': origin xyz=\"1e+300 0 0\" is more than 1000 m"},
      {"tiny_box.urdf", "", "<box size=\"0.101000 0.061000 0.008000\"/>",
       "<box size=\"1e-300 1e-300 1e-300\"/>", "box size x 1e-300 m is out of range"},
      {"mesh_scale.urdf", "", "<mesh filename=\"../meshes/l_foot.obj\"/>",
       "<mesh filename=\"../meshes/l_foot.obj\" scale=\"1e300 1e300 1e300\"/>",
       "mesh scale 1e+300 1e+300 1e+300 is out of range"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::string file = scratch.sub(c.name);
    if (c.text.empty()) {
      write_bunny_variant(file, c.from, c.to);
      const CommandResult check = run_within({"check", file});
      EXPECT_EQ(check.exit_code, 1);
      EXPECT_NE(check.err.find(file + ":"), std::string::npos) << check.err;
      EXPECT_NE(check.err.find(c.phrase), std::string::npos) << check.err;
      // A scene on the model: `check` and `run` refuse it alike.
      file = scratch.sub(c.name + ".yaml");
      std::ofstream(file) << "robot: { model: " << c.name << " }\ncameras: { enabled: true }\n";
    } else {
      std::ofstream(file) << c.text;
    }
    const CommandResult check = run_within({"check", file});
    EXPECT_EQ(check.exit_code, 1);
    EXPECT_NE(check.err.find(c.phrase), std::string::npos) << check.err;
    const std::string out = scratch.sub("run");
    const CommandResult run = run_within({"run", file, "--out", out, "--progress", "none"});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_EQ(run.err, check.err);
    EXPECT_FALSE(fs::exists(out));
  }
}

// Gains of 1e300 overflowed within one ODE step: ODE aborted the process (exit 134).
TEST(CliTest, AbsurdPdGainsAreRefusedBeforeOdeSeesThem) {
  ScratchDir scratch("pd");
  const CommandResult run =
      run_within({"run", "scenes/stand.yaml", "--set", "robot.actuation=pd", "--set",
                  "robot.pd.kp_Nm_per_rad=1e300", "--set", "robot.pd.max_torque_Nm=1e300", "--out",
                  scratch.sub("run"), "--progress", "none"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("bunnysim: error: --set: robot.pd.kp_Nm_per_rad: 1e300 is out of range "
                         "[0, 1000] (from --set robot.pd.kp_Nm_per_rad=1e300)"),
            std::string::npos)
      << run.err;
}

// /dev/zero was read until bad_alloc; `check` of a FIFO blocked for ever.
TEST(CliTest, DevicesAndFifosAreNotSceneFiles) {
  ScratchDir scratch("fifo");
  const std::string fifo = scratch.sub("f.yaml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"check", fifo},
        {"run", fifo, "--out", scratch.sub("run"), "--progress", "none"},
        {"run", "/dev/zero", "--out", scratch.sub("run"), "--progress", "none"}}) {
    const CommandResult result = run_within(args, 20'000);
    EXPECT_EQ(result.exit_code, 1) << args[1];
    EXPECT_NE(result.err.find(args[1] + ": cannot read the scene file: not a regular file"),
              std::string::npos)
        << result.err;
  }
  EXPECT_FALSE(fs::exists(scratch.sub("run")));
}

// An empty scene run with --duration (the override duration_s=...) was blamed on --set.
TEST(CliTest, AMissingModelIsTheScenesFault) {
  ScratchDir scratch("blame");
  const std::string scene = scratch.sub("empty.yaml");
  std::ofstream(scene) << "# no robot\n";
  const CommandResult run = run_within(
      {"run", scene, "--duration", "1", "--out", scratch.sub("run"), "--progress", "none"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(scene + ":1:1: missing key 'robot.model'"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("--set"), std::string::npos) << run.err;
}

// --seed is read as --set seed=N is (docs/cli.md): CLI11's own conversion took "-1",
// "18446744073709551616" and "99999999999999999999999" for 2^64 - 1 and '' for no seed.
TEST(CliTest, SeedIsReadAsTheSeedOverrideIs) {
  ScratchDir scratch("seed");
  for (const std::string text :
       {"-1", "18446744073709551616", "99999999999999999999999", "", "abc"}) {
    for (const char* command : {"run", "snapshot"}) {
      const CommandResult result =
          run_within({command, "scenes/stand.yaml", "--seed", text, "--out", scratch.sub("bad")});
      EXPECT_EQ(result.exit_code, 2) << command << " --seed '" << text << "'";
      EXPECT_NE(result.err.find("bunnysim: error: --seed: "), std::string::npos) << result.err;
    }
  }
  EXPECT_NE(run_within({"run", "scenes/stand.yaml", "--seed", "-1"})
                .err.find("--seed: -1 is out of range [0, 18446744073709551615]"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(scratch.sub("bad")));
  const std::string out = scratch.sub("max");
  const CommandResult max =
      run_within({"run", "scenes/stand.yaml", "--duration", "0.01", "--seed",
                  "18446744073709551615", "--out", out, "--progress", "none"});
  ASSERT_EQ(max.exit_code, 0) << max.err;
  EXPECT_EQ(read_json(out + "/manifest.json")["seed"].get<std::uint64_t>(),
            18446744073709551615ULL);
}

TEST(CliTest, SceneErrorsFoundWithTheModelNameTheSceneLine) {
  const CommandResult result =
      run_bunnysim({"check", "tests/data/scenes/model_errors/unknown_joint.yaml"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("unknown_joint.yaml:"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("l_kneee"), std::string::npos) << result.err;
}

// With the servo models, summary.json lists every AX-12+ winding's temperature (ground truth):
// 20 servos (docs/model.md), bus IDs 1–20 once each, warmer than the 25 °C ambient after 3 s of
// walking (I²R heating with their holding current, docs/servos.md); no shutdown.
TEST(CliTest, SummaryListsTheServosTemperatures) {
  ScratchDir scratch("servos");
  const std::string out = scratch.sub("walk");
  const CommandResult run = run_bunnysim(
      {"run", "scenes/walk.yaml", "--duration", "3", "--out", out, "--progress", "none"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json servos = read_json(out + "/summary.json")["ax12_servos"];
  ASSERT_EQ(servos.size(), 20U);
  std::vector<int> ids;
  for (const nlohmann::json& servo : servos) {
    SCOPED_TRACE(servo["joint"].get<std::string>());
    ids.push_back(servo["id"].get<int>());
    EXPECT_GT(servo["final_temperature_c"].get<double>(), 25.0);
    EXPECT_EQ(servo["shutdowns"].get<int>(), 0);
    EXPECT_GE(servo["peak_temperature_c"].get<double>(), 25.0);
  }
  std::sort(ids.begin(), ids.end());
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(ids[static_cast<std::size_t>(i)], i + 1);
}

TEST(CliTest, RunFolderHoldsEverythingTheManifestLists) {
  ScratchDir scratch("folder");
  const std::string out = scratch.sub("stand");
  const CommandResult run =
      run_bunnysim({"run", "scenes/stand.yaml", "--duration", "0.5", "--out", out, "--set",
                    "record.joint_rate_hz=50", "--progress", "none"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find(out), std::string::npos) << "the run folder is printed: " << run.out;

  const nlohmann::json manifest = read_json(out + "/manifest.json");
  EXPECT_EQ(manifest["status"], "complete");
  EXPECT_EQ(manifest["seed"], 1);
  EXPECT_EQ(manifest["bunnysim_version"], "0.1.0");
  EXPECT_FALSE(manifest["git_describe"].get<std::string>().empty());
  EXPECT_EQ(manifest["command_line"].size(), 11U);
  ASSERT_TRUE(manifest["overrides"].is_array());
  EXPECT_NE(manifest["overrides"].dump().find("record.joint_rate_hz=50"), std::string::npos);
  std::vector<std::string> listed;
  for (const auto& [name, entry] : manifest["files"].items()) {
    listed.push_back(name);
    EXPECT_EQ(entry["sha256"], sha256_hex_of_file(out + "/" + name)) << name;
    EXPECT_EQ(entry["bytes"], fs::file_size(out + "/" + name)) << name;
  }
  for (const std::string expected :
       {"scene.resolved.yaml", "summary.json", "base.csv", "links.csv", "joint_positions.csv",
        "joint_velocities.csv", "joint_torques.csv"}) {
    EXPECT_NE(std::find(listed.begin(), listed.end(), expected), listed.end()) << expected;
  }

  const nlohmann::json summary = read_json(out + "/summary.json");
  EXPECT_EQ(summary["status"], "complete");
  EXPECT_DOUBLE_EQ(summary["sim_seconds"].get<double>(), 0.5);
  EXPECT_EQ(summary["physics_steps"], 500);
  EXPECT_EQ(summary["fell"], false);
  EXPECT_GT(summary["wall_seconds"].get<double>(), 0.0);
  EXPECT_GT(summary["real_time_factor"].get<double>(), 0.0);
  EXPECT_GT(summary["final_base_height_m"].get<double>(), 0.2);

  // 100 Hz poses over 0.5 s: header + rows at 0, 0.01, ..., 0.5; joints at 50 Hz.
  const std::string base = read_file(out + "/base.csv");
  EXPECT_EQ(base.rfind("time_s,x_m,y_m,z_m,qw,qx,qy,qz,", 0), 0U) << base.substr(0, 80);
  EXPECT_EQ(std::count(base.begin(), base.end(), '\n'), 52);
  EXPECT_NE(base.find("\n0.01,"), std::string::npos);
  const std::string joints = read_file(out + "/joint_positions.csv");
  EXPECT_EQ(std::count(joints.begin(), joints.end(), '\n'), 27);
  EXPECT_NE(joints.find(",l_hip_yaw,"), std::string::npos);
  EXPECT_NE(read_file(out + "/scene.resolved.yaml").find("joint_rate_hz: 50"), std::string::npos);

  // An existing folder is not overwritten without --overwrite.
  const CommandResult again = run_bunnysim(
      {"run", "scenes/stand.yaml", "--duration", "0.1", "--out", out, "--progress", "none"});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find(out), std::string::npos) << again.err;
  EXPECT_EQ(run_bunnysim({"run", "scenes/stand.yaml", "--duration", "0.1", "--out", out,
                          "--overwrite", "--progress", "none"})
                .exit_code,
            0);
}

// Same scene, same seed: the same bytes. Another seed: another run (stand.yaml perturbs the
// initial joint angles with 0.2° of noise from the seed).
TEST(CliTest, StandRunsAreByteIdenticalForOneSeedAndDifferForAnother) {
  ScratchDir scratch("determinism");
  const auto run = [&](const std::string& name, const std::string& seed) {
    const CommandResult result = run_bunnysim({"run", "scenes/stand.yaml", "--seed", seed, "--out",
                                               scratch.sub(name), "--progress", "none"});
    EXPECT_EQ(result.exit_code, 0) << result.err;
  };
  run("a", "1");
  run("b", "1");
  run("c", "2");
  for (const char* csv : kCsvFiles) {
    const std::string a = read_file(scratch.sub("a") + "/" + csv);
    EXPECT_GT(a.size(), 1000U) << csv;
    EXPECT_EQ(a, read_file(scratch.sub("b") + "/" + csv)) << csv << " differs between two runs";
  }
  EXPECT_NE(read_file(scratch.sub("a") + "/joint_positions.csv"),
            read_file(scratch.sub("c") + "/joint_positions.csv"));
  // The manifests agree on every file hash too.
  EXPECT_EQ(read_json(scratch.sub("a") + "/manifest.json")["files"]["links.csv"],
            read_json(scratch.sub("b") + "/manifest.json")["files"]["links.csv"]);
}

TEST(CliTest, SetOverridesAreAppliedAndRecorded) {
  ScratchDir scratch("set");
  const std::string out = scratch.sub("half_ms");
  const CommandResult run =
      run_bunnysim({"run", "scenes/stand.yaml", "--duration", "0.2", "--set", "physics.step_ms=0.5",
                    "--out", out, "--progress", "none"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_json(out + "/summary.json")["physics_steps"], 400);
  EXPECT_NE(read_file(out + "/scene.resolved.yaml").find("step_ms: 0.5"), std::string::npos);
  const CommandResult typo = run_bunnysim({"run", "scenes/stand.yaml", "--set", "physics.stepms=1",
                                           "--out", scratch.sub("typo"), "--progress", "none"});
  EXPECT_EQ(typo.exit_code, 1);
  EXPECT_NE(typo.err.find("stepms"), std::string::npos) << typo.err;
  EXPECT_FALSE(fs::exists(scratch.sub("typo")));
}

// Ctrl-C once the run is under way (its manifest written: a fixed delay would, on a slow or
// sanitized build, arrive while the scene loads, which tests/run_faults_test.cc covers).
TEST(CliTest, CtrlCEndsTheRunCleanly) {
  ScratchDir scratch("sigint");
  const std::string out = scratch.sub("long");
  BackgroundRun background(
      {"run", "scenes/stand.yaml", "--duration", "100000", "--out", out, "--progress", "none"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (read_file(out + "/manifest.json").empty() && background.running() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // some steps into the run
  background.send_signal(SIGINT);
  const std::optional<CommandResult> finished = background.wait(120000);
  ASSERT_TRUE(finished.has_value()) << "still running after SIGINT";
  const CommandResult& run = *finished;
  EXPECT_EQ(run.exit_code, 130) << run.err;
  EXPECT_NE(run.err.find("interrupted"), std::string::npos) << run.err;
  const nlohmann::json manifest = read_json(out + "/manifest.json");
  EXPECT_EQ(manifest["status"], "interrupted");
  const nlohmann::json summary = read_json(out + "/summary.json");
  EXPECT_EQ(summary["status"], "interrupted");
  EXPECT_GT(summary["sim_seconds"].get<double>(), 0.0);
  for (const char* csv : kCsvFiles) {
    const std::string text = read_file(out + "/" + csv);
    ASSERT_FALSE(text.empty()) << csv;
    EXPECT_EQ(text.back(), '\n') << csv << " ends in a partial line";
    EXPECT_EQ(manifest["files"][csv]["sha256"], sha256_hex_of_file(out + "/" + csv)) << csv;
  }
}

TEST(CliTest, DivergenceEndsTheRunWithTheBodyNamedAndOutputsValid) {
  ScratchDir scratch("diverge");
  const std::string out = scratch.sub("up");
  // Gravity pointing up and a low speed limit: the robot "falls" upwards past 5 m/s in ~25 ms.
  const CommandResult run =
      run_bunnysim({"run", "scenes/stand.yaml", "--set", "physics.gravity_m_s2=[0,0,200]", "--set",
                    "physics.max_linear_speed_m_s=5", "--out", out, "--progress", "none"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("diverged"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("body '"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("at t=0.0"), std::string::npos) << run.err;
  // The likely cause, with the key to change: 200 m/s² is 20.39x standard gravity.
  EXPECT_NE(run.err.find("likely cause: physics.gravity_m_s2 is 20.39x standard gravity"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(read_json(out + "/manifest.json")["status"], "failed");
  const nlohmann::json summary = read_json(out + "/summary.json");
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_NE(summary["error"].get<std::string>().find("diverged"), std::string::npos);
  EXPECT_EQ(read_file(out + "/base.csv").back(), '\n');
}

// `bunnysim run --dxl-pty PATH` as a user runs it: the real command line in the background, a
// client that opens PATH as a serial port (termios raw, 1 Mbps, like a Dynamixel program) and
// pings ID 1. The run is paced to the wall clock, so it lasts its 3 s; then it ends by itself,
// says that the scene's controller was not started, and removes its link. With no controller
// and the torque off the robot falls limp on the scene's own 1 ms step: quick-step hands the
// violent steps of the fall to the exact solver (docs/physics.md, "Falls and impacts"), so the
// run does not diverge (before that fallback, seed 1 did at 1.23 s).
TEST(CliTest, DxlPtyRunAnswersAPingOnTheLinkAndRemovesItAtTheEnd) {
  using Clock = std::chrono::steady_clock;
  ScratchDir scratch("dxl_pty");
  const std::string link = scratch.sub("dxl");
  const auto is_link = [&] { return fs::is_symlink(fs::symlink_status(link)); };
  BackgroundRun run({"run", "scenes/stand.yaml", "--dxl-pty", link, "--duration", "3", "--progress",
                     "none", "--out", scratch.sub("run")});

  // The link appears once the scene is built (bounded wait; the run is killed on failure).
  const auto link_deadline = Clock::now() + std::chrono::seconds(10);
  while (!is_link() && run.running() && Clock::now() < link_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(is_link()) << "no link at " << link << "; stderr: " << run.err_so_far();

  // The client's port: raw 8N1 at 1 Mbps, no modem control, reads that return what is there.
  const int fd = open(link.c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0) << "cannot open " << link << ": " << std::strerror(errno);
  struct CloseFd {
    int fd;
    ~CloseFd() { close(fd); }
  } close_fd{fd};
  termios tio{};
  ASSERT_EQ(tcgetattr(fd, &tio), 0);
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, B1000000);
  cfsetospeed(&tio, B1000000);
  ASSERT_EQ(tcsetattr(fd, TCSANOW, &tio), 0);

  // PING ID 1 (e-manual, "Ping"): FF FF 01 02 01 FB, answered by FF FF 01 02 00 FC.
  const std::vector<std::uint8_t> ping{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB};
  ASSERT_EQ(write(fd, ping.data(), ping.size()), static_cast<ssize_t>(ping.size()));
  std::vector<std::uint8_t> reply;
  const auto reply_deadline = Clock::now() + std::chrono::seconds(2);
  while (reply.size() < 6 && Clock::now() < reply_deadline) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0 || (p.revents & POLLIN) == 0) continue;
    std::uint8_t buffer[64];
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n > 0) reply.insert(reply.end(), buffer, buffer + n);
  }
  EXPECT_EQ(reply, (std::vector<std::uint8_t>{0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC}));

  // 3 s of paced simulation after start-up; 20 s is far beyond it.
  const std::optional<CommandResult> result = run.wait(20000);
  ASSERT_TRUE(result.has_value()) << "still running after 20 s; stderr: " << run.err_so_far();
  EXPECT_EQ(result->exit_code, 0) << result->err;
  // sim/app/run_command.cc: "... the client is the only bus master: the scene's controller is
  // not started".
  EXPECT_NE(result->err.find("the scene's controller is not started"), std::string::npos)
      << result->err;
  EXPECT_NE(result->err.find("real-time mode"), std::string::npos) << result->err;
  EXPECT_FALSE(is_link()) << link << " was left behind";
  const nlohmann::json summary = read_json(scratch.sub("run") + "/summary.json");
  EXPECT_EQ(summary["status"], "complete");
  EXPECT_EQ(summary["physics_step_s"], 0.001);
  EXPECT_GT(summary["physics_exact_steps"].get<int>(), 0);  // the fall went through the fallback
}

// ---- Videos of a run (docs/outputs.md, "Videos") ----

/// A video file as OpenCV decodes it: its frames (B G R) and frame rate.
struct DecodedVideo {
  std::vector<cv::Mat> frames;
  double fps = 0;
};
DecodedVideo decode_video(const std::string& path) {
  DecodedVideo video;
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  EXPECT_TRUE(capture.isOpened()) << path;
  video.fps = capture.get(cv::CAP_PROP_FPS);
  for (cv::Mat frame; capture.read(frame);)
    video.frames.push_back(frame.clone());
  return video;
}

/// Mean absolute difference per channel value of two images of one size and type.
double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar sum = cv::sum(diff);
  return (sum[0] + sum[1] + sum[2]) / (static_cast<double>(a.total()) * a.channels());
}

/// No temporary file (a video's "<stem>.tmp-<pid>.mp4" or an atomic write's) is left in `dir`.
void expect_no_temporary_files(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
        << entry.path() << " was left behind";
  }
}

/// Every file the manifest lists has its hash; returns the names listed.
std::vector<std::string> expect_manifest_hashes(const std::string& dir) {
  const nlohmann::json manifest = read_json(dir + "/manifest.json");
  std::vector<std::string> names;
  for (const auto& [name, entry] : manifest["files"].items()) {
    names.push_back(name);
    EXPECT_EQ(entry["sha256"], sha256_hex_of_file(dir + "/" + name)) << name;
    EXPECT_EQ(entry["bytes"], fs::file_size(dir + "/" + name)) << name;
  }
  return names;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Eye frame k leaves the sensor at k·33.333 ms + 32.655 ms (docs/cameras.md, frame timing): a
// 0.5 s run writes the frames available at or before 0.5 s, k = 0 .. 14, 15 frames. The observer
// renders at k / 30 s from t = 0, the edge at the end tick included: k = 0 .. 15, 16 frames.
// Frame 0 of the eyes is the global-shutter render at its capture tick, 1.30667712 ms (the state
// of the 1 ms step), which is what `bunnysim snapshot --at 0.00130667712` writes as PNG.
TEST(CliTest, RunWritesSideBySideEyeVideoAndObserverVideo) {
  ScratchDir scratch("video");
  const std::string out = scratch.sub("football");
  const CommandResult run =
      run_bunnysim({"run", "scenes/football.yaml", "--duration", "0.5", "--out", out, "--progress",
                    "none", "--set", "record.video.eyes=side_by_side", "--set",
                    "observer.enabled=true", "--set", "record.video.observer=true"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_no_temporary_files(out);
  const std::vector<std::string> listed = expect_manifest_hashes(out);
  EXPECT_TRUE(contains(listed, "eyes.mp4"));
  EXPECT_TRUE(contains(listed, "observer.mp4"));

  const DecodedVideo eyes = decode_video(out + "/eyes.mp4");
  ASSERT_EQ(eyes.frames.size(), 15U);
  EXPECT_DOUBLE_EQ(eyes.fps, 30.0);
  EXPECT_EQ(eyes.frames[0].size(), cv::Size(1280, 480));
  const DecodedVideo observer = decode_video(out + "/observer.mp4");
  ASSERT_EQ(observer.frames.size(), 16U);
  EXPECT_DOUBLE_EQ(observer.fps, 30.0);
  EXPECT_EQ(observer.frames[0].size(), cv::Size(640, 480));
  cv::Scalar mean, stddev;
  cv::meanStdDev(observer.frames[0], mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 20.0) << "the observer's frame is not blank";

  const nlohmann::json videos = read_json(out + "/summary.json")["videos"];
  ASSERT_EQ(videos.size(), 2U) << videos.dump();
  EXPECT_EQ(videos[0]["file"], "eyes.mp4");
  EXPECT_EQ(videos[0]["frames"], 15);
  EXPECT_EQ(videos[0]["width_px"], 1280);
  EXPECT_EQ(videos[0]["fourcc"], "avc1");
  EXPECT_EQ(videos[1]["file"], "observer.mp4");
  EXPECT_EQ(videos[1]["frames"], 16);
  EXPECT_DOUBLE_EQ(videos[1]["frame_rate_hz"].get<double>(), 30.0);

  // The decoded first frame against the lossless rendering of the same instant.
  const std::string snap = scratch.sub("snapshot");
  const CommandResult snapshot =
      run_bunnysim({"snapshot", "scenes/football.yaml", "--at", "0.00130667712", "--out", snap});
  ASSERT_EQ(snapshot.exit_code, 0) << snapshot.err;
  const cv::Mat left = cv::imread(snap + "/left.png", cv::IMREAD_COLOR);    // B G R
  const cv::Mat right = cv::imread(snap + "/right.png", cv::IMREAD_COLOR);  // B G R
  ASSERT_EQ(left.size(), cv::Size(640, 480));
  const double left_diff = mean_abs_diff(eyes.frames[0](cv::Rect(0, 0, 640, 480)), left);
  const double right_diff = mean_abs_diff(eyes.frames[0](cv::Rect(640, 0, 640, 480)), right);
  EXPECT_LT(left_diff, 4.0);
  EXPECT_LT(right_diff, 4.0);
  // ... and not merely like any image of the pitch: the halves swapped differ far more.
  EXPECT_GT(mean_abs_diff(eyes.frames[0](cv::Rect(0, 0, 640, 480)), right), 2 * left_diff);
}

// One file per eye: 0.2 s holds the eye frames k = 0 .. 5 (k·33.333 + 32.655 ms <= 200 ms).
TEST(CliTest, RunWritesOneVideoPerEye) {
  ScratchDir scratch("video_per_eye");
  const std::string out = scratch.sub("football");
  const CommandResult run = run_bunnysim(
      {"run", "scenes/football.yaml", "--duration", "0.2", "--out", out, "--progress", "none",
       "--set", "record.video.eyes=per_eye", "--set", "record.video.observer=false"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> listed = expect_manifest_hashes(out);
  for (const std::string name : {"eyes_left.mp4", "eyes_right.mp4"}) {
    EXPECT_TRUE(contains(listed, name)) << name;
    const DecodedVideo video = decode_video(out + "/" + name);
    ASSERT_EQ(video.frames.size(), 6U) << name;
    EXPECT_EQ(video.frames[0].size(), cv::Size(640, 480)) << name;
  }
  EXPECT_FALSE(fs::exists(out + "/observer.mp4"));
  EXPECT_FALSE(fs::exists(out + "/eyes.mp4"));
  const nlohmann::json videos = read_json(out + "/summary.json")["videos"];
  ASSERT_EQ(videos.size(), 2U);
  EXPECT_EQ(videos[0]["camera"], "left_eye");
  EXPECT_EQ(videos[1]["frames"], 6);
}

/// Starts bunnysim, waits (bounded) until `ready()` holds, then sends SIGINT and waits for the
/// exit; returns the exit code (128 + signal when killed by one), or -1 when `ready()` never
/// held (the process is then killed).
int run_and_interrupt_when(const std::vector<std::string>& args,
                           const std::function<bool()>& ready) {
  const pid_t pid = testing::spawn_bunnysim(args, "/dev/null", "/dev/null");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (!ready()) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (exited) return -1;
  const bool was_ready = ready();
  kill(pid, was_ready ? SIGINT : SIGKILL);
  waitpid(pid, &status, 0);
  if (!was_ready) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Ctrl-C during a recording run: the run folder says "interrupted", and each video is whole up to
// its last frame, listed in the manifest with its hash and opening with the frames the summary
// counts. The signal goes once base.csv has had its first flush (after 0.2 simulated seconds, so
// the run loop, its signal handler and the videos are running).
TEST(CliTest, CtrlCLeavesVideosThatOpenWithTheirFrames) {
  ScratchDir scratch("video_sigint");
  const std::string out = scratch.sub("long");
  const auto flushed = [&] {
    const std::string base = read_file(out + "/base.csv");
    return std::count(base.begin(), base.end(), '\n') > 1;
  };
  const int exit_code = run_and_interrupt_when(
      {"run", "scenes/football.yaml", "--duration", "1000", "--out", out, "--progress", "none",
       "--set", "record.flush_interval_s=0.2", "--set", "record.video.eyes=side_by_side", "--set",
       "observer.enabled=true", "--set", "record.video.observer=true"},
      flushed);
  ASSERT_EQ(exit_code, 130);
  const nlohmann::json manifest = read_json(out + "/manifest.json");
  EXPECT_EQ(manifest["status"], "interrupted");
  expect_no_temporary_files(out);
  const std::vector<std::string> listed = expect_manifest_hashes(out);
  const nlohmann::json videos = read_json(out + "/summary.json")["videos"];
  ASSERT_EQ(videos.size(), 2U);
  for (const auto& video : videos) {
    const std::string name = video["file"].get<std::string>();
    EXPECT_TRUE(contains(listed, name)) << name;
    const DecodedVideo decoded = decode_video(out + "/" + name);
    EXPECT_GE(decoded.frames.size(), 6U) << name << ": 0.2 s hold at least 6 frames";
    EXPECT_EQ(decoded.frames.size(), video["frames"].get<std::size_t>()) << name;
  }
}

}  // namespace
}  // namespace bunnysim::testing
