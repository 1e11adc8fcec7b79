#include "kernels/sparse_dot.hpp"

#include "kernels/argmin.hpp"
#include "kernels/isa_kernels.hpp"

namespace centrist::kernels {

static_assert(kDotBlock == detail::kBlock);

void sparse_dot(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int mpad,
                float* out) noexcept {
  detail::isa_kernels().sparse_dot(bins, values, nnz, table, mpad, out);
}

void sparse_dot_block(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int mpad,
                      int block, float* out) noexcept {
  detail::isa_kernels().sparse_dot_block(bins, values, nnz, table, mpad, block, out);
}

void sparse_dot_many(const DotQueries& queries, const float* table, int blocks, float* out) noexcept {
  detail::isa_kernels().sparse_dot_many(queries, table, blocks, out);
}

double min_value(const double* v, int n) noexcept { return detail::isa_kernels().min_value(v, n); }

int nearest_scaled(const float* dots, const double* norms, const float* rounded, double scale, int n,
                   double* best) noexcept {
  return detail::isa_kernels().nearest_scaled(dots, norms, rounded, scale, n, best);
}

std::int32_t add_rows_min(std::uint32_t* d, const std::uint32_t* const* plus, int n_plus,
                          const std::uint32_t* const* minus, int n_minus, int mpad) noexcept {
  return detail::isa_kernels().apply_updates(d, plus, n_plus, minus, n_minus, mpad);
}

int count_at_most(const std::int32_t* d, int mpad, std::int32_t best, std::int32_t limit, int* first) noexcept {
  return detail::isa_kernels().count_at_most(d, mpad, best, limit, first);
}

}  // namespace centrist::kernels
