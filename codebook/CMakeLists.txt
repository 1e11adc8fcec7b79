# centrist::codebook: patch preprocessing, k-means (Euclidean and HIK),
# codebooks and nearest-codeword assignment, then the encoders.
centrist_library(codebook
  assign_engine.cpp
  codebook.cpp
  kmeans.cpp
  kmeans_lloyd.cpp
  kmeans_spaces.cpp
  patch_set.cpp
  train_codebook.cpp
)
target_link_libraries(centrist_codebook PUBLIC centrist::core centrist::kernels PRIVATE Flann::Flann)

# Bag-of-words encoding, descriptor cache, codeword maps, feature files.
target_sources(centrist_codebook PRIVATE
  bow_encoder.cpp
  bow_pyramid.cpp
  cache_packed_descriptors.cpp
  cache_sample_patches.cpp
  codeword_map.cpp
  codeword_map_render.cpp
  descriptor_cache.cpp
  descriptor_store.cpp
  feature_file.cpp
)
