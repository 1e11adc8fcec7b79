# CLI tests: run the built `centrist` executable on generated datasets.
centrist_add_test_suite(centrist_tools_tests
  codebook_cli_test.cpp
  encode_cli_test.cpp      # helper C
  visualize_cli_test.cpp   # helper C
  train_predict_cli_test.cpp  # helper F
  experiment_cli_test.cpp     # helper F
  LIBS centrist::codebook centrist::model)
add_dependencies(centrist_tools_tests centrist)