#include "tools/python/interrupt_progress.hpp"

#include <pybind11/pybind11.h>

#include "core/errors.hpp"

namespace centrist::python {

InterruptProgress::InterruptProgress()
    : python_thread_(std::this_thread::get_id()), last_check_(std::chrono::steady_clock::now()) {}

void InterruptProgress::begin(std::string_view /*task*/, std::size_t /*total*/) { check(); }
void InterruptProgress::advance(std::size_t /*steps*/) { check(); }
void InterruptProgress::end(std::string_view /*summary*/) {}
void InterruptProgress::note(std::string_view /*line*/) { check(); }

void InterruptProgress::check() {
  if (interrupted_.load(std::memory_order_relaxed)) throw Cancelled();
  // Only the thread that released the GIL: signal handlers run on Python's
  // main thread, and last_check_ is then touched by one thread only.
  if (std::this_thread::get_id() != python_thread_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_check_ < std::chrono::milliseconds(50)) return;
  last_check_ = now;
  bool raised = false;
  {
    pybind11::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();  // re-raised as KeyboardInterrupt from Cancelled
      raised = true;
    }
  }
  if (raised) {
    interrupted_.store(true, std::memory_order_relaxed);
    throw Cancelled();
  }
}

}  // namespace centrist::python
