#include "core/dataset.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "core/errors.hpp"
#include "core/random.hpp"

namespace centrist::core {
namespace fs = std::filesystem;

std::vector<std::size_t> Dataset::class_counts() const {
  std::vector<std::size_t> counts(class_names.size(), 0);
  for (const auto& image : images) ++counts.at(static_cast<std::size_t>(image.label));
  return counts;
}

bool has_image_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* const known[] = {".jpg", ".jpeg", ".png", ".bmp", ".pgm", ".ppm",
                                      ".pbm", ".pnm",  ".tif", ".tiff", ".webp"};
  return std::find(std::begin(known), std::end(known), ext) != std::end(known);
}

namespace {

bool hidden(const fs::path& p) {
  const std::string name = p.filename().string();
  return !name.empty() && name.front() == '.';
}

std::vector<fs::path> sorted_entries(const fs::path& folder) {
  std::vector<fs::path> entries;
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) throw InputError(folder, "cannot read folder (" + ec.message() + ")");
  for (const auto& entry : it) {
    if (!hidden(entry.path())) entries.push_back(entry.path());
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

}  // namespace

Dataset scan_dataset(const fs::path& root) {
  std::error_code ec;
  if (!fs::exists(root, ec)) throw InputError(root, "dataset folder does not exist");
  if (!fs::is_directory(root, ec)) throw InputError(root, "dataset path is not a folder");
  Dataset data;
  data.root = root;
  for (const fs::path& class_dir : sorted_entries(root)) {
    if (!fs::is_directory(class_dir, ec)) continue;
    std::vector<fs::path> files;
    for (const fs::path& file : sorted_entries(class_dir)) {
      if (has_image_extension(file) && !fs::is_directory(file, ec)) files.push_back(file);
    }
    if (files.empty()) throw InputError(class_dir, "class folder holds no image files");
    const int label = static_cast<int>(data.class_names.size());
    data.class_names.push_back(class_dir.filename().string());
    for (auto& file : files) data.images.push_back({std::move(file), label});
  }
  if (data.class_names.empty()) {
    throw InputError(root, "no class folders found (expected one sub-folder of images per class)");
  }
  return data;
}

Split random_split(const Dataset& data, std::size_t train_per_class, std::uint64_t seed) {
  std::vector<std::vector<std::size_t>> per_class(data.class_names.size());
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    per_class[static_cast<std::size_t>(data.images[i].label)].push_back(i);
  }
  Split split;
  for (std::size_t c = 0; c < per_class.size(); ++c) {
    auto& members = per_class[c];
    if (members.size() <= train_per_class) {
      throw std::invalid_argument("random_split: class '" + data.class_names[c] + "' has " +
                                  std::to_string(members.size()) + " images, needs more than " +
                                  std::to_string(train_per_class) + " (train-per-class) to leave test images");
    }
    Rng rng(derive_seed(seed, c));
    rng.shuffle(members);
    split.train.insert(split.train.end(), members.begin(), members.begin() + static_cast<long>(train_per_class));
    split.test.insert(split.test.end(), members.begin() + static_cast<long>(train_per_class), members.end());
  }
  std::sort(split.train.begin(), split.train.end());
  std::sort(split.test.begin(), split.test.end());
  return split;
}

Split read_split_file(const Dataset& data, const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot open the split file");
  std::map<std::string, std::size_t> index;  // "class/file" -> image
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    const auto& im = data.images[i];
    index[data.class_names[static_cast<std::size_t>(im.label)] + "/" + im.path.filename().string()] = i;
  }
  Split split;
  std::vector<bool> listed(data.images.size(), false);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.find(' ');
    const std::string side = line.substr(0, space);
    const std::string name = space == std::string::npos ? std::string() : line.substr(space + 1);
    const std::string where = "line " + std::to_string(number) + ": ";
    if ((side != "train" && side != "test") || name.empty()) {
      throw InputError(file, where + "expected 'train <class>/<file>' or 'test <class>/<file>', got '" + line + "'");
    }
    const auto it = index.find(name);
    if (it == index.end()) throw InputError(file, where + "'" + name + "' is not an image of " + data.root.string());
    if (listed[it->second]) throw InputError(file, where + "'" + name + "' is listed twice");
    listed[it->second] = true;
    (side == "train" ? split.train : split.test).push_back(it->second);
  }
  if (in.bad()) throw InputError(file, "read error");
  std::sort(split.train.begin(), split.train.end());
  std::sort(split.test.begin(), split.test.end());
  return split;
}

std::vector<std::size_t> first_per_class(const Dataset& data, std::size_t per_class) {
  std::vector<std::size_t> taken(data.class_names.size(), 0);
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    auto& n = taken[static_cast<std::size_t>(data.images[i].label)];
    if (n < per_class) {
      out.push_back(i);
      ++n;
    }
  }
  return out;
}

}  // namespace centrist::core
