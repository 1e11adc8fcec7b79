// What MPI_Init costs a process that no starter launched (Open MPI's
// singleton initialisation): with INIT=1 in the environment the program
// initialises and finalises MPI, without it it only starts and exits.
// tools/mpi/session.hpp initialises MPI only when launched by mpirun or
// srun because of this cost. Built and timed by mpi_scaling.sh (mpicxx, hyperfine).
#include <mpi.h>

#include <cstdlib>

int main(int argc, char** argv) {
  if (std::getenv("INIT") != nullptr) {
    MPI_Init(&argc, &argv);
    MPI_Finalize();
  }
  return 0;
}
