#include "support/thread_ranks.hpp"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

namespace centrist::testing {
namespace {

// What every rank sees: one slot per rank for the buffer it offers, and a
// barrier that the ranks pass twice per operation (offered; everyone read).
struct Job {
  explicit Job(int ranks) : size(ranks), slots(static_cast<std::size_t>(ranks)), sync(ranks) {}
  const int size;
  std::vector<std::span<const std::byte>> slots;
  std::barrier<> sync;
  std::atomic<bool> left{false};
  std::atomic<int> first_to_leave{-1};
};

class ThreadRank final : public core::Collective {
 public:
  ThreadRank(Job& job, int rank) : job_(job), rank_(rank) {}
  int rank() const noexcept override { return rank_; }
  int size() const noexcept override { return job_.size; }
  void sum(std::span<std::int64_t> v) override { reduce(v, [](auto a, auto b) { return a + b; }); }
  void sum(std::span<std::uint64_t> v) override { reduce(v, [](auto a, auto b) { return a + b; }); }
  void max(std::span<std::uint64_t> v) override { reduce(v, [](auto a, auto b) { return std::max(a, b); }); }
  void broadcast(std::span<std::byte> bytes, int root) override {
    offer(bytes);
    if (rank_ != root) copy_from(root, bytes.data(), bytes.size());
    pass();
  }
  std::vector<std::vector<std::byte>> gather(std::span<const std::byte> bytes, int root) override {
    offer(bytes);
    std::vector<std::vector<std::byte>> parts;
    if (rank_ == root)
      for (const auto& s : job_.slots) parts.emplace_back(s.begin(), s.end());
    pass();
    return parts;
  }
  core::GatheredBytes all_gather(std::span<const std::byte> bytes) override {
    offer(bytes);
    core::GatheredBytes all;
    all.offsets.push_back(0);
    for (const auto& s : job_.slots) {
      all.bytes.insert(all.bytes.end(), s.begin(), s.end());
      all.offsets.push_back(all.bytes.size());
    }
    pass();
    return all;
  }

 private:
  template <class T, class Op>
  void reduce(std::span<T> values, Op op) {
    offer(std::as_bytes(values));
    std::vector<T> result(values.size());
    for (int r = 0; r < job_.size; ++r) {
      const auto* other = reinterpret_cast<const T*>(job_.slots[static_cast<std::size_t>(r)].data());
      for (std::size_t i = 0; i < values.size(); ++i) result[i] = r == 0 ? other[i] : op(result[i], other[i]);
    }
    pass();  // nobody reads `values` any more
    std::copy(result.begin(), result.end(), values.begin());
  }
  void offer(std::span<const std::byte> bytes) {
    job_.slots[static_cast<std::size_t>(rank_)] = bytes;
    pass();
  }
  void copy_from(int r, std::byte* out, std::size_t n) const {
    const auto& s = job_.slots[static_cast<std::size_t>(r)];
    if (s.size() != n) throw std::logic_error("thread ranks: buffers of different lengths in one broadcast");
    if (n != 0) std::memcpy(out, s.data(), n);
  }
  void pass() {
    if (job_.left) throw std::runtime_error("another rank left the job");
    job_.sync.arrive_and_wait();
    if (job_.left) throw std::runtime_error("another rank left the job");
  }

  Job& job_;
  const int rank_;
};

}  // namespace

void run_on_ranks(int ranks, const std::function<void(core::Collective&)>& body) {
  Job job(ranks);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] {
      ThreadRank world(job, r);
      try {
        body(world);
      } catch (...) {
        errors[static_cast<std::size_t>(r)] = std::current_exception();
        int none = -1;
        job.first_to_leave.compare_exchange_strong(none, r);
        job.left = true;
        job.sync.arrive_and_drop();
      }
    });
  }
  for (auto& t : threads) t.join();
  if (job.first_to_leave >= 0) std::rethrow_exception(errors[static_cast<std::size_t>(job.first_to_leave.load())]);
}

}  // namespace centrist::testing
