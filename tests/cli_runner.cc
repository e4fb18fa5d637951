#include "cli_runner.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

namespace bunnysim::testing {
namespace {

std::string slurp_and_remove(const std::string& path) {
  std::string text = read_file(path);
  std::remove(path.c_str());
  return text;
}

CommandResult wait_for(pid_t pid, const std::string& out_path, const std::string& err_path) {
  int status = 0;
  waitpid(pid, &status, 0);
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = slurp_and_remove(out_path);
  result.err = slurp_and_remove(err_path);
  return result;
}

std::string temp_path(const char* what) {
  return "/tmp/bunnysim_cli_" + std::to_string(getpid()) + "_" + what;
}

}  // namespace

pid_t spawn_bunnysim(const std::vector<std::string>& args, const std::string& out_path,
                     const std::string& err_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    std::vector<char*> argv;
    static char program[] = BUNNYSIM_EXECUTABLE;
    argv.push_back(program);
    for (const std::string& arg : args)
      argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    execv(program, argv.data());
    _exit(127);
  }
  return pid;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

CommandResult run_bunnysim(const std::vector<std::string>& args) {
  const std::string out = temp_path("out");
  const std::string err = temp_path("err");
  return wait_for(spawn_bunnysim(args, out, err), out, err);
}

BackgroundRun::BackgroundRun(const std::vector<std::string>& args)
    : out_path_(temp_path("bg_out")), err_path_(temp_path("bg_err")) {
  pid_ = spawn_bunnysim(args, out_path_, err_path_);
}

BackgroundRun::~BackgroundRun() {
  if (pid_ > 0 && !reaped_) {
    kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
  }
  std::remove(out_path_.c_str());
  std::remove(err_path_.c_str());
}

bool BackgroundRun::running() {
  if (pid_ <= 0 || reaped_) return false;
  if (waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return !reaped_;
}

std::optional<CommandResult> BackgroundRun::wait(int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (pid_ <= 0) return std::nullopt;  // fork failed
  CommandResult result;
  result.exit_code = WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  result.out = read_file(out_path_);
  result.err = read_file(err_path_);
  return result;
}

void BackgroundRun::send_signal(int signal_number) {
  if (!reaped_) kill(pid_, signal_number);
}

std::string BackgroundRun::err_so_far() const {
  return read_file(err_path_);
}

CommandResult run_bunnysim_and_signal(const std::vector<std::string>& args, int signal_number,
                                      int delay_ms) {
  const std::string out = temp_path("out");
  const std::string err = temp_path("err");
  const pid_t pid = spawn_bunnysim(args, out, err);
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  kill(pid, signal_number);
  return wait_for(pid, out, err);
}

ScratchDir::ScratchDir(const std::string& name)
    : path_(std::filesystem::temp_directory_path() /
            ("bunnysim_test_" + std::to_string(getpid()) + "_" + name)) {
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace bunnysim::testing
