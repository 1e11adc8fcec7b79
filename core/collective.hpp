// The collective operations the algorithms need to run over several
// processes (ranks) without knowing how the processes talk: sums of
// integer buffers, a maximum, a broadcast and a gather of bytes. The MPI
// implementation lives in tools/mpi (linked by the `centrist` program
// only); the libraries see this interface, and everything they compute
// with it is exact (integer sums, fixed rank order), so a job gives the
// bytes of one process whatever the number of ranks.
//
//   core::Collective& world = core::single_process();   // or tools::mpi's
//   const core::Shard mine = core::shard_of(files.size(), world);
//   world.sum(counts);                                   // in place, every rank
//
// Every call is collective: all ranks make it, in the same order, with
// buffers of the same length (gather, all_gather: any length per rank).
// Not thread-safe: call from one thread per rank.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace centrist::core {

/// Every rank's bytes in rank order, in one buffer (no copy per part).
struct GatheredBytes {
  std::vector<std::byte> bytes;
  std::vector<std::size_t> offsets;  // parts() + 1 entries: rank r's part is [offsets[r], offsets[r + 1])
  int parts() const noexcept { return offsets.empty() ? 0 : static_cast<int>(offsets.size() - 1); }
  std::span<const std::byte> part(int r) const noexcept {
    const auto i = static_cast<std::size_t>(r);
    return std::span<const std::byte>(bytes).subspan(offsets[i], offsets[i + 1] - offsets[i]);
  }
};

class Collective {
 public:
  virtual ~Collective() = default;
  virtual int rank() const noexcept = 0;
  virtual int size() const noexcept = 0;
  /// Element-wise sum over the ranks, result on every rank.
  virtual void sum(std::span<std::int64_t> values) = 0;
  virtual void sum(std::span<std::uint64_t> values) = 0;
  /// Element-wise maximum over the ranks, result on every rank.
  virtual void max(std::span<std::uint64_t> values) = 0;
  /// `bytes` of rank `root` to every rank (same length everywhere).
  virtual void broadcast(std::span<std::byte> bytes, int root) = 0;
  /// Every rank's bytes, in rank order, on `root` (empty on the others).
  virtual std::vector<std::vector<std::byte>> gather(std::span<const std::byte> bytes, int root) = 0;
  /// Every rank's bytes, in rank order, on every rank (one exchange, not a
  /// gather then a broadcast: each rank receives only the others' parts).
  virtual GatheredBytes all_gather(std::span<const std::byte> bytes) = 0;

  bool distributed() const noexcept { return size() > 1; }
};

/// The one-process collective: every operation leaves the data as it is.
Collective& single_process() noexcept;

/// A contiguous block of [0, n): rank r of s gets [r n / s, (r + 1) n / s),
/// so the blocks in rank order are the items in order.
struct Shard {
  std::size_t begin = 0, end = 0;
  std::size_t size() const noexcept { return end - begin; }
};
Shard shard_of(std::size_t n, int rank, int size) noexcept;
inline Shard shard_of(std::size_t n, const Collective& world) noexcept { return shard_of(n, world.rank(), world.size()); }

/// Raised on every rank when some rank failed a stage (agree_on_failure).
class RankFailure : public std::runtime_error {
 public:
  RankFailure(int rank, const std::string& message, bool cancelled)
      : std::runtime_error("rank " + std::to_string(rank) + ": " + message), rank_(rank), cancelled_(cancelled) {}
  int rank() const noexcept { return rank_; }
  /// The failing rank was interrupted (Ctrl-C), not in error.
  bool cancelled() const noexcept { return cancelled_; }

 private:
  int rank_;
  bool cancelled_;
};

/// Ends a stage on every rank: when `error` (this rank's exception, or null)
/// or another rank's is set, every rank throws RankFailure naming the lowest
/// failing rank and its message; else returns. One process: rethrows `error`.
void agree_on_failure(Collective& world, std::exception_ptr error);

/// Runs `stage` on every rank and agrees on its outcome (agree_on_failure).
template <class F>
void run_stage(Collective& world, F&& stage) {
  std::exception_ptr error;
  try {
    stage();
  } catch (...) {
    error = std::current_exception();
  }
  agree_on_failure(world, error);
}

}  // namespace centrist::core
