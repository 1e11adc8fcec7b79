# centrist::mpi: the program's place in an MPI job (session.hpp) and the
# core::Collective on MPI_COMM_WORLD. Linked by the `centrist` program only;
# without CENTRIST_MPI the same interface is one process.
if(CENTRIST_MPI)
  add_library(centrist_mpi STATIC session_mpi.cpp)
  target_link_libraries(centrist_mpi PUBLIC centrist::core PRIVATE MPI::MPI_CXX)
else()
  add_library(centrist_mpi STATIC session_single.cpp)
  target_link_libraries(centrist_mpi PUBLIC centrist::core)
endif()
add_library(centrist::mpi ALIAS centrist_mpi)
centrist_target_defaults(centrist_mpi)
