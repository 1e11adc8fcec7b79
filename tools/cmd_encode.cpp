// `centrist encode`: the bag-of-words feature vectors (spatial pyramid of
// codeword histograms) of every image of a dataset, written with their
// labels and image paths (docs/formats.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <span>
#include <stdexcept>

#include "centrist_version.hpp"
#include "classifiers/pipeline/memory_plan.hpp"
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
  std::string memory_limit;  // empty: core::default_memory_limit()
  CommonOptions common;
};

codebook::FeatureTable feature_header(const EncodeOptions& o, const codebook::Codebook& book,
                                      const codebook::AssignOptions& assign, const std::filesystem::path& root,
                                      const std::vector<std::string>& class_names) {
  codebook::FeatureTable table;
  table.class_names = class_names;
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
  return table;
}

// Images per batch: a batch's packed descriptors and its rows take at most
// a quarter of the limit (beyond the program itself), at most 1024 images.
// @throws ResourceError before any work when not even one image fits.
std::size_t encode_batch_images(const codebook::Codebook& book, std::size_t dims, std::uint64_t limit) {
  const std::uint64_t per_image = pipeline::estimated_image_descriptor_bytes(book.resolution().side, book.dense_params()) +
                                  dims * sizeof(float) + 4096;
  pipeline::MemoryPlan plan;
  plan.items = {{"program", pipeline::kBaseMemory}, {"one image's descriptors and vector", 4 * per_image}};
  plan.require_within(limit, "encode", "encode at a smaller working resolution");
  return static_cast<std::size_t>(std::clamp<std::uint64_t>((limit - pipeline::kBaseMemory) / 4 / per_image, 1, 1024));
}

// Some of the files, described and encoded: rows in file order.
struct EncodedPart {
  codebook::RowMatrixXf features;
  std::vector<std::size_t> file_index;  // into all files
  std::vector<core::ImageFailure> failures;
};

// Files [first, end), described and encoded; steps go to `progress`.
EncodedPart encode_part(const std::vector<std::filesystem::path>& files, std::size_t first, std::size_t end,
                        const codebook::Codebook& book, const codebook::BowEncoder& encoder,
                        codebook::DescriptorCache& cache, Progress& progress) {
  const core::ImageParams image{book.resolution(), core::min_image_side(book.dense_params())};
  const core::Shard part{first, end};
  NestedProgress cancel_only(progress, false);
  codebook::DescribedSet described = cache.describe(shard_items(files, part), image, book.dense_params(), cancel_only);
  cache.clear_memory();
  EncodedPart out;
  NestedProgress steps(progress);
  out.features = encoder.encode_all(described.descriptors, steps);
  for (const std::size_t i : described.file_index) out.file_index.push_back(i + first);
  out.failures = std::move(described.failures);
  for (auto& f : out.failures) f.index += first;
  return out;
}

// Every rank's part on rank 0, in rank order (empty on the others). Rank 0
// keeps its own rows where they are and copies the others' from the
// received messages straight into the result: one fresh buffer per round
// besides the messages (each new page costs a fault).
EncodedPart gather_parts(core::Collective& world, EncodedPart mine) {
  if (!world.distributed()) return mine;
  ByteWriter w;
  if (world.rank() != 0) {
    w.put<std::uint64_t>(static_cast<std::uint64_t>(mine.features.cols()));
    w.put_vector(mine.file_index);
    w.raw(mine.features.data(), static_cast<std::size_t>(mine.features.size()) * sizeof(float));
    put_failures(w, mine.failures, 0);
    mine = EncodedPart();
  }
  const auto parts = world.gather(w.bytes(), 0);
  if (world.rank() != 0) return {};
  struct Received {
    std::vector<std::size_t> index;
    std::span<const std::byte> rows;
  };
  std::vector<Received> others;
  std::vector<core::ImageFailure> failures;
  Eigen::Index rows = mine.features.rows(), cols = rows > 0 ? mine.features.cols() : 0;
  for (std::size_t r = 1; r < parts.size(); ++r) {
    ByteReader in(parts[r]);
    const auto part_cols = static_cast<Eigen::Index>(in.get<std::uint64_t>());
    Received part;
    part.index = in.get_vector<std::size_t>();
    part.rows = in.view(part.index.size() * static_cast<std::size_t>(part_cols) * sizeof(float));
    get_failures(in, failures);
    if (!part.index.empty()) {
      if (cols == 0) cols = part_cols;
      if (part_cols != cols) throw std::logic_error("encode: ranks encoded vectors of different lengths");
    }
    rows += static_cast<Eigen::Index>(part.index.size());
    others.push_back(std::move(part));
  }
  EncodedPart all;
  all.features.resize(rows, cols);
  if (mine.features.rows() > 0) all.features.topRows(mine.features.rows()) = mine.features;
  all.file_index = std::move(mine.file_index);
  all.failures = std::move(mine.failures);
  Eigen::Index at = mine.features.rows();
  for (const Received& part : others) {
    if (!part.rows.empty()) std::memcpy(all.features.row(at).data(), part.rows.data(), part.rows.size());
    at += static_cast<Eigen::Index>(part.index.size());
    all.file_index.insert(all.file_index.end(), part.index.begin(), part.index.end());
  }
  all.failures.insert(all.failures.end(), failures.begin(), failures.end());
  return all;
}

// The encoding in bounded memory over the ranks: each round takes the next
// `batch` x size files and gives each rank an equal block of them
// (core::shard_of), so the blocks gathered in rank order are the next files
// in order, and rank 0 appends them to `writer` (rank 0 only): the bytes of
// one process, with each rank holding at most one batch at a time. Equal
// blocks, not whole batches: the last round's files are shared too.
// Returns the images that could not be used (rank 0; indices into files).
std::vector<core::ImageFailure> encode_in_batches(const EncodeOptions& o, const codebook::Codebook& book,
                                                  const codebook::BowEncoder& encoder,
                                                  const std::vector<std::filesystem::path>& files,
                                                  const std::vector<int>& labels, std::size_t batch,
                                                  codebook::FeatureFileWriter* writer, core::Collective& world,
                                                  Progress& progress) {
  codebook::DescriptorCache cache =
      o.cache.empty() ? codebook::DescriptorCache() : codebook::DescriptorCache(o.cache, false);
  const auto size = static_cast<std::size_t>(world.size());
  const std::size_t per_round = batch * size;
  std::vector<core::ImageFailure> failures;
  std::optional<ProgressTask> task;  // begun in a stage: an interrupt there stops every rank
  core::run_stage(world, [&] { task.emplace(progress, "encoding images", files.size()); });
  for (std::size_t begin = 0; begin < files.size(); begin += per_round) {
    const std::size_t in_round = std::min(per_round, files.size() - begin);
    const core::Shard block = core::shard_of(in_round, world);
    const std::size_t first = begin + block.begin, end = begin + block.end;
    EncodedPart mine;
    core::run_stage(world, [&] { mine = encode_part(files, first, end, book, encoder, cache, progress); });
    EncodedPart part = gather_parts(world, std::move(mine));
    core::run_stage(world, [&] {
      if (writer == nullptr) return;  // not rank 0
      // The other ranks' images of the round, as steps of rank 0's bar.
      task->advance(in_round - block.size());
      std::vector<std::string> paths;
      std::vector<int> row_labels;
      for (const std::size_t i : part.file_index) {
        paths.push_back(files[i].string());
        row_labels.push_back(labels[i]);
      }
      writer->append(part.features, paths, row_labels);
      failures.insert(failures.end(), part.failures.begin(), part.failures.end());
    });
  }
  return failures;
}

// The same batch size on every rank: rank 0's (the limit may differ per machine).
std::size_t agreed_batch(core::Collective& world, std::size_t batch) {
  std::uint64_t value = batch;
  world.broadcast(std::as_writable_bytes(std::span(&value, 1)), 0);
  return static_cast<std::size_t>(value);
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
  std::size_t batch = 0;
  std::uint64_t limit = 0;
  core::run_stage(world, [&] {
    book = codebook::Codebook::load(o.codebook);
    root = resolve_data_dir(o.data);
    scanned = core::scan_dataset(root);
    limit = memory_limit_from(o.memory_limit);
    batch = encode_batch_images(*book, codebook::BowEncoder(*book, o.bow, assign).dimension(), limit);
  });
  batch = agreed_batch(world, batch);
  const codebook::BowEncoder encoder(*book, o.bow, assign);
  const core::Dataset& data = *scanned;
  // Named members, not a structured binding: clang before 16 cannot capture bindings in lambdas.
  const LimitedFiles limited = limited_files(data, o.limit);
  const std::vector<std::filesystem::path>& files = limited.files;
  const std::vector<int>& labels = limited.labels;
  // Every rank gets a share of the images even when they would all fit in one batch.
  const auto ranks = static_cast<std::size_t>(world.size());
  batch = std::min(batch, std::max<std::size_t>(1, (files.size() + ranks - 1) / ranks));

  const auto start = std::chrono::steady_clock::now();
  std::optional<codebook::FeatureFileWriter> writer;
  core::run_stage(world, [&] {
    // The rows stay in memory up to a quarter of the limit (beside the batch's quarter).
    if (world.rank() == 0)
      writer.emplace(o.out, format, feature_header(o, *book, assign, root, data.class_names), encoder.dimension(),
                     std::filesystem::path(), (limit - pipeline::kBaseMemory) / 4);
  });
  const std::vector<core::ImageFailure> failures = encode_in_batches(
      o, *book, encoder, files, labels, batch, writer ? &*writer : nullptr, world, progress);
  core::run_stage(world, [&] {
    if (writer) writer->finish();
  });
  if (world.rank() != 0) return 0;  // rank 0 reports for the job
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t images = writer->rows();
  std::printf("encoded %zu images (%zu classes) into %zu-dimensional vectors in %.2f s (%.0f images/s, decode included)\n",
              images, data.class_names.size(), encoder.dimension(), seconds, seconds > 0 ? images / seconds : 0.0);
  std::printf("wrote %s (%s)%s\n", o.out.c_str(), codebook::to_string(format).c_str(),
              format == codebook::FeatureFormat::npy
                  ? (" and " + codebook::npy_labels_path(o.out).string()).c_str()
                  : "");
  for (const auto& f : failures) std::fprintf(stderr, "centrist: skipped %s\n", f.message.c_str());
  return failures.empty() ? 0 : 3;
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
  add_memory_limit_option(*cmd, o->memory_limit);
  add_common_options(*cmd, o->common);
  cmd->callback([o, &world] {
    const int code = run_encode(*o, world);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace centrist::tools
