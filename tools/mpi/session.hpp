// The process's place in a parallel job: started by `mpirun` or Slurm's
// `srun` (their environment says so), the `centrist` program joins the MPI
// job and its commands split their work over the ranks; started alone, it
// is one process, exactly as without MPI. The one MPI_Init / MPI_Finalize
// of the program is this object's lifetime (one per process, in main).
//
// Built without MPI (CENTRIST_MPI=OFF), Session is always one process.
//
// Cost: MPI_Init only when launched by a starter. Without one, Open MPI's
// singleton initialisation starts its runtime first, about a second per
// command on the project machine (benchmarks/mpi/singleton_init.cpp,
// benchmarks/README.md "MPI"); not launched, the program pays nothing.
#pragma once

#include <memory>

#include "core/collective.hpp"

namespace centrist::tools::mpi {

/// Whether the environment shows that a starter (mpirun, srun) launched
/// this process as a rank of a job (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_RANK).
bool launched_by_starter() noexcept;

class Session {
 public:
  /// Joins the job when launched by a starter (MPI_Init_thread, funneled).
  /// @throws std::runtime_error when MPI cannot be initialised.
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// The job's collective (single_process() when not in a job).
  core::Collective& world() noexcept;

  /// Ends every rank of the job at once (MPI_Abort), the last resort for a
  /// rank that cannot agree with the others any more; one process: returns.
  void abort(int code) noexcept;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace centrist::tools::mpi
