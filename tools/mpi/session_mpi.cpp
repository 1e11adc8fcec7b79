// Session and collective on MPI_COMM_WORLD (Open MPI).
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "tools/mpi/session.hpp"

namespace centrist::tools::mpi {
namespace {

// MPI counts are ints: long buffers go in pieces of at most 2^30 elements.
constexpr std::size_t kPiece = std::size_t{1} << 30;

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(text, static_cast<std::size_t>(length)));
}

template <class T>
void allreduce(T* data, std::size_t n, MPI_Datatype type, MPI_Op op) {
  for (std::size_t at = 0; at < n; at += kPiece) {
    const int count = static_cast<int>(std::min(kPiece, n - at));
    check(MPI_Allreduce(MPI_IN_PLACE, data + at, count, type, op, MPI_COMM_WORLD), "MPI_Allreduce");
  }
}

class WorldCollective final : public core::Collective {
 public:
  WorldCollective() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const noexcept override { return rank_; }
  int size() const noexcept override { return size_; }
  void sum(std::span<std::int64_t> v) override { allreduce(v.data(), v.size(), MPI_INT64_T, MPI_SUM); }
  void sum(std::span<std::uint64_t> v) override { allreduce(v.data(), v.size(), MPI_UINT64_T, MPI_SUM); }
  void max(std::span<std::uint64_t> v) override { allreduce(v.data(), v.size(), MPI_UINT64_T, MPI_MAX); }
  void broadcast(std::span<std::byte> bytes, int root) override {
    for (std::size_t at = 0; at < bytes.size(); at += kPiece) {
      const int count = static_cast<int>(std::min(kPiece, bytes.size() - at));
      check(MPI_Bcast(bytes.data() + at, count, MPI_BYTE, root, MPI_COMM_WORLD), "MPI_Bcast");
    }
  }
  std::vector<std::vector<std::byte>> gather(std::span<const std::byte> bytes, int root) override {
    // Point to point in rank order: any length per rank, no int displacements.
    std::vector<std::vector<std::byte>> parts;
    if (rank_ != root) {
      std::uint64_t length = bytes.size();
      check(MPI_Send(&length, 1, MPI_UINT64_T, root, 0, MPI_COMM_WORLD), "MPI_Send");
      for (std::size_t at = 0; at < bytes.size(); at += kPiece)
        check(MPI_Send(bytes.data() + at, static_cast<int>(std::min(kPiece, bytes.size() - at)), MPI_BYTE, root, 1,
                       MPI_COMM_WORLD), "MPI_Send");
      return parts;
    }
    parts.resize(static_cast<std::size_t>(size_));
    for (int r = 0; r < size_; ++r) {
      auto& part = parts[static_cast<std::size_t>(r)];
      if (r == root) {
        part.assign(bytes.begin(), bytes.end());
        continue;
      }
      std::uint64_t length = 0;
      check(MPI_Recv(&length, 1, MPI_UINT64_T, r, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
      part.resize(length);
      for (std::size_t at = 0; at < part.size(); at += kPiece)
        check(MPI_Recv(part.data() + at, static_cast<int>(std::min(kPiece, part.size() - at)), MPI_BYTE, r, 1,
                       MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    }
    return parts;
  }
  core::GatheredBytes all_gather(std::span<const std::byte> bytes) override {
    const auto ranks = static_cast<std::size_t>(size_);
    std::vector<std::uint64_t> lengths(ranks, 0);
    const std::uint64_t mine = bytes.size();
    check(MPI_Allgather(&mine, 1, MPI_UINT64_T, lengths.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD), "MPI_Allgather");
    core::GatheredBytes all;
    all.offsets.assign(ranks + 1, 0);
    for (std::size_t r = 0; r < ranks; ++r) all.offsets[r + 1] = all.offsets[r] + lengths[r];
    all.bytes.resize(all.offsets[ranks]);
    if (all.offsets[ranks] <= static_cast<std::size_t>(INT_MAX)) {
      std::vector<int> counts(ranks), displacements(ranks);
      for (std::size_t r = 0; r < ranks; ++r) {
        counts[r] = static_cast<int>(lengths[r]);
        displacements[r] = static_cast<int>(all.offsets[r]);
      }
      check(MPI_Allgatherv(bytes.data(), static_cast<int>(mine), MPI_BYTE, all.bytes.data(), counts.data(),
                           displacements.data(), MPI_BYTE, MPI_COMM_WORLD), "MPI_Allgatherv");
      return all;
    }
    // Beyond int displacements: each rank's part broadcast from it, in pieces.
    std::copy(bytes.begin(), bytes.end(), all.bytes.begin() + static_cast<std::ptrdiff_t>(all.offsets[static_cast<std::size_t>(rank_)]));
    for (int r = 0; r < size_; ++r) {
      const auto i = static_cast<std::size_t>(r);
      broadcast(std::span(all.bytes).subspan(all.offsets[i], lengths[i]), r);
    }
    return all;
  }

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace

struct Session::State {
  WorldCollective world;
};

bool launched_by_starter() noexcept {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

Session::Session(int& argc, char**& argv) {
  if (!launched_by_starter()) return;
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  state_ = std::make_unique<State>();
}

Session::~Session() {
  if (!state_) return;
  state_.reset();
  MPI_Finalize();
}

core::Collective& Session::world() noexcept {
  return state_ ? static_cast<core::Collective&>(state_->world) : core::single_process();
}

void Session::abort(int code) noexcept {
  if (state_) MPI_Abort(MPI_COMM_WORLD, code);
}

}  // namespace centrist::tools::mpi
