# HIK SVM comparison against LIBSVM (precomputed kernel) and cv::ml::SVM
# (INTER); the peers are optional (rows skipped when absent).
set(_svm_libs centrist::classifiers centrist::codebook centrist::bench_compare centrist_synthetic_data)
if(CENTRIST_HAVE_LIBSVM)
  list(APPEND _svm_libs centrist_peer_libsvm)
endif()
if(CENTRIST_HAVE_OPENCV_ML)
  list(APPEND _svm_libs opencv_ml)
endif()
centrist_add_benchmark(bench_svm_compare bench_svm_compare.cpp LIBS ${_svm_libs})
target_compile_definitions(bench_svm_compare PRIVATE
  CENTRIST_HAVE_LIBSVM=$<BOOL:${CENTRIST_HAVE_LIBSVM}>
  CENTRIST_HAVE_OPENCV_ML=$<BOOL:${CENTRIST_HAVE_OPENCV_ML}>)

# The linear-time HIK classifier (hik-linear) against the exact HIK SVM on
# 15-scene bag-of-words features: cross-validation of its maps (the
# evidence of its defaults) and training / prediction time (issue 19).
centrist_add_benchmark(bench_hik_linear bench_hik_linear.cpp LIBS centrist::pipeline centrist::bench_compare)
