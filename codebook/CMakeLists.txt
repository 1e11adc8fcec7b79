# centrist::codebook: patch preprocessing, k-means (Euclidean and HIK),
# codebooks and nearest-codeword assignment; encoders (helper C) append
# their sources below.
add_library(centrist_codebook
  assign_kernels.cpp
  codebook.cpp
  patch_set.cpp
)
add_library(centrist::codebook ALIAS centrist_codebook)
target_link_libraries(centrist_codebook PUBLIC centrist::core PRIVATE Flann::Flann)
centrist_target_defaults(centrist_codebook)
