# CLI tests: run the built `centrist` executable on generated datasets.
centrist_add_test_suite(centrist_tools_tests
  codebook_cli_test.cpp
  LIBS centrist::codebook)
add_dependencies(centrist_tools_tests centrist)
