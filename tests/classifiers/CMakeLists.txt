# LIBSVM (libsvm-dev) is an optional peer: the agreement test skips with a
# message when it is absent.
find_path(CENTRIST_TEST_LIBSVM_INCLUDE_DIR NAMES libsvm/svm.h svm.h)
find_library(CENTRIST_TEST_LIBSVM_LIBRARY svm)

centrist_add_test_suite(centrist_classifiers_tests
  classifier_choice_test.cpp
  cross_validation_test.cpp
  feature_scaler_test.cpp
  hik_feature_map_test.cpp
  hik_linear_svm_test.cpp
  hik_svm_test.cpp
  kernel_svm_test.cpp
  libsvm_agreement_test.cpp
  linear_svm_test.cpp
  memory_limit_test.cpp
  metrics_test.cpp
  multiclass_test.cpp
  nearest_neighbor_test.cpp
  paired_comparison_test.cpp
  probability_test.cpp
  serialization_test.cpp
  smo_solver_test.cpp
  LIBS centrist::classifiers centrist_synthetic_data)
if(CENTRIST_TEST_LIBSVM_INCLUDE_DIR AND CENTRIST_TEST_LIBSVM_LIBRARY)
  target_include_directories(centrist_classifiers_tests SYSTEM PRIVATE ${CENTRIST_TEST_LIBSVM_INCLUDE_DIR})
  target_link_libraries(centrist_classifiers_tests PRIVATE ${CENTRIST_TEST_LIBSVM_LIBRARY})
  target_compile_definitions(centrist_classifiers_tests PRIVATE CENTRIST_HAVE_LIBSVM=1)
else()
  message(STATUS "LIBSVM not found: the LIBSVM agreement test is skipped (apt-get install libsvm-dev)")
  target_compile_definitions(centrist_classifiers_tests PRIVATE CENTRIST_HAVE_LIBSVM=0)
endif()

add_subdirectory(pipeline)
