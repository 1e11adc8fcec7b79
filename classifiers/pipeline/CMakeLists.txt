# centrist::pipeline: the application layer over the libraries: the
# deployable Model (encoder + classifier + class names), the training
# pipeline, the experiment protocol and the per-stage benchmark behind
# `centrist bench`. It joins codebook/ and core/ encoders with classifiers/.
centrist_library(pipeline
  bow_features.cpp
  experiment.cpp
  experiment_configs.cpp
  experiment_exchange.cpp
  feature_rows.cpp
  loaded_images.cpp
  memory_plan.cpp
  protocol.cpp
  selection.cpp
  selection_cv.cpp
  model.cpp
  pact_features.cpp
  stage_bench.cpp
  train_model.cpp
  train_params.cpp
)
target_link_libraries(centrist_pipeline PUBLIC centrist::classifiers centrist::codebook centrist::core PRIVATE TBB::tbb)
