// Session of a build without MPI: always one process.
#include "tools/mpi/session.hpp"

namespace centrist::tools::mpi {

struct Session::State {};

bool launched_by_starter() noexcept { return false; }

Session::Session(int&, char**&) {}
Session::~Session() = default;
core::Collective& Session::world() noexcept { return core::single_process(); }
void Session::abort(int) noexcept {}

}  // namespace centrist::tools::mpi
