// Ranks of a parallel job as threads of one process: run_on_ranks(n, f)
// calls f(world) on n threads, each with its own core::Collective over
// shared memory, so the distributed algorithms (k-means partial sums, the
// label exchange, the empty-cluster repair) are tested in every build, MPI
// or not, and under the sanitizers.
//
// A rank that throws leaves the job: the others' next collective throws
// "another rank left the job" instead of waiting for it; run_on_ranks
// rethrows the exception of the rank that left first.
#pragma once

#include <functional>

#include "core/collective.hpp"

namespace centrist::testing {

void run_on_ranks(int ranks, const std::function<void(core::Collective&)>& body);

}  // namespace centrist::testing
