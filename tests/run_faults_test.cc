// What a run leaves behind when it is stopped from outside: SIGINT or SIGTERM at any moment from
// the start (docs/cli.md, "Ctrl-C"), and SIGKILL, which nothing can catch; and what a run paced
// to the wall clock reports when the machine cannot keep up.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_runner.h"
#include "sim/record/sha256.h"

namespace bunnysim {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::read_file;
using testing::run_bunnysim_and_signal;
using testing::ScratchDir;

const std::vector<std::string> kCsvFiles = {"base.csv", "links.csv", "joint_positions.csv",
                                            "joint_velocities.csv", "joint_torques.csv"};

std::vector<std::string> long_stand_run(const std::string& out) {
  return {"run", "scenes/stand.yaml", "--duration", "100000", "--out", out, "--progress", "none"};
}

/// Every line of `text` but an unfinished last one has the header's number of fields, each a
/// number (the first column the time).
void expect_whole_csv_lines(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string header;
  ASSERT_TRUE(std::getline(in, header)) << name;
  const auto fields = [](const std::string& line) {
    return static_cast<int>(std::count(line.begin(), line.end(), ',')) + 1;
  };
  const int columns = fields(header);
  const std::size_t complete_end = text.rfind('\n');
  std::size_t consumed = header.size() + 1;
  std::string line;
  int rows = 0;
  while (consumed <= complete_end && std::getline(in, line)) {
    consumed += line.size() + 1;
    EXPECT_EQ(fields(line), columns) << name << " row " << rows;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      std::size_t used = 0;
      EXPECT_NO_THROW((void)std::stod(cell, &used)) << name << " row " << rows << ": " << cell;
      EXPECT_EQ(used, cell.size()) << name << " row " << rows << ": " << cell;
    }
    ++rows;
  }
  EXPECT_GT(rows, 0) << name;
}

// A signal at any moment of start-up (the process loading its libraries, the scene being loaded
// and built, the run folder being created, the first steps) ends the command with 128 + the
// signal and leaves either no run folder at all or a finalised one whose manifest says
// interrupted: never a manifest stuck at "running". (Before main() runs, the default action
// kills the process; from the start of `run` its handler prints that nothing was written.)
TEST(RunFaultsTest, SignalsDuringStartUpNeverLeaveARunningManifest) {
  ScratchDir scratch("startup");
  int without_folder = 0;
  int interrupted = 0;
  int attempt = 0;
  const std::vector<std::pair<int, std::vector<int>>> sweeps = {
      {SIGTERM, {0, 100, 300, 500, 700, 900, 1100, 1300, 1600, 2500, 4000}},
      {SIGINT, {0, 700, 4000}}};
  for (const auto& [signal_number, delays_ms] : sweeps) {
    for (const int delay_ms : delays_ms) {
      SCOPED_TRACE("signal " + std::to_string(signal_number) + " after " +
                   std::to_string(delay_ms) + " ms");
      const std::string out = scratch.sub("run" + std::to_string(attempt++));
      const CommandResult run =
          run_bunnysim_and_signal(long_stand_run(out), signal_number, delay_ms);
      EXPECT_EQ(run.exit_code, 128 + signal_number) << run.err;
      const std::string manifest_text = read_file(out + "/manifest.json");
      if (manifest_text.empty()) {
        ++without_folder;
        EXPECT_FALSE(fs::exists(out)) << "a run folder without a manifest";
        continue;
      }
      const nlohmann::json manifest = nlohmann::json::parse(manifest_text);
      EXPECT_EQ(manifest["status"], "interrupted");
      if (manifest["status"] == "interrupted") ++interrupted;
    }
  }
  std::cout << "[ measured ] of " << attempt << " start-up signals: " << without_folder
            << " before the run folder, " << interrupted << " with an interrupted folder\n";
  // The sweep must have hit both sides of the folder's creation to test anything.
  EXPECT_GT(without_folder, 0);
  EXPECT_GT(interrupted, 0);
}

// A signal while the scene is being loaded is caught by `run` itself: nothing is written, and
// the command says so. Here the process takes about 0.3 s to reach main() and `run` about 0.5 s
// more to load and build the scene; the delays step through that window in 100 ms steps until a
// run folder appears, so a slower machine only shifts where they hit it.
TEST(RunFaultsTest, SignalWhileTheSceneLoadsEndsTheCommandWithNothingWritten) {
  ScratchDir scratch("loading");
  int caught = 0;
  for (int delay_ms = 200; delay_ms <= 10000; delay_ms += 100) {
    const std::string out = scratch.sub("run" + std::to_string(delay_ms));
    const CommandResult run = run_bunnysim_and_signal(long_stand_run(out), SIGTERM, delay_ms);
    EXPECT_EQ(run.exit_code, 128 + SIGTERM);
    if (fs::exists(out)) break;  // past the scene load
    if (run.err.find("interrupted before the run started; nothing was written") !=
        std::string::npos) {
      ++caught;
    }
  }
  EXPECT_GT(caught, 0) << "no signal arrived while the scene loaded";
}

// SIGKILL cannot be caught: the manifest stays "running" (so a reader knows the run did not end
// cleanly), and every CSV holds whole lines up to the last flush, each of which parses.
TEST(RunFaultsTest, SigkillLeavesARunningManifestAndParsableCsvLines) {
  ScratchDir scratch("sigkill");
  const std::string out = scratch.sub("killed");
  // The CSVs are flushed every record.flush_interval_s of simulated time (docs/outputs.md).
  std::vector<std::string> args = long_stand_run(out);
  args.insert(args.end(), {"--set", "record.flush_interval_s=0.1"});
  const CommandResult run = run_bunnysim_and_signal(args, SIGKILL, 2500);
  EXPECT_EQ(run.exit_code, 128 + SIGKILL);
  const nlohmann::json manifest = nlohmann::json::parse(read_file(out + "/manifest.json"));
  EXPECT_EQ(manifest["status"], "running");
  for (const std::string& csv : kCsvFiles) {
    SCOPED_TRACE(csv);
    expect_whole_csv_lines(read_file(out + "/" + csv), csv);
  }
}

// A run paced to the wall clock that cannot keep up says so, with its real-time factor, and
// summary.json tells for how long a Dynamixel client would have timed out (docs/dynamixel.md,
// "A run slower than real time"). Exact solver at 0.25 ms steps: about 4000 × 0.6 ms of host
// time per simulated second, well below real time on any machine of this kind; without it the
// same scene keeps up.
TEST(RunFaultsTest, APacedRunThatLagsSaysByHowMuch) {
  ScratchDir scratch("lag");
  const std::string slow = scratch.sub("slow");
  const CommandResult lagging =
      testing::run_bunnysim({"run", "scenes/stand.yaml", "--duration", "1.5", "--realtime", "--set",
                             "physics.solver=exact", "--set", "physics.step_ms=0.25", "--out", slow,
                             "--progress", "none"});
  ASSERT_EQ(lagging.exit_code, 0) << lagging.err;
  EXPECT_NE(lagging.err.find("runs behind real time"), std::string::npos) << lagging.err;
  EXPECT_NE(lagging.err.find("x real time so far"), std::string::npos) << lagging.err;
  EXPECT_NE(lagging.err.find("ms behind the wall clock"), std::string::npos) << lagging.err;
  const nlohmann::json slow_summary = nlohmann::json::parse(read_file(slow + "/summary.json"));
  EXPECT_GT(slow_summary["realtime"]["max_behind_ms"].get<double>(), 250.0);
  EXPECT_GT(slow_summary["realtime"]["behind_beyond_client_timeout_s"].get<double>(), 0.5);
  EXPECT_EQ(slow_summary["realtime"]["client_timeout_ms"], 34);

  const std::string fast = scratch.sub("fast");
  const CommandResult keeping_up =
      testing::run_bunnysim({"run", "scenes/stand.yaml", "--duration", "1", "--realtime", "--out",
                             fast, "--progress", "none"});
  ASSERT_EQ(keeping_up.exit_code, 0) << keeping_up.err;
  EXPECT_EQ(keeping_up.err.find("runs behind real time"), std::string::npos) << keeping_up.err;
  const nlohmann::json fast_summary = nlohmann::json::parse(read_file(fast + "/summary.json"));
  // A lower bound of the machine's hiccups, not a speed figure: a paced run that keeps up is
  // within a client's timeout nearly all of the time.
  EXPECT_LT(fast_summary["realtime"]["behind_beyond_client_timeout_s"].get<double>(), 0.1);
  // An unpaced run has no realtime record.
  const std::string unpaced = scratch.sub("unpaced");
  ASSERT_EQ(testing::run_bunnysim({"run", "scenes/stand.yaml", "--duration", "0.1", "--out",
                                   unpaced, "--progress", "none"})
                .exit_code,
            0);
  EXPECT_TRUE(nlohmann::json::parse(read_file(unpaced + "/summary.json"))["realtime"].is_null());
}

}  // namespace
}  // namespace bunnysim
