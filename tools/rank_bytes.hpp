// Helpers of the commands that gather their ranks' results on rank 0.
#pragma once

#include <cstddef>
#include <vector>

#include "core/byte_packing.hpp"
#include "core/collective.hpp"

namespace centrist::tools {

using core::ByteReader;
using core::ByteWriter;

using core::get_failures;
using core::put_failures;

/// The items of a shard of `all`.
template <class T>
std::vector<T> shard_items(const std::vector<T>& all, const core::Shard& s) {
  return std::vector<T>(all.begin() + static_cast<std::ptrdiff_t>(s.begin), all.begin() + static_cast<std::ptrdiff_t>(s.end));
}

}  // namespace centrist::tools
