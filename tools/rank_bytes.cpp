#include "tools/rank_bytes.hpp"

namespace centrist::tools {

void put_failures(ByteWriter& w, const std::vector<core::ImageFailure>& failures, std::size_t offset) {
  w.put<std::uint64_t>(failures.size());
  for (const auto& f : failures) {
    w.put<std::uint64_t>(f.index + offset);
    w.put_string(f.message);
    w.put_string(f.problem);
  }
}

void get_failures(ByteReader& r, std::vector<core::ImageFailure>& out) {
  const auto n = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n; ++i) {
    core::ImageFailure f;
    f.index = r.get<std::uint64_t>();
    f.message = r.get_string();
    f.problem = r.get_string();
    out.push_back(std::move(f));
  }
}

}  // namespace centrist::tools
