# CLI tests: run the built `centrist` executable on generated datasets.
centrist_add_test_suite(centrist_tools_tests
  codebook_cli_test.cpp
  encode_cli_test.cpp
  visualize_cli_test.cpp
  train_predict_cli_test.cpp
  experiment_cli_test.cpp
  cv_cli_test.cpp
  bench_cli_test.cpp
  hik_linear_cli_test.cpp
  isa_cli_test.cpp
  streaming_cli_test.cpp
  protocol_cli_test.cpp
  LIBS centrist::codebook centrist::pipeline)
add_dependencies(centrist_tools_tests centrist)
# Reliability: bad inputs, interrupts and failing output locations,
# determinism, through the CLI.
centrist_add_test_suite(centrist_reliability_tests
  bad_input_cli_test.cpp
  determinism_cli_test.cpp
  fault_tolerance_cli_test.cpp
  LIBS centrist::codebook centrist::pipeline)
add_dependencies(centrist_reliability_tests centrist)

# The commands under mpirun with 2 and 3 ranks against one process
# (CENTRIST_MPI only: tools/mpi).
if(CENTRIST_MPI)
  centrist_add_test_suite(centrist_mpi_tests mpi_cli_test.cpp)
  add_dependencies(centrist_mpi_tests centrist)
  target_compile_definitions(centrist_mpi_tests PRIVATE CENTRIST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
