// `centrist encode`: the bag-of-words feature vectors (spatial pyramid of
// codeword histograms) of every image of a dataset, written with their
// labels and image paths (docs/formats.md).
#include <chrono>
#include <cstdio>
#include <optional>

#include "centrist_version.hpp"
#include "codebook/bow_encoder.hpp"
#include "codebook/descriptor_cache.hpp"
#include "codebook/feature_file.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/rank_bytes.hpp"
#include "tools/terminal_progress.hpp"

namespace centrist::tools {
namespace {

struct EncodeOptions {
  std::string codebook;
  std::string data;
  std::string out;
  std::string format;  // empty: from the extension of --out, else binary
  codebook::BowParams bow;
  std::string normalization = codebook::to_string(codebook::BowParams{}.normalization);
  std::string weighting = codebook::to_string(codebook::BowParams{}.weighting);
  std::string assign = "exact";
  std::string cache;
  std::size_t limit = 0;
  CommonOptions common;
};

// This rank's shard of the files, described and encoded.
struct EncodedShard {
  codebook::RowMatrixXf features;
  std::vector<std::size_t> file_index;  // into all files
  std::vector<core::ImageFailure> failures;
};

// Rank 0: the features file and the summary.
int write_encoded(const EncodeOptions& o, const codebook::Codebook& book, const codebook::AssignOptions& assign,
                  const std::filesystem::path& root, const core::Dataset& data,
                  const std::vector<std::filesystem::path>& files, const std::vector<int>& labels,
                  const EncodedShard& described, codebook::FeatureFormat format, double seconds) {
  codebook::FeatureTable table;
  table.features = described.features;
  table.class_names = data.class_names;
  for (const std::size_t i : described.file_index) {
    table.paths.push_back(files[i].string());
    table.labels.push_back(labels[i]);
  }
  table.metadata = {
      {"encoder", "bow"},
      {"centrist_version", CENTRIST_VERSION_STRING},
      {"codebook", o.codebook},
      {"words", std::to_string(book.size())},
      {"kernel", codebook::to_string(book.kernel())},
      {"patch_normalization", codebook::to_string(book.patch_params().normalization)},
      {"patch_size", std::to_string(book.dense_params().patch_size)},
      {"step", std::to_string(book.dense_params().step)},
      {"levels", std::to_string(o.bow.levels)},
      {"normalization", codebook::to_string(o.bow.normalization)},
      {"weighting", codebook::to_string(o.bow.weighting)},
      {"assign", codebook::to_string(assign.method)},
      {"data", root.string()},
  };
  codebook::write_features(o.out, table, format);

  const std::size_t images = table.rows();
  std::printf("encoded %zu images (%zu classes) into %zu-dimensional vectors in %.2f s (%.0f images/s, decode included)\n",
              images, data.class_names.size(), table.dims(), seconds, seconds > 0 ? images / seconds : 0.0);
  std::printf("wrote %s (%s)%s\n", o.out.c_str(), codebook::to_string(format).c_str(),
              format == codebook::FeatureFormat::npy
                  ? (" and " + codebook::npy_labels_path(o.out).string()).c_str()
                  : "");
  for (const auto& f : described.failures) std::fprintf(stderr, "centrist: skipped %s\n", f.message.c_str());
  return described.failures.empty() ? 0 : 3;
}


EncodedShard encode_shard(const std::vector<std::filesystem::path>& files, const core::Shard& shard,
                          const codebook::Codebook& book, const codebook::BowEncoder& encoder, const std::string& cache_dir,
                          Progress& progress) {
  codebook::DescriptorCache cache = cache_dir.empty() ? codebook::DescriptorCache() : codebook::DescriptorCache(cache_dir, false);
  const core::ImageParams image{book.resolution(), core::min_image_side(book.dense_params())};
  codebook::DescribedSet described = cache.describe(shard_items(files, shard), image, book.dense_params(), progress);
  EncodedShard out;
  out.features = encoder.encode_all(described.descriptors, progress);
  for (const std::size_t i : described.file_index) out.file_index.push_back(i + shard.begin);
  out.failures = std::move(described.failures);
  for (auto& f : out.failures) f.index += shard.begin;
  return out;
}

// Every rank's shard on rank 0, in rank order: the rows one process makes.
EncodedShard gather_shards(core::Collective& world, EncodedShard mine) {
  if (!world.distributed()) return mine;
  ByteWriter w;
  w.put<std::uint64_t>(static_cast<std::uint64_t>(mine.features.cols()));
  w.put_vector(mine.file_index);
  w.raw(mine.features.data(), static_cast<std::size_t>(mine.features.size()) * sizeof(float));
  put_failures(w, mine.failures, 0);
  mine = EncodedShard();
  const auto parts = world.gather(w.bytes(), 0);
  EncodedShard all;
  std::vector<codebook::RowMatrixXf> blocks;
  std::size_t rows = 0, cols = 0;
  for (const auto& part : parts) {
    ByteReader r(part);
    cols = r.get<std::uint64_t>();
    const auto index = r.get_vector<std::size_t>();
    all.file_index.insert(all.file_index.end(), index.begin(), index.end());
    blocks.emplace_back(static_cast<Eigen::Index>(index.size()), static_cast<Eigen::Index>(cols));
    r.raw(blocks.back().data(), index.size() * cols * sizeof(float));
    rows += index.size();
    get_failures(r, all.failures);
  }
  all.features.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  Eigen::Index at = 0;
  for (const auto& b : blocks) {
    if (b.rows() > 0) all.features.middleRows(at, b.rows()) = b;
    at += b.rows();
  }
  return all;
}

int run_encode(EncodeOptions o, core::Collective& world) {
  ThreadLimit threads(o.common.threads);
  TerminalProgress progress(o.common.quiet || world.rank() != 0);
  o.bow.normalization = codebook::bow_normalization_from_string(o.normalization);
  o.bow.weighting = codebook::level_weighting_from_string(o.weighting);
  codebook::AssignOptions assign;
  assign.method = codebook::assign_method_from_string(o.assign);
  const codebook::FeatureFormat format =
      !o.format.empty() ? codebook::feature_format_from_string(o.format)
                        : codebook::feature_format_from_extension(o.out).value_or(codebook::FeatureFormat::binary);

  std::optional<codebook::Codebook> book;
  std::optional<core::Dataset> scanned;
  std::filesystem::path root;
  core::run_stage(world, [&] {
    book = codebook::Codebook::load(o.codebook);
    root = resolve_data_dir(o.data);
    scanned = core::scan_dataset(root);
  });
  const codebook::BowEncoder encoder(*book, o.bow, assign);
  const core::Dataset& data = *scanned;
  std::vector<std::filesystem::path> files;
  std::vector<int> labels;
  std::vector<std::size_t> taken(data.class_names.size(), 0);
  for (const auto& image : data.images) {
    auto& n = taken[static_cast<std::size_t>(image.label)];
    if (o.limit != 0 && n >= o.limit) continue;
    files.push_back(image.path);
    labels.push_back(image.label);
    ++n;
  }

  const auto start = std::chrono::steady_clock::now();
  EncodedShard mine;
  core::run_stage(world, [&] { mine = encode_shard(files, core::shard_of(files.size(), world), *book, encoder, o.cache, progress); });
  const EncodedShard described = gather_shards(world, std::move(mine));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int code = 0;
  core::run_stage(world, [&] {
    if (world.rank() == 0) code = write_encoded(o, *book, assign, root, data, files, labels, described, format, seconds);
  });
  return code;
}

}  // namespace

void add_encode_command(CLI::App& app, core::Collective& world) {
  auto o = std::make_shared<EncodeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "encode", "encode every image of a dataset as a spatial pyramid of codeword histograms (bag of visual words)");
  cmd->add_option("--codebook", o->codebook, "codebook file (from `centrist codebook`)")->required();
  cmd->add_option("--data", o->data, "dataset folder, one sub-folder per class (default ../shared/datasets/scene15)");
  cmd->add_option("--out", o->out, "features file to write (atomically)")->required();
  cmd->add_option("--format", o->format,
                  "binary (.cfeat, default), csv, or npy (+ <stem>.labels.csv); default from the --out extension")
      ->check(CLI::IsMember({"binary", "csv", "npy"}));
  cmd->add_option("--levels", o->bow.levels, "spatial pyramid levels (2: 31 blocks)")->capture_default_str()->check(CLI::Range(0, 4));
  cmd->add_option("--normalization", o->normalization,
                  "L1 normalisation: none, block (each block), level (each level), global (whole vector)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "block", "level", "global"}));
  cmd->add_option("--weighting", o->weighting, "level weights: uniform, spm (Lazebnik et al. 2006), power2 (1/2^(L-l))")
      ->capture_default_str()
      ->check(CLI::IsMember({"uniform", "spm", "power2"}));
  cmd->add_option("--assign", o->assign, "nearest-codeword search: exact or flann (approximate)")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "flann"}));
  cmd->add_option("--cache", o->cache, "folder of the descriptor cache (reused across runs; default: none)");
  cmd->add_option("--limit", o->limit, "at most this many images per class (0: all)")->capture_default_str();
  add_common_options(*cmd, o->common);
  cmd->callback([o, &world] {
    const int code = run_encode(*o, world);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace centrist::tools
