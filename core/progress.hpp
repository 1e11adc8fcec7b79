// Progress reporting from long computations, without the libraries printing
// anything themselves: they call a Progress sink that the caller (the CLI)
// turns into a bar or plain lines, and that may throw Cancelled to stop the
// work when the user interrupts it.
//
//   void describe_all(..., Progress& progress) {
//     ProgressTask task(progress, "describing images", n);
//     tbb::parallel_for(..., [&](auto i) { ...; task.advance(); });
//   }
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace centrist {

class Progress {
 public:
  virtual ~Progress() = default;
  /// A task of `total` steps starts (total 0: unknown).
  virtual void begin(std::string_view task, std::size_t total) = 0;
  /// `steps` more steps are done. Called from worker threads concurrently:
  /// implementations must be thread-safe. May throw Cancelled.
  virtual void advance(std::size_t steps = 1) = 0;
  /// The current task ended; `summary` (may be empty) is worth a line.
  virtual void end(std::string_view summary = {}) = 0;
  /// An informative line (an iteration's objective, a warning...).
  virtual void note(std::string_view line) = 0;
};

/// A sink that ignores everything (and never cancels).
Progress& no_progress() noexcept;

/// RAII helper: begin on construction, end on destruction (also when an
/// exception leaves the scope, so a cancelled job leaves the bar closed).
class ProgressTask {
 public:
  ProgressTask(Progress& progress, std::string_view task, std::size_t total) : progress_(progress) {
    progress_.begin(task, total);
  }
  ~ProgressTask() {
    if (!ended_) progress_.end(summary_);
  }
  ProgressTask(const ProgressTask&) = delete;
  ProgressTask& operator=(const ProgressTask&) = delete;
  void advance(std::size_t steps = 1) { progress_.advance(steps); }
  void note(std::string_view line) { progress_.note(line); }
  void set_summary(std::string summary) { summary_ = std::move(summary); }

 private:
  Progress& progress_;
  std::string summary_;
  bool ended_ = false;
};

/// A part of the caller's task: forwards the steps (and with them
/// cancellation) to `outer` and swallows begin/end, so that work cut into
/// batches shows one task, advancing per item, however many batches there
/// are. count_steps false: cancellation only (the caller counts the steps).
class NestedProgress final : public Progress {
 public:
  explicit NestedProgress(Progress& outer, bool count_steps = true) : outer_(outer), count_steps_(count_steps) {}
  void begin(std::string_view, std::size_t) override { outer_.advance(0); }
  void advance(std::size_t steps) override { outer_.advance(count_steps_ ? steps : 0); }
  void end(std::string_view) override {}
  void note(std::string_view line) override { outer_.note(line); }

 private:
  Progress& outer_;
  bool count_steps_;
};

}  // namespace centrist
