#include "core/progress.hpp"

namespace centrist {
namespace {

class NullProgress final : public Progress {
 public:
  void begin(std::string_view, std::size_t) override {}
  void advance(std::size_t) override {}
  void end(std::string_view) override {}
  void note(std::string_view) override {}
};

}  // namespace

Progress& no_progress() noexcept {
  // Stateless, so sharing one instance is not global mutable state.
  static NullProgress sink;
  return sink;
}

}  // namespace centrist
