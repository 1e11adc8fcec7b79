#include "tools/terminal_progress.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include "core/clock.hpp"
#include "core/errors.hpp"

namespace centrist::tools {
namespace {

// Signal handlers can only touch lock-free atomics: this flag is the one
// piece of process state the CLI shares with them.
std::atomic<int> g_signals{0};

extern "C" void on_signal(int sig) {
  if (g_signals.fetch_add(1) >= 1) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

using core::seconds_since;

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupt_requested() noexcept { return g_signals.load() > 0; }

TerminalProgress::TerminalProgress(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}

void TerminalProgress::begin(std::string_view task, std::size_t total) {
  if (interrupt_requested()) throw Cancelled();
  std::lock_guard lock(mutex_);
  task_ = task;
  total_ = total;
  done_ = 0;
  last_percent_line_ = 0;
  start_ = last_draw_ = std::chrono::steady_clock::now();
  if (!quiet_ && !tty_) std::fprintf(stderr, "%s: started (%zu steps)\n", task_.c_str(), total_);
}

void TerminalProgress::advance(std::size_t steps) {
  if (interrupt_requested()) throw Cancelled();
  done_.fetch_add(steps, std::memory_order_relaxed);
  if (quiet_) return;
  // Drawing is throttled; try_lock keeps workers from queueing on the mutex.
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (lock.owns_lock()) draw(false);
}

void TerminalProgress::draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  const std::size_t done = done_.load();
  if (tty_) {
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    const double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 0.0;
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    const double elapsed = seconds_since(start_);
    const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r\033[K%s [%s] %zu/%zu %.1fs eta %.1fs", task_.c_str(), bar.c_str(), done, total_,
                 elapsed, eta);
    std::fflush(stderr);
  } else if (total_ > 0) {
    // Plain lines every 10% for logs.
    const std::size_t tenth = done * 10 / total_;
    if (tenth > last_percent_line_ && tenth < 10) {
      last_percent_line_ = tenth;
      std::fprintf(stderr, "%s: %zu/%zu (%zu%%)\n", task_.c_str(), done, total_, tenth * 10);
    }
  }
}

void TerminalProgress::end(std::string_view summary) {
  std::lock_guard lock(mutex_);
  if (quiet_) return;
  const double elapsed = seconds_since(start_);
  if (tty_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%s: done in %.2fs%s%.*s\n", task_.c_str(), elapsed, summary.empty() ? "" : ", ",
               static_cast<int>(summary.size()), summary.data());
}

void TerminalProgress::note(std::string_view line) {
  std::lock_guard lock(mutex_);
  if (quiet_) return;
  if (tty_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "%.*s\n", static_cast<int>(line.size()), line.data());
}

}  // namespace centrist::tools
