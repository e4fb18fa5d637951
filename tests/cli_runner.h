// Runs the bunnysim executable for the command-line tests and captures what it printed.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bunnysim::testing {

struct CommandResult {
  int exit_code = -1;  ///< exit status, or 128 + signal when killed by one
  std::string out;     ///< stdout
  std::string err;     ///< stderr
};

/// Runs bunnysim with `args` (from the repository root) and waits for it.
CommandResult run_bunnysim(const std::vector<std::string>& args);

/// Forks bunnysim with `args`, its stdout and stderr going to the two files (e.g. /dev/null);
/// returns the child's pid.
pid_t spawn_bunnysim(const std::vector<std::string>& args, const std::string& out_path,
                     const std::string& err_path);

/// Starts bunnysim with `args`, sends `signal_number` after `delay_ms`, and waits for it.
CommandResult run_bunnysim_and_signal(const std::vector<std::string>& args, int signal_number,
                                      int delay_ms);

/// A bunnysim started in the background (stdout and stderr to temporary files). If it is still
/// running when the object goes, it is killed (SIGKILL) and reaped, so a failing test never
/// leaves it behind.
class BackgroundRun {
 public:
  explicit BackgroundRun(const std::vector<std::string>& args);
  ~BackgroundRun();
  BackgroundRun(const BackgroundRun&) = delete;
  BackgroundRun& operator=(const BackgroundRun&) = delete;

  /// Whether it is still running (false once it has exited or been collected).
  [[nodiscard]] bool running();
  /// Sends `signal_number` to it (nothing once it has been collected).
  void send_signal(int signal_number);
  /// Waits up to `timeout_ms` for it to exit and returns what it printed; nullopt (still
  /// running) after the timeout.
  std::optional<CommandResult> wait(int timeout_ms);
  /// What it has written to stderr so far.
  [[nodiscard]] std::string err_so_far() const;

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  std::string out_path_;
  std::string err_path_;
};

/// The whole content of a file ("" when it does not exist).
std::string read_file(const std::string& path);

/// A fresh, empty folder under the system's temporary folder, named after this process and
/// `name`, removed with the object.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  /// A path inside the folder (not created).
  [[nodiscard]] std::string sub(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace bunnysim::testing
