# centrist::classifiers: SMO and dual coordinate descent solvers, multi-class
# SVMs (HIK with fast prediction, any kernel, linear, HIK feature map +
# linear), 1-NN, feature scaling, metrics, the AnyClassifier holder.
# The pipeline that joins encoders and classifiers (the deployable Model) is
# in pipeline/.
centrist_library(classifiers
  any_classifier.cpp
  classifier.cpp
  classifier_choice.cpp
  cross_validation.cpp
  dual_coordinate_descent.cpp
  feature_scaler.cpp
  hik_feature_map.cpp
  hik_linear_solver.cpp
  hik_linear_svm.cpp
  hik_postings.cpp
  hik_svm.cpp
  kernel_rows.cpp
  kernel_svm.cpp
  linear_svm.cpp
  metrics.cpp
  paired_comparison.cpp
  multiclass.cpp
  probability.cpp
  nearest_neighbor.cpp
  smo_solver.cpp
  task_classifier.cpp
)
# Its lane loops are compiled again for AVX2 / AVX-512 (core/simd.hpp); no
# FMA contraction, so every version gives the same bits.
set_source_files_properties(hik_linear_solver.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(centrist_classifiers PUBLIC centrist::kernels centrist::core)

add_subdirectory(pipeline)
