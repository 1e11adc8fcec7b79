# HIK SVM comparison against LIBSVM (precomputed kernel) and cv::ml::SVM
# (INTER); the peers are optional (rows skipped when absent).
set(_svm_libs centrist::classifiers centrist::codebook centrist::bench_compare)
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
