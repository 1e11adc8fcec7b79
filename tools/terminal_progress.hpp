// The CLI's Progress sink: a bar on a terminal, plain lines otherwise (logs,
// CI), and the bridge from SIGINT/SIGTERM to Cancelled so that interrupted
// jobs unwind cleanly and write no partial files.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include "core/progress.hpp"

namespace centrist::tools {

/// Installs SIGINT/SIGTERM handlers that only raise a flag (the work stops
/// at its next progress step). A second signal exits at once.
void install_interrupt_handlers();
bool interrupt_requested() noexcept;

class TerminalProgress final : public Progress {
 public:
  /// quiet: nothing is printed (errors are the caller's). Output goes to stderr.
  explicit TerminalProgress(bool quiet);
  void begin(std::string_view task, std::size_t total) override;
  void advance(std::size_t steps) override;
  void end(std::string_view summary) override;
  void note(std::string_view line) override;

 private:
  void draw(bool force);
  bool quiet_;
  bool tty_;
  std::mutex mutex_;
  std::string task_;
  std::size_t total_ = 0;
  std::atomic<std::size_t> done_{0};
  std::size_t last_percent_line_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace centrist::tools
