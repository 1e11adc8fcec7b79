// Helpers of the reliability CLI tests (bad inputs, faults, determinism):
// command lines, file contents, and a child `centrist` process that can be
// signalled half-way or run under a file-size limit.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace centrist::testing::cli {
namespace fs = std::filesystem;

using testing::quote;

/// `centrist <args...>` as one shell command line (arguments joined by spaces;
/// quote paths with quote()).
inline std::string centrist(std::initializer_list<std::string> args) { return centrist_command("", args); }

inline std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const fs::path& f, const std::string& bytes) {
  std::ofstream(f, std::ios::binary | std::ios::trunc) << bytes;
}

/// Whether `dir` holds a leftover temporary file of core/atomic_file.
inline bool has_temporary_file(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

/// True when permission bits do not stop this process (root, CAP_DAC_OVERRIDE):
/// then chmod-based tests must be skipped.
inline bool permissions_are_ignored(const fs::path& scratch) {
  const fs::path probe = scratch / ".permission-probe";
  fs::create_directories(probe);
  fs::permissions(probe, fs::perms::none);
  std::error_code ec;
  const bool readable = fs::directory_iterator(probe, ec) != fs::directory_iterator() || !ec;
  fs::permissions(probe, fs::perms::owner_all);
  fs::remove_all(probe);
  return readable;
}

/// Exit status of a child: its exit code, or 128 + the signal that killed it.
inline int decode_status(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

struct ChildResult {
  int code = -1;           ///< exit code, or 128 + signal
  bool signalled = false;  ///< whether the signal was sent (the marker was seen)
  std::string output;      ///< stderr + stdout
};

struct ChildOptions {
  /// Send `signal` once this text appears in the child's output (progress
  /// lines are printed to stderr when it is not a terminal), after `delay`.
  std::optional<std::string> signal_after;
  int signal = SIGINT;
  std::chrono::milliseconds delay{0};
  /// RLIMIT_FSIZE of the child (bytes), with SIGXFSZ ignored so that writes
  /// beyond it fail with EFBIG: a full disk without touching any device.
  std::optional<rlim_t> file_size_limit;
  std::chrono::seconds timeout{120};
};

/// Runs `centrist args...` (no shell) and returns how it ended.
inline ChildResult run_child(const std::vector<std::string>& args, const ChildOptions& options = {}) {
  const std::string exe = centrist_executable().string();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int pipe_fds[2];
  ChildResult result;
  if (::pipe(pipe_fds) != 0) return result;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    if (options.file_size_limit) {
      ::signal(SIGXFSZ, SIG_IGN);  // an ignored disposition survives exec
      const rlimit limit{*options.file_size_limit, *options.file_size_limit};
      if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
    }
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  if (pid < 0) {
    ::close(pipe_fds[0]);
    return result;
  }
  const auto deadline = std::chrono::steady_clock::now() + options.timeout;
  char buffer[4096];
  for (;;) {
    pollfd p{pipe_fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready > 0) {
      const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
      if (n <= 0) break;  // EOF: the child closed its output (exited)
      result.output.append(buffer, static_cast<std::size_t>(n));
    }
    if (options.signal_after && !result.signalled && result.output.find(*options.signal_after) != std::string::npos) {
      if (options.delay.count() > 0) ::usleep(static_cast<useconds_t>(options.delay.count() * 1000));
      ::kill(pid, options.signal);
      result.signalled = true;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      result.output += "\n[test: child killed after the timeout]\n";
      break;
    }
  }
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.code = decode_status(status);
  return result;
}

}  // namespace centrist::testing::cli
