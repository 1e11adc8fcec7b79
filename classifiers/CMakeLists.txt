# centrist::classifiers: SMO and dual coordinate descent solvers, multi-class
# SVMs (HIK with fast prediction, any kernel, linear, HIK feature map +
# linear), 1-NN, feature scaling, metrics, the AnyClassifier holder.
# The pipeline that joins encoders and classifiers (the deployable Model) is
# in pipeline/.
add_library(centrist_classifiers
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
)
add_library(centrist::classifiers ALIAS centrist_classifiers)
# Its lane loops are compiled again for AVX2 / AVX-512 (core/simd.hpp); no
# FMA contraction, so every version gives the same bits.
set_source_files_properties(hik_linear_solver.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(centrist_classifiers PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/centrist>)
target_link_libraries(centrist_classifiers PUBLIC centrist::kernels centrist::core)
centrist_target_defaults(centrist_classifiers)

add_subdirectory(pipeline)
