centrist_add_test_suite(centrist_codebook_tests
  codebook_test.cpp
  codebook_test_data.cpp
  kmeans_known_answer_test.cpp
  kmeans_test.cpp
  LIBS centrist::codebook)
centrist_add_isa_runs(centrist_codebook_tests centrist_kernels)

# Bag-of-words encoding, descriptor cache, codeword maps, feature files.
centrist_add_test_suite(centrist_encoding_tests
  bow_encoder_test.cpp
  bow_pyramid_test.cpp
  cache_packed_descriptors_test.cpp
  cache_sample_patches_test.cpp
  codeword_map_test.cpp
  descriptor_cache_test.cpp
  descriptor_store_test.cpp
  feature_file_test.cpp
  LIBS centrist::codebook)
