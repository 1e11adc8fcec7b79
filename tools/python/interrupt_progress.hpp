// A Progress sink for long calls made with the GIL released: it prints
// nothing and lets Ctrl-C stop the job. About every 50 ms, on the thread that
// released the GIL (TBB runs work on the calling thread too), it takes the GIL
// and runs Python's pending signal handlers; when one raises (SIGINT:
// KeyboardInterrupt) it throws Cancelled, which the libraries propagate and
// the binding turns back into KeyboardInterrupt.
//
//   InterruptProgress progress;                 // with the GIL held
//   { py::gil_scoped_release nogil; train_model(..., progress); }
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include "core/progress.hpp"

namespace centrist::python {

class InterruptProgress final : public Progress {
 public:
  InterruptProgress();
  void begin(std::string_view task, std::size_t total) override;
  void advance(std::size_t steps = 1) override;
  void end(std::string_view summary = {}) override;
  void note(std::string_view line) override;

 private:
  void check();
  std::thread::id python_thread_;
  std::chrono::steady_clock::time_point last_check_;
  std::atomic<bool> interrupted_{false};
};

}  // namespace centrist::python
