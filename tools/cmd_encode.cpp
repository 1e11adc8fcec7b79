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

#include <tbb/global_control.h>

#include "centrist_version.hpp"
#include "classifiers/pipeline/memory_plan.hpp"
#include "codebook/bow_encoder.hpp"
#include "codebook/descriptor_cache.hpp"
#include "codebook/feature_file.hpp"
#include "core/clock.hpp"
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
// a quarter of the limit (beyond the program itself), and at most 8 images
// per thread (at least 64): small batches keep reusing the memory of the
// last one, where each fresh page costs a fault (benchmarks/README.md, "MPI").
// The batch size does not change the output.
// @throws ResourceError before any work when not even one image fits.
std::size_t encode_batch_images(const codebook::Codebook& book, std::size_t dims, std::uint64_t limit) {
  const std::uint64_t per_image = pipeline::estimated_image_descriptor_bytes(book.resolution().side, book.dense_params()) +
                                  dims * sizeof(float) + 4096;
  pipeline::MemoryPlan plan;
  plan.items = {{"program", pipeline::kBaseMemory}, {"one image's descriptors and vector", 4 * per_image}};
  plan.require_within(limit, "encode", "encode at a smaller working resolution");
  const std::uint64_t threads = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  const std::uint64_t cap = std::clamp<std::uint64_t>(8 * threads, 64, 1024);
  return static_cast<std::size_t>(std::clamp<std::uint64_t>((limit - pipeline::kBaseMemory) / 4 / per_image, 1, cap));
}

// Some of the files, described and encoded: rows in file order.
struct EncodedPart {
  codebook::RowMatrixXf features;
  std::vector<std::size_t> file_index;  // into all files
  std::vector<core::ImageFailure> failures;
};

// The files at `indices` (ascending), described and encoded; steps go to `progress`.
EncodedPart encode_part(const std::vector<std::filesystem::path>& files, const std::vector<std::size_t>& indices,
                        const codebook::Codebook& book, const codebook::BowEncoder& encoder,
                        codebook::DescriptorCache& cache, Progress& progress) {
  const core::ImageParams image{book.resolution(), core::min_image_side(book.dense_params())};
  std::vector<std::filesystem::path> items;
  for (const std::size_t i : indices) items.push_back(files[i]);
  NestedProgress cancel_only(progress, false);
  codebook::DescribedSet described = cache.describe(items, image, book.dense_params(), cancel_only);
  cache.clear_memory();
  EncodedPart out;
  NestedProgress steps(progress);
  out.features = encoder.encode_all(described.descriptors, steps);
  for (const std::size_t k : described.file_index) out.file_index.push_back(indices[k]);
  out.failures = std::move(described.failures);
  for (auto& f : out.failures) f.index = indices[f.index];
  return out;
}

// Every rank's part on rank 0 (empty on the others), rows in file order:
// the parts interleave (encode_in_batches deals a round's images in turn),
// so rank 0 merges them by file index, copying each row once, its own from
// where they are and the others' straight from the received messages.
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
  struct Source {
    std::vector<std::size_t> index;  // ascending
    const std::byte* rows;
    std::size_t next = 0;
  };
  std::vector<Source> sources;
  sources.push_back({std::move(mine.file_index), reinterpret_cast<const std::byte*>(mine.features.data())});
  EncodedPart all;
  all.failures = std::move(mine.failures);
  Eigen::Index rows = mine.features.rows(), cols = rows > 0 ? mine.features.cols() : 0;
  for (std::size_t r = 1; r < parts.size(); ++r) {
    ByteReader in(parts[r]);
    const auto part_cols = static_cast<Eigen::Index>(in.get<std::uint64_t>());
    Source part{in.get_vector<std::size_t>(), nullptr};
    part.rows = in.view(part.index.size() * static_cast<std::size_t>(part_cols) * sizeof(float)).data();
    get_failures(in, all.failures);
    if (!part.index.empty()) {
      if (cols == 0) cols = part_cols;
      if (part_cols != cols) throw std::logic_error("encode: ranks encoded vectors of different lengths");
    }
    rows += static_cast<Eigen::Index>(part.index.size());
    sources.push_back(std::move(part));
  }
  all.features.resize(rows, cols);
  all.file_index.reserve(static_cast<std::size_t>(rows));
  const std::size_t row_bytes = static_cast<std::size_t>(cols) * sizeof(float);
  for (Eigen::Index out = 0; out < rows; ++out) {
    Source* first = nullptr;
    for (Source& s : sources)
      if (s.next < s.index.size() && (first == nullptr || s.index[s.next] < first->index[first->next])) first = &s;
    std::memcpy(all.features.row(out).data(), first->rows + first->next * row_bytes, row_bytes);
    all.file_index.push_back(first->index[first->next++]);
  }
  std::stable_sort(all.failures.begin(), all.failures.end(),
                   [](const core::ImageFailure& a, const core::ImageFailure& b) { return a.index < b.index; });
  return all;
}

// The encoding in bounded memory over the ranks: each round takes the next
// `batch` x size files and deals them in turn (rank r: the round's files
// r, r + size, ...), so that every rank gets as many images of each class
// (image sizes differ by class, and so does the work), and rank 0 merges
// the round's rows in file order and appends
// them to `writer` (rank 0 only): the bytes of one process, with each rank
// holding at most one batch at a time. The last, shorter round is dealt too.
// Returns the images that could not be used (rank 0; indices into files).
std::vector<core::ImageFailure> encode_in_batches(const EncodeOptions& o, const codebook::Codebook& book,
                                                  const codebook::BowEncoder& encoder,
                                                  const std::vector<std::filesystem::path>& files,
                                                  const std::vector<int>& labels, std::size_t batch,
                                                  codebook::FeatureFileWriter* writer, core::Collective& world,
                                                  Progress& progress) {
  codebook::DescriptorCache cache =
      o.cache.empty() ? codebook::DescriptorCache() : codebook::DescriptorCache(o.cache, false);
  const auto size = static_cast<std::size_t>(world.size()), rank = static_cast<std::size_t>(world.rank());
  const std::size_t per_round = batch * size;
  std::vector<core::ImageFailure> failures;
  std::optional<ProgressTask> task;  // begun in a stage: an interrupt there stops every rank
  core::run_stage(world, [&] { task.emplace(progress, "encoding images", files.size()); });
  for (std::size_t begin = 0; begin < files.size(); begin += per_round) {
    const std::size_t end = std::min(files.size(), begin + per_round);
    std::vector<std::size_t> dealt;
    for (std::size_t i = begin + rank; i < end; i += size) dealt.push_back(i);
    EncodedPart mine;
    core::run_stage(world, [&] { mine = encode_part(files, dealt, book, encoder, cache, progress); });
    EncodedPart part = gather_parts(world, std::move(mine));
    core::run_stage(world, [&] {
      if (writer == nullptr) return;  // not rank 0
      // The other ranks' images of the round, as steps of rank 0's bar.
      task->advance(end - begin - dealt.size());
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
  const double seconds = core::seconds_since(start);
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
  add_data_option(*cmd, o->data);
  cmd->add_option("--out", o->out, "features file to write (atomically)")->required();
  cmd->add_option("--format", o->format,
                  "binary (.cfeat, default), csv, or npy (+ <stem>.labels.csv); default from the --out extension")
      ->check(CLI::IsMember({"binary", "csv", "npy"}));
  cmd->add_option("--levels", o->bow.levels, "spatial pyramid levels (2: 31 blocks)")->capture_default_str()->check(CLI::Range(0, 4));
  cmd->add_option("--normalization", o->normalization,
                  "L1 normalisation: none, block (each block), level (each level), global (whole vector)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "block", "level", "global"}));
  cmd->add_option("--weighting", o->weighting, "level weights: uniform, spm (Lazebnik et al. 2006), power2 (1/2^(L-l)), libhik (2^l, the authors' code)")
      ->capture_default_str()
      ->check(CLI::IsMember({"uniform", "spm", "power2", "libhik"}));
  cmd->add_option("--assign", o->assign, "nearest-codeword search: exact or flann (approximate)")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "flann"}));
  cmd->add_option("--cache", o->cache, "folder of the descriptor cache (reused across runs; default: none)");
  cmd->add_option("--limit", o->limit, "at most this many images per class (0: all)")->capture_default_str();
  add_memory_limit_option(*cmd, o->memory_limit);
  add_common_options(*cmd, o->common);
  set_command_run(*cmd, [o, &world] { return run_encode(*o, world); });
}

}  // namespace centrist::tools
