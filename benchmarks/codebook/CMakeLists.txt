# Codebook benchmarks: k-means against cv::kmeans and
# VLFeat (bench_kmeans_compare), nearest-codeword assignment exact / FLANN /
# brute force / Eigen GEMM (bench_assign, Google Benchmark).
add_library(centrist_bench_codebook_data STATIC bench_data.cpp)
target_link_libraries(centrist_bench_codebook_data PUBLIC centrist::codebook centrist::bench_compare)
centrist_target_defaults(centrist_bench_codebook_data)

set(_kmeans_peers)
if(CENTRIST_HAVE_VLFEAT)
  set(_kmeans_peers centrist_peer_vlfeat)
endif()
centrist_add_benchmark(bench_kmeans_compare bench_kmeans_compare.cpp
  LIBS centrist_bench_codebook_data ${_kmeans_peers})
if(CENTRIST_HAVE_VLFEAT)
  target_compile_definitions(bench_kmeans_compare PRIVATE CENTRIST_HAVE_VLFEAT)
endif()

centrist_add_benchmark(bench_assign bench_assign.cpp LIBS centrist_bench_codebook_data Flann::Flann)

# Bag-of-words encoding and codeword maps against a straightforward pipeline
# and cv::BOWImgDescriptorExtractor .
centrist_add_benchmark(bench_encode_compare bench_encode_compare.cpp LIBS centrist::codebook centrist::bench_compare)
if(TARGET opencv_features2d)
  target_link_libraries(bench_encode_compare PRIVATE opencv_features2d)
  target_compile_definitions(bench_encode_compare PRIVATE CENTRIST_HAVE_FEATURES2D)
endif()
