#include "kernels/hik_tables.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "kernels/isa_kernels.hpp"

namespace centrist::kernels {
namespace {

constexpr int kBins = 256;
// Bin ranges built as separate tasks (fixed, and integer sums: the result
// does not depend on the threads).
constexpr int kBinChunks = 8;

}  // namespace

HikCountTables::HikCountTables(int values_per_bin, int outputs)
    : values_(values_per_bin), outputs_(outputs), blocks_((outputs + kBlock - 1) / kBlock) {
  if (values_per_bin < 1 || values_per_bin > 65536 || outputs < 1)
    throw std::invalid_argument("HikCountTables: need 1 <= values_per_bin <= 65536 and outputs >= 1, got " +
                                std::to_string(values_per_bin) + " and " + std::to_string(outputs));
  counts_.assign(block_size() * static_cast<std::size_t>(blocks_), 0);
  table_.assign(counts_.size(), 0);
  self_.assign(static_cast<std::size_t>(padded_outputs()), 0);
}

void HikCountTables::add(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int output,
                         std::uint32_t times) {
  std::uint32_t* c = counts_.data() + block_size() * static_cast<std::size_t>(output / kBlock) + output % kBlock;
  for (int t = 0; t < nnz; ++t) c[row(bins[t], values[t])] += times;
}

void HikCountTables::remove(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int output) {
  std::uint32_t* c = counts_.data() + block_size() * static_cast<std::size_t>(output / kBlock) + output % kBlock;
  for (int t = 0; t < nnz; ++t) --c[row(bins[t], values[t])];
}

void HikCountTables::clear_counts() { std::fill(counts_.begin(), counts_.end(), 0u); }

void HikCountTables::build() {
  if (counts_dropped_) throw std::logic_error("HikCountTables::build: the counts were dropped");
  const detail::IsaKernels& k = detail::isa_kernels();
  std::vector<std::uint64_t> partial(static_cast<std::size_t>(blocks_) * kBinChunks * kBlock, 0);
  tbb::parallel_for(0, blocks_ * kBinChunks, [&](int task) {
    const int block = task / kBinChunks, chunk = task % kBinChunks;
    const int d0 = chunk * kBins / kBinChunks, d1 = (chunk + 1) * kBins / kBinChunks;
    const std::size_t offset = block_size() * static_cast<std::size_t>(block);
    k.tables_from_counts(counts_.data() + offset, values_, d0, d1, table_.data() + offset);
    k.self_sums(counts_.data() + offset, table_.data() + offset, values_, d0, d1,
                partial.data() + static_cast<std::size_t>(task) * kBlock);
  });
  std::fill(self_.begin(), self_.end(), 0u);
  for (int task = 0; task < blocks_ * kBinChunks; ++task)
    for (int l = 0; l < kBlock; ++l)
      self_[static_cast<std::size_t>(task / kBinChunks * kBlock + l)] +=
          partial[static_cast<std::size_t>(task) * kBlock + static_cast<std::size_t>(l)];
}

void HikCountTables::drop_counts() {
  std::vector<std::uint32_t>().swap(counts_);
  counts_dropped_ = true;
}

std::uint32_t HikCountTables::entry(int bin, int value, int output) const noexcept {
  return block_table(output / kBlock)[row(bin, value) + static_cast<std::size_t>(output % kBlock)];
}

void HikCountTables::sums(const std::uint8_t* bins, const std::uint16_t* values, int nnz,
                          std::uint32_t* out) const noexcept {
  const detail::IsaKernels& k = detail::isa_kernels();
  for (int b = 0; b < blocks_; ++b) k.table_sums_block(bins, values, nnz, block_table(b), values_, out + b * kBlock);
}

void HikCountTables::block_sums(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int block,
                                std::uint32_t* out) const noexcept {
  detail::isa_kernels().table_sums_block(bins, values, nnz, block_table(block), values_, out);
}

std::uint64_t HikCountTables::sum(const std::uint8_t* bins, const std::uint16_t* values, int nnz,
                                  int output) const noexcept {
  const std::uint32_t* t = block_table(output / kBlock) + output % kBlock;
  std::uint64_t a = 0;
  for (int i = 0; i < nnz; ++i) a += t[row(bins[i], values[i])];
  return a;
}

void HikCountTables::nearest(const SparseQueries& q, const double* c, const double* inv, double* best,
                             int* best_index) const {
  std::fill(best, best + q.count, std::numeric_limits<double>::infinity());
  std::fill(best_index, best_index + q.count, -1);
  const detail::IsaKernels& k = detail::isa_kernels();
  for (int b = 0; b < blocks_; ++b)
    k.nearest_block(q.bins, q.values, q.offsets, q.count, block_table(b), values_, c + b * kBlock, inv + b * kBlock,
                    b * kBlock, best, best_index);
}

std::size_t HikCountTables::memory_bytes() const noexcept {
  return (counts_.capacity() + table_.capacity()) * sizeof(std::uint32_t) + self_.capacity() * sizeof(std::uint64_t);
}

}  // namespace centrist::kernels
