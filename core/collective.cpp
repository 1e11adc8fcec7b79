#include "core/collective.hpp"

#include "core/errors.hpp"

namespace centrist::core {
namespace {

class SingleProcess final : public Collective {
 public:
  int rank() const noexcept override { return 0; }
  int size() const noexcept override { return 1; }
  void sum(std::span<std::int64_t>) override {}
  void sum(std::span<std::uint64_t>) override {}
  void max(std::span<std::uint64_t>) override {}
  void broadcast(std::span<std::byte>, int) override {}
  std::vector<std::vector<std::byte>> gather(std::span<const std::byte> bytes, int) override {
    return {std::vector<std::byte>(bytes.begin(), bytes.end())};
  }
  GatheredBytes all_gather(std::span<const std::byte> bytes) override {
    return {std::vector<std::byte>(bytes.begin(), bytes.end()), {0, bytes.size()}};
  }
};

enum class Status : unsigned char { ok = 0, failed = 1, cancelled = 2 };

}  // namespace

Collective& single_process() noexcept {
  // Stateless: one shared instance is no mutable global state.
  static SingleProcess world;
  return world;
}

Shard shard_of(std::size_t n, int rank, int size) noexcept {
  __extension__ using u128 = unsigned __int128;  // r n cannot overflow
  const auto r = static_cast<u128>(rank), s = static_cast<u128>(size);
  return {static_cast<std::size_t>(r * n / s), static_cast<std::size_t>((r + 1) * n / s)};
}

void agree_on_failure(Collective& world, std::exception_ptr error) {
  if (!world.distributed()) {
    if (error) std::rethrow_exception(error);
    return;
  }
  Status status = Status::ok;
  std::string message;
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const Cancelled& e) {
      status = Status::cancelled;
      message = e.what();
    } catch (const std::exception& e) {
      status = Status::failed;
      message = e.what();
    } catch (...) {
      status = Status::failed;
      message = "unknown error";
    }
  }
  // One status word per rank: the common case (all fine) sends 8 bytes.
  std::vector<std::uint64_t> statuses(static_cast<std::size_t>(world.size()), 0);
  statuses[static_cast<std::size_t>(world.rank())] = static_cast<std::uint64_t>(status);
  world.sum(statuses);
  int first = -1;
  for (std::size_t r = 0; r < statuses.size() && first < 0; ++r)
    if (statuses[r] != 0) first = static_cast<int>(r);
  if (first < 0) return;
  // The first failing rank's message to everybody.
  std::vector<std::uint64_t> length{world.rank() == first ? message.size() : 0};
  world.broadcast(std::as_writable_bytes(std::span(length)), first);
  message.resize(length[0]);
  world.broadcast(std::as_writable_bytes(std::span(message.data(), message.size())), first);
  throw RankFailure(first, message, statuses[static_cast<std::size_t>(first)] == static_cast<std::uint64_t>(Status::cancelled));
}

}  // namespace centrist::core
