// Feature files: the encoded vectors of a dataset with their labels and
// image paths, written by `centrist encode` and read back by the training
// tools or by other programs. Three formats (docs/formats.md has the byte
// layouts):
//  - binary (.cfeat, the default): magic "CNTRFEAT", a version, metadata,
//    class names, per-row label and path, the float32 matrix aligned to 64
//    bytes, and a CRC-32 of everything; fastest to read and checked.
//  - csv: "# key=value" metadata lines, a header row
//    path,label,class,f0,...,f{D-1}, then one image per row (floats in the
//    shortest form that reads back to the same float).
//  - npy: the matrix as a NumPy .npy file (version 1.0, '<f4', C order,
//    shape (rows, dims)) plus `<stem>.labels.csv` beside it
//    (index,label,class,path, with the same "# key=value" lines).
//
//   FeatureTable t;  t.features = encoder.encode_all(set);  t.labels = ...;
//   write_features("train.cfeat", t, FeatureFormat::binary);   // atomic
//   FeatureTable back = read_features("train.cfeat");          // format sniffed
//
// Cost: O(rows x dims) to write or read; binary reads at memory speed plus
// the CRC (about 1 GB/s), CSV is ~10x slower and ~2.5x larger.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "codebook/feature_matrix.hpp"
#include "core/large_pages.hpp"
#include "core/spill_file.hpp"

namespace centrist::codebook {

enum class FeatureFormat { binary, csv, npy };
std::string to_string(FeatureFormat format);
/// @throws std::invalid_argument for a name other than binary, csv, npy.
FeatureFormat feature_format_from_string(std::string_view name);
/// By extension: .csv -> csv, .npy -> npy, anything else -> nullopt.
std::optional<FeatureFormat> feature_format_from_extension(const std::filesystem::path& file);

/// Version written into binary files (and the CSV/npy metadata).
inline constexpr std::uint32_t kFeatureFileVersion = 1;

struct FeatureTable {
  std::vector<std::string> class_names;  ///< label -> name
  std::vector<std::string> paths;        ///< one per row
  std::vector<int> labels;               ///< one per row, in [0, classes) or -1 (unknown)
  RowMatrixXf features;                  ///< rows x dims
  /// Free-form provenance, e.g. {"encoder","bow"}, {"words","200"},
  /// {"levels","2"}; keys are [A-Za-z0-9_.-]+, values have no newline.
  std::vector<std::pair<std::string, std::string>> metadata;

  std::size_t rows() const noexcept { return static_cast<std::size_t>(features.rows()); }
  std::size_t dims() const noexcept { return static_cast<std::size_t>(features.cols()); }
  /// The value of `key`, or nullopt.
  std::optional<std::string> meta(std::string_view key) const;
  /// @throws std::invalid_argument when sizes disagree, a label is out of
  ///         range, or a metadata entry / class name / path cannot be stored.
  void validate() const;
  /// validate() for `rows` rows whatever `features` holds (streamed writing).
  void validate_rows(std::size_t rows) const;
};

/// Writes `table` atomically (npy: the .npy and then its labels file).
/// @throws std::invalid_argument for an invalid table; InputError naming the
///         file when it cannot be written.
void write_features(const std::filesystem::path& file, const FeatureTable& table, FeatureFormat format);

/// Writes a feature file batch by batch, for datasets whose matrix does not
/// fit in memory: the rows are kept in memory up to `memory_budget` bytes,
/// and beyond it all go to an anonymous spill file (core/spill_file.hpp,
/// made at the first row over the budget); finish() writes the file
/// atomically, reading them back a chunk at a time. Below the budget no
/// temporary file is written, so a full disk shows at the output file
/// itself. The bytes are exactly write_features' for the same rows. Memory:
/// the paths and labels (~100 bytes per row), the rows up to the budget and
/// one chunk of 1024 rows; disk beyond the budget: rows x dims x 4 bytes.
///
///   FeatureFileWriter out("all.cfeat", FeatureFormat::binary, header, encoder.dimension());
///   for (batch ...) out.append(rows, paths, labels);
///   out.finish();   // without it (an exception), the target is not touched
class FeatureFileWriter {
 public:
  /// `header`: class names and metadata (no rows); spill folder empty: the
  /// system's temporary folder.
  /// @throws std::invalid_argument for an invalid header.
  FeatureFileWriter(std::filesystem::path file, FeatureFormat format, FeatureTable header, std::size_t dims,
                    const std::filesystem::path& spill_directory = {}, std::uint64_t memory_budget = 64ull << 20);
  ~FeatureFileWriter();
  /// @throws std::invalid_argument when the sizes disagree; InputError when
  ///         the spill file cannot be made or the disk is full.
  void append(const RowMatrixXf& rows, const std::vector<std::string>& paths, const std::vector<int>& labels);
  /// @throws std::invalid_argument for an invalid label or path; InputError naming the file.
  void finish();
  std::size_t rows() const noexcept { return table_.paths.size(); }
  /// Whether the rows went to a spill file (more than the budget).
  bool spilled() const noexcept { return rows_ != nullptr; }

 private:
  std::filesystem::path file_;
  FeatureFormat format_;
  FeatureTable table_;  ///< header, paths and labels; no features
  std::size_t dims_;
  std::filesystem::path spill_directory_;
  std::uint64_t memory_budget_;
  core::LargeVector<float> memory_;        ///< the rows while within the budget (huge pages: they fill fresh memory)
  std::unique_ptr<core::SpillFile> rows_;  ///< every row, once over the budget
  bool finished_ = false;
};

/// Reads a file written by write_features; the format is recognised from
/// its first bytes (binary magic, npy magic, otherwise CSV).
/// @throws InputError naming the file when it is missing, truncated,
///         corrupt (CRC), of a newer version, or malformed (with the line).
FeatureTable read_features(const std::filesystem::path& file);

/// The labels file that goes with an .npy features file: `<stem>.labels.csv`.
std::filesystem::path npy_labels_path(const std::filesystem::path& npy_file);

}  // namespace centrist::codebook
