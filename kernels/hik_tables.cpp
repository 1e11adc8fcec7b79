#include "kernels/hik_tables.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "kernels/isa_kernels.hpp"

namespace centrist::kernels {
namespace {

constexpr int kBins = 256;
// Bin ranges built as separate tasks (fixed, and integer sums: the result
// does not depend on the threads).
constexpr int kBinChunks = 16;

}  // namespace

HikCountTables::HikCountTables(int values_per_bin, int outputs, bool with_counts)
    : values_(values_per_bin), outputs_(outputs), blocks_((outputs + kBlock - 1) / kBlock), counts_dropped_(!with_counts) {
  if (values_per_bin < 1 || values_per_bin > 65536 || outputs < 1)
    throw std::invalid_argument("HikCountTables: need 1 <= values_per_bin <= 65536 and outputs >= 1, got " +
                                std::to_string(values_per_bin) + " and " + std::to_string(outputs));
  const std::size_t entries = kBins * static_cast<std::size_t>(values_) * static_cast<std::size_t>(padded_outputs());
  if (with_counts) counts_.assign(entries, 0u);
  table_.assign(entries, 0u);
  self_.assign(static_cast<std::size_t>(padded_outputs()), 0);
}

HikCountTables::HikCountTables(int values_per_bin, int outputs) : HikCountTables(values_per_bin, outputs, true) {}

void HikCountTables::sum_partial_self_sums(const std::vector<std::uint64_t>& partial) {
  const auto mpad = static_cast<std::size_t>(padded_outputs());
  std::fill(self_.begin(), self_.end(), 0u);
  for (std::size_t chunk = 0; chunk < kBinChunks; ++chunk)
    for (std::size_t m = 0; m < mpad; ++m) self_[m] += partial[chunk * mpad + m];
}

HikCountTables HikCountTables::from_sparse_counts(int values_per_bin, int outputs, const std::uint64_t* offsets,
                                                  const std::uint8_t* bins, const std::uint16_t* values,
                                                  const std::uint32_t* counts) {
  HikCountTables t(values_per_bin, outputs, false);
  for (int m = 0; m < outputs; ++m) {
    for (std::uint64_t e = offsets[m]; e < offsets[m + 1]; ++e) {
      if (e > offsets[m] && bins[e] < bins[e - 1])
        throw std::invalid_argument("HikCountTables: entries of output " + std::to_string(m) + " are not sorted by bin");
      if (values[e] < 1 || values[e] >= values_per_bin)
        throw std::invalid_argument("HikCountTables: value " + std::to_string(values[e]) + " of output " +
                                    std::to_string(m) + " is outside 1.." + std::to_string(values_per_bin - 1));
    }
  }
  const auto V = static_cast<std::size_t>(values_per_bin);
  const auto mpad = static_cast<std::size_t>(t.padded_outputs());
  const detail::IsaKernels& k = detail::isa_kernels();
  std::vector<std::uint64_t> partial(kBinChunks * mpad, 0);
  tbb::parallel_for(0, kBinChunks, [&](int chunk) {
    const int d0 = chunk * kBins / kBinChunks, d1 = (chunk + 1) * kBins / kBinChunks;
    // One bin's dense counts at a time (V x mpad: stays in cache), each
    // output's entries consumed in bin order from its first bin >= d0.
    std::vector<std::uint64_t> next(static_cast<std::size_t>(outputs));
    for (int m = 0; m < outputs; ++m)
      next[static_cast<std::size_t>(m)] = static_cast<std::uint64_t>(
          std::lower_bound(bins + offsets[m], bins + offsets[m + 1], static_cast<std::uint8_t>(d0)) - bins);
    std::vector<std::uint32_t> bin_counts(V * mpad);
    for (int d = d0; d < d1; ++d) {
      std::fill(bin_counts.begin(), bin_counts.end(), 0u);
      for (int m = 0; m < outputs; ++m) {
        std::uint64_t& e = next[static_cast<std::size_t>(m)];
        for (; e < offsets[m + 1] && bins[e] == d; ++e) bin_counts[values[e] * mpad + static_cast<std::size_t>(m)] += counts[e];
      }
      std::uint32_t* table = t.table_.data() + static_cast<std::size_t>(d) * V * mpad;
      k.tables_from_counts(bin_counts.data(), values_per_bin, t.padded_outputs(), 0, 1, table);
      k.self_sums(bin_counts.data(), table, values_per_bin, t.padded_outputs(), 0, 1,
                  partial.data() + static_cast<std::size_t>(chunk) * mpad);
    }
  });
  t.sum_partial_self_sums(partial);
  return t;
}

void HikCountTables::add(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int output,
                         std::uint32_t times) {
  std::uint32_t* c = counts_.data() + output;
  for (int t = 0; t < nnz; ++t) c[row(bins[t], values[t])] += times;
}

void HikCountTables::remove(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int output) {
  std::uint32_t* c = counts_.data() + output;
  for (int t = 0; t < nnz; ++t) --c[row(bins[t], values[t])];
}

void HikCountTables::clear_counts() { std::fill(counts_.begin(), counts_.end(), 0u); }

void HikCountTables::build() {
  if (counts_dropped_) throw std::logic_error("HikCountTables::build: the counts were dropped");
  const detail::IsaKernels& k = detail::isa_kernels();
  const auto mpad = static_cast<std::size_t>(padded_outputs());
  std::vector<std::uint64_t> partial(kBinChunks * mpad, 0);
  tbb::parallel_for(0, kBinChunks, [&](int chunk) {
    const int d0 = chunk * kBins / kBinChunks, d1 = (chunk + 1) * kBins / kBinChunks;
    k.tables_from_counts(counts_.data(), values_, padded_outputs(), d0, d1, table_.data());
    k.self_sums(counts_.data(), table_.data(), values_, padded_outputs(), d0, d1,
                partial.data() + static_cast<std::size_t>(chunk) * mpad);
  });
  sum_partial_self_sums(partial);
}

detail::HikTableView HikCountTables::view() const noexcept {
  return {table_.data(), values_, padded_outputs()};
}

void HikCountTables::drop_counts() {
  core::LargeVector<std::uint32_t>().swap(counts_);
  counts_dropped_ = true;
}

std::uint32_t HikCountTables::entry(int bin, int value, int output) const noexcept {
  return table_[row(bin, value) + static_cast<std::size_t>(output)];
}

void HikCountTables::sums(const std::uint8_t* bins, const std::uint16_t* values, int nnz,
                          std::uint32_t* out) const noexcept {
  detail::isa_kernels().table_sums({bins, values, nnz}, view(), out);
}

void HikCountTables::block_sums(const SparseQuery* queries, std::size_t n, int block,
                                std::uint32_t* out) const noexcept {
  detail::isa_kernels().table_sums_block(queries, n, view(), block, out);
}

std::uint64_t HikCountTables::sum(const std::uint8_t* bins, const std::uint16_t* values, int nnz,
                                  int output) const noexcept {
  const std::uint32_t* t = table_.data() + output;
  std::uint64_t a = 0;
  for (int i = 0; i < nnz; ++i) a += t[row(bins[i], values[i])];
  return a;
}

void HikCountTables::nearest(const SparseQuery* queries, std::size_t n, const double* c, const double* inv,
                             double* best, int* best_index) const {
  std::vector<std::uint32_t> scratch(static_cast<std::size_t>(padded_outputs()));
  detail::isa_kernels().nearest_table(queries, n, view(), c, inv, outputs_, scratch.data(), best, best_index);
}

std::size_t HikCountTables::memory_bytes() const noexcept {
  return (counts_.capacity() + table_.capacity()) * sizeof(std::uint32_t) + self_.capacity() * sizeof(std::uint64_t);
}

}  // namespace centrist::kernels
