// Every ready scene in scenes/ is deterministic: run twice with one seed, every file of the two
// run folders is byte for byte the same (videos included, on this machine: docs/outputs.md,
// "Determinism"), apart from the values that time the host (summary.json's wall_seconds,
// real_time_factor, realtime) and the command line in the manifest (it names the folder). Run with
// another seed, something differs. A scene added to scenes/ is covered without a change here.
// And the number of cores changes no log and no rendered frame: only the videos' bytes, because
// libx264 picks its thread count from the cores (docs/outputs.md, "Determinism").
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace bunnysim {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::read_file;
using testing::run_bunnysim;

/// scenes/*.yaml, sorted.
std::vector<std::string> ready_scenes() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(BUNNYSIM_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// The files of a run folder, by name (it has no subfolders).
std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.insert(entry.path().filename().string());
  return names;
}

/// summary.json without the values that time the host.
nlohmann::json summary_without_timing(const fs::path& dir) {
  nlohmann::json summary = nlohmann::json::parse(read_file((dir / "summary.json").string()));
  for (const char* key : {"wall_seconds", "real_time_factor", "realtime"})
    summary.erase(key);
  return summary;
}

/// The manifest's file list, without summary.json (whose hash covers the timing values).
nlohmann::json manifest_files(const fs::path& dir) {
  nlohmann::json files =
      nlohmann::json::parse(read_file((dir / "manifest.json").string()))["files"];
  files.erase("summary.json");
  return files;
}

class SceneDeterminism : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() /
               ("bunnysim_determinism_" + std::to_string(getpid()) + "_" + GetParam());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }

  /// Runs the scene for 0.5 simulated seconds (15 camera frames) with `seed` into `name`.
  fs::path run(const std::string& name, const std::string& seed) {
    const fs::path out = scratch_ / name;
    const CommandResult result =
        run_bunnysim({"run", "scenes/" + GetParam() + ".yaml", "--duration", "0.5", "--seed", seed,
                      "--out", out.string(), "--progress", "none"});
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return out;
  }

  fs::path scratch_;
};

TEST_P(SceneDeterminism, SameSeedSameBytesOtherSeedOtherRun) {
  const fs::path a = run("a", "1");
  const fs::path b = run("b", "1");
  const fs::path c = run("c", "2");
  ASSERT_EQ(nlohmann::json::parse(read_file((a / "manifest.json").string()))["status"], "complete");

  const std::set<std::string> names = files_in(a);
  EXPECT_EQ(names, files_in(b));
  EXPECT_GE(names.size(), 5U);  // manifest, resolved scene, summary, trajectories at least
  for (const std::string& name : names) {
    if (name == "summary.json" || name == "manifest.json") continue;
    const std::string bytes = read_file((a / name).string());
    EXPECT_FALSE(bytes.empty()) << name;
    EXPECT_TRUE(bytes == read_file((b / name).string())) << name << " differs for one seed";
  }
  EXPECT_EQ(summary_without_timing(a), summary_without_timing(b));
  EXPECT_EQ(manifest_files(a), manifest_files(b));

  // Another seed: the seed reaches the run (initial joint noise, sensor and camera noise, the
  // solver's constraint order), so some file's hash differs.
  const nlohmann::json files_a = manifest_files(a);
  const nlohmann::json files_c = manifest_files(c);
  int differing = 0;
  for (const auto& [name, entry] : files_a.items()) {
    if (name == "scene.resolved.yaml") continue;  // holds the seed itself
    if (!files_c.contains(name) || files_c[name]["sha256"] != entry["sha256"]) ++differing;
  }
  EXPECT_GT(differing, 0) << "seed 2 gave the same outputs as seed 1";
}

INSTANTIATE_TEST_SUITE_P(ReadyScenes, SceneDeterminism, ::testing::ValuesIn(ready_scenes()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param;
                         });

/// Restricts this process (and the processes it starts) to CPU 0 while it lives.
class OnlyCpuZero {
 public:
  OnlyCpuZero() {
    CPU_ZERO(&saved_);
    sched_getaffinity(0, sizeof saved_, &saved_);
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(0, &one);
    sched_setaffinity(0, sizeof one, &one);
  }
  ~OnlyCpuZero() { sched_setaffinity(0, sizeof saved_, &saved_); }
  OnlyCpuZero(const OnlyCpuZero&) = delete;
  OnlyCpuZero& operator=(const OnlyCpuZero&) = delete;

 private:
  cpu_set_t saved_;
};

int cpus_available() {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof set, &set);
  return CPU_COUNT(&set);
}

// The football scene (eye cameras, FPGA, ball tracking, both videos) on every core and on one:
// every log, the FPGA's record and the summary's simulated values are the same bytes, and so are
// the frames the cameras render (bunnysim snapshot: both eyes' RGB, YUYV, depth and labels).
// llvmpipe's raster threads follow the cores and do not change a pixel; the videos may differ.
TEST(CoreCount, OneCoreGivesTheSameLogsAndFrames) {
  if (cpus_available() < 2) GTEST_SKIP() << "one CPU: nothing to compare against";
  const fs::path scratch =
      fs::temp_directory_path() / ("bunnysim_cores_" + std::to_string(getpid()));
  fs::remove_all(scratch);
  const auto run_and_snapshot = [&scratch](const std::string& name) {
    const fs::path out = scratch / name;
    EXPECT_EQ(run_bunnysim({"run", "scenes/football.yaml", "--duration", "0.5", "--out",
                            (out / "run").string(), "--progress", "none"})
                  .exit_code,
              0);
    EXPECT_EQ(run_bunnysim({"snapshot", "scenes/football.yaml", "--at", "0.3", "--out",
                            (out / "snapshot").string()})
                  .exit_code,
              0);
    return out;
  };
  const fs::path all = run_and_snapshot("all");
  fs::path one;
  {
    const OnlyCpuZero pinned;
    ASSERT_EQ(cpus_available(), 1);
    one = run_and_snapshot("one");
  }
  int compared = 0;
  for (const std::string& name : files_in(all / "run")) {
    if (name == "summary.json" || name == "manifest.json" || fs::path(name).extension() == ".mp4")
      continue;
    EXPECT_TRUE(read_file((all / "run" / name).string()) ==
                read_file((one / "run" / name).string()))
        << name << " differs between all cores and one";
    ++compared;
  }
  EXPECT_EQ(summary_without_timing(all / "run"), summary_without_timing(one / "run"));
  for (const std::string& name : files_in(all / "snapshot")) {
    EXPECT_TRUE(read_file((all / "snapshot" / name).string()) ==
                read_file((one / "snapshot" / name).string()))
        << "snapshot " << name << " differs between all cores and one";
    ++compared;
  }
  EXPECT_GE(compared, 10);
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace bunnysim
