# The deployable Model, the training pipeline and the experiment protocol (centrist::pipeline).
centrist_add_test_suite(centrist_pipeline_tests
  model_test.cpp
  pact_experiment_test.cpp
  train_model_test.cpp
  classifier_choice_test.cpp
  streaming_test.cpp
  protocol_test.cpp
  LIBS centrist::pipeline)
