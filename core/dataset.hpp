// Datasets laid out as one folder per class (the 15-scene layout):
//
//   root/<class name>/<image files>
//
// Class names are the folder names in byte order; images inside a class are
// sorted by file name, so indices do not depend on directory order.
//
//   Dataset data = scan_dataset("../shared/datasets/scene15");
//   Split split = random_split(data, 100, seed);    // SPEC 5 protocol
//   for (std::size_t i : split.train) use(data.images[i].path, data.images[i].label);
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace centrist::core {

struct LabeledImage {
  std::filesystem::path path;
  int label = 0;
};

struct Dataset {
  std::filesystem::path root;
  std::vector<std::string> class_names;  ///< label -> name
  std::vector<LabeledImage> images;      ///< grouped by class, sorted by file name
  /// Number of images of each class.
  std::vector<std::size_t> class_counts() const;
};

/// True for the file extensions treated as images (case-insensitive): jpg,
/// jpeg, png, bmp, pgm, ppm, pbm, pnm, tif, tiff, webp.
bool has_image_extension(const std::filesystem::path& file);

/// Scans a class-per-folder dataset. Hidden entries and files without an
/// image extension are ignored.
/// @throws InputError when root is missing or not a folder, holds no class
///         folder, a class folder holds no image, or a folder is unreadable.
Dataset scan_dataset(const std::filesystem::path& root);

struct Split {
  std::vector<std::size_t> train;  ///< indices into Dataset::images, ascending
  std::vector<std::size_t> test;   ///< the rest, ascending
};

/// Draws `train_per_class` training images per class uniformly at random
/// (the rest are test images): the same seed gives the same split on every
/// machine. Each class has its own random stream derived from seed.
/// @throws std::invalid_argument when a class has no more than
///         train_per_class images (it would have nothing to test on).
Split random_split(const Dataset& data, std::size_t train_per_class, std::uint64_t seed);

/// A split listed in a text file, one image per line: `train <class>/<file>`
/// or `test <class>/<file>` (paths relative to data.root, '/' separated;
/// blank lines and lines starting with '#' are skipped), as the fixed
/// 15-scene split of ../shared/datasets/scene15-fixed-split.txt. Images of
/// the dataset the file does not list belong to neither side.
/// @throws InputError naming the file and line for an unreadable file, a
///         malformed line, an image the dataset does not have, or one listed twice.
Split read_split_file(const Dataset& data, const std::filesystem::path& file);

/// The first `per_class` images (by file name) of each class, ascending:
/// PACT trains its PCA on these (SPEC 3). Classes with fewer give all theirs.
std::vector<std::size_t> first_per_class(const Dataset& data, std::size_t per_class);

}  // namespace centrist::core
