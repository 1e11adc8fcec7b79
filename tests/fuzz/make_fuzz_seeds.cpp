// Writes the seed corpora of the fuzz targets: small valid images in several
// formats, and (when the model library is built) small valid model files.
// Usage: make_fuzz_seeds <image-corpus-dir> [<model-corpus-dir>]
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.hpp"
#include "core/random.hpp"

#ifdef CENTRIST_HAVE_MODEL
#include "fuzz_model_seeds.hpp"
#endif

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds <image-corpus-dir> [<model-corpus-dir>]\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path images = argv[1];
  fs::create_directories(images);
  centrist::core::Rng rng(1);
  const struct { int w, h; const char* ext; } shapes[] = {{18, 18, ".png"}, {40, 25, ".jpg"}, {64, 48, ".bmp"},
                                                           {33, 20, ".pgm"}, {17, 30, ".png"}, {50, 50, ".tiff"}};
  int n = 0;
  for (const auto& s : shapes) {
    cv::Mat1b img(s.h, s.w);
    for (auto& p : img) p = static_cast<unsigned char>(rng.below(256));
    std::vector<unsigned char> bytes;
    cv::imencode(s.ext, img, bytes);
    centrist::core::write_file_atomically(images / ("seed" + std::to_string(n++) + s.ext),
                                          std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  }
#ifdef CENTRIST_HAVE_MODEL
  if (argc > 2) write_model_seeds(argv[2]);
#endif
  return 0;
}
