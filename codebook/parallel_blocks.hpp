// Runs body(begin, end) over [0, n) in parallel blocks of about `grain`
// items, serially when n is small (a task costs more than it saves there).
// Callers make each item's result independent of the block it falls in, so
// the outcome does not depend on the threads. Internal to the codebook library.
#pragma once

#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace centrist::codebook::detail {

template <typename Body>
void parallel_blocks(std::size_t n, std::size_t grain, const Body& body) {
  if (n <= 2 * grain) {
    body(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

}  // namespace centrist::codebook::detail
