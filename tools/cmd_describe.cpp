// `centrist describe`: dense CENTRIST descriptors of a dataset and their
// statistics — the quickest check that images load and descriptors look sane.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>

#include <nlohmann/json.hpp>

#include "classifiers/pipeline/memory_plan.hpp"
#include "core/clock.hpp"
#include "core/dataset.hpp"
#include "core/describe.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/rank_bytes.hpp"
#include "tools/terminal_progress.hpp"

namespace centrist::tools {
namespace {

struct DescribeOptions {
  std::string data;
  core::DenseParams dense;
  std::size_t limit = 0;
  std::string format = "table";
  std::string image_size = "auto";
  std::string memory_limit;  // empty: core::default_memory_limit()
  CommonOptions common;
};

// Statistics per class: images, patches, summed sizes, nearly uniform
// patches (pixel variance < 5, the libHIK threshold), and the CT value
// counts overall; integers, so the batches' and the ranks' partial counts
// add up exactly.
struct DescribeCounts {
  explicit DescribeCounts(std::size_t classes) : images(classes), patches(classes), flat(classes), width(classes), height(classes), bins(256) {}
  std::vector<std::uint64_t> images, patches, flat, width, height, bins;
  std::vector<core::ImageFailure> failures;
  void add(const core::BatchDescriptors& batch, const std::vector<int>& labels, std::size_t first);
  void combine(core::Collective& world);
};

void DescribeCounts::add(const core::BatchDescriptors& batch, const std::vector<int>& labels, std::size_t first) {
  for (std::size_t i = 0; i < batch.images.size(); ++i) {
    const auto& d = batch.images[i];
    if (d.count() == 0) continue;
    const auto c = static_cast<std::size_t>(labels[first + i]);
    ++images[c];
    patches[c] += d.count();
    width[c] += static_cast<std::uint64_t>(d.image_width);
    height[c] += static_cast<std::uint64_t>(d.image_height);
    flat[c] += static_cast<std::size_t>(std::count_if(d.variances.begin(), d.variances.end(), [](float v) { return v < 5.0f; }));
    for (std::size_t p = 0; p < d.count(); ++p)
      for (int b = 0; b < 256; ++b) bins[static_cast<std::size_t>(b)] += d.row(p)[b];
  }
  for (const auto& f : batch.failures) failures.push_back({f.index + first, f.message, f.problem});
}

void DescribeCounts::combine(core::Collective& world) {
  if (!world.distributed()) return;
  for (auto* v : {&images, &patches, &flat, &width, &height, &bins}) world.sum(*v);
  ByteWriter w;
  put_failures(w, failures, 0);
  failures.clear();
  for (const auto& part : world.gather(w.bytes(), 0)) {
    ByteReader r(part);
    get_failures(r, failures);
  }
}

// Images per batch: one batch of full descriptors (512 bytes per patch)
// in a quarter of the limit, at most 256 images; a limit below one image is
// an error before any work.
std::size_t describe_batch_images(const core::ImageParams& image, const core::DenseParams& dense, std::uint64_t limit) {
  const std::uint64_t per_image =
      pipeline::estimated_image_descriptor_bytes(image.resolution.side, dense) / 155 * 524 + 4096;
  pipeline::MemoryPlan plan;
  plan.items = {{"program", pipeline::kBaseMemory}, {"one image's dense descriptors", 4 * per_image}};
  plan.require_within(limit, "describe", "describe at a smaller working resolution (--image-size)");
  return static_cast<std::size_t>(std::clamp<std::uint64_t>((limit - pipeline::kBaseMemory) / 4 / per_image, 1, 256));
}

// This rank's shard of the files, described a batch at a time into `counts`
// (one task on the progress output, advancing per image).
void describe_in_batches(const std::vector<std::filesystem::path>& files, const std::vector<int>& labels,
                         const core::Shard& shard, const core::ImageParams& image, const core::DenseParams& dense,
                         std::size_t batch, DescribeCounts& counts, Progress& progress) {
  ProgressTask task(progress, "describing images", shard.size());
  NestedProgress steps(progress);
  for (std::size_t first = shard.begin; first < shard.end; first += batch) {
    const core::Shard part{first, std::min(shard.end, first + batch)};
    counts.add(core::describe_files(shard_items(files, part), image, dense, steps), labels, first);
  }
}

void print_describe(const DescribeOptions& o, const std::filesystem::path& root,
                    const std::vector<std::string>& class_names, const DescribeCounts& counts, double seconds) {
  const auto& images = counts.images;
  const auto& patches = counts.patches;
  const auto& flat = counts.flat;
  const auto& bins = counts.bins;
  std::vector<double> width(counts.width.begin(), counts.width.end()), height(counts.height.begin(), counts.height.end());
  const std::size_t classes = class_names.size();
  const std::size_t total_images = std::accumulate(images.begin(), images.end(), std::size_t{0});
  const std::size_t total_patches = std::accumulate(patches.begin(), patches.end(), std::size_t{0});
  std::vector<int> order(256);
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + 5, order.end(), [&](int a, int b) { return bins[static_cast<std::size_t>(a)] > bins[static_cast<std::size_t>(b)]; });
  const std::uint64_t all_bins = std::accumulate(bins.begin(), bins.end(), std::uint64_t{0});

  if (o.format == "json") {
    nlohmann::json j;
    j["data"] = root.string();
    j["patch_size"] = o.dense.patch_size;
    j["step"] = o.dense.step;
    j["images"] = total_images;
    j["patches"] = total_patches;
    j["failures"] = nlohmann::json::array();
    for (const auto& f : counts.failures) j["failures"].push_back(f.message);
    j["seconds"] = seconds;
    j["images_per_second"] = total_images / seconds;
    for (std::size_t c = 0; c < classes; ++c) {
      j["classes"].push_back({{"name", class_names[c]}, {"images", images[c]}, {"patches", patches[c]},
                              {"mean_width", images[c] ? width[c] / images[c] : 0.0},
                              {"mean_height", images[c] ? height[c] / images[c] : 0.0},
                              {"uniform_patch_fraction", patches[c] ? double(flat[c]) / patches[c] : 0.0}});
    }
    for (int k = 0; k < 5; ++k) j["top_ct_values"].push_back({{"value", order[static_cast<std::size_t>(k)]}, {"share", double(bins[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])]) / all_bins}});
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("dataset %s: %zu classes, %zu images, %zu patches (%dx%d every %d px)\n", root.string().c_str(), classes,
                total_images, total_patches, o.dense.patch_size, o.dense.patch_size, o.dense.step);
    std::printf("%-16s %7s %9s %12s %9s\n", "class", "images", "patches", "mean size", "uniform");
    for (std::size_t c = 0; c < classes; ++c) {
      std::printf("%-16s %7zu %9zu %5.0f x %-5.0f %8.1f%%\n", class_names[c].c_str(), images[c], patches[c],
                  images[c] ? width[c] / images[c] : 0.0, images[c] ? height[c] / images[c] : 0.0,
                  patches[c] ? 100.0 * flat[c] / patches[c] : 0.0);
    }
    std::printf("most frequent CT values:");
    for (int k = 0; k < 5; ++k) std::printf(" %d (%.1f%%)", order[static_cast<std::size_t>(k)], 100.0 * bins[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] / all_bins);
    std::printf("\ndescribed %zu images in %.2f s (%.0f images/s, decode included)\n", total_images, seconds, total_images / seconds);
  }
}

int run_describe(const DescribeOptions& o, core::Collective& world) {
  ThreadLimit threads(o.common.threads);
  TerminalProgress progress(o.common.quiet || world.rank() != 0);
  std::filesystem::path root;
  core::Dataset data;
  core::run_stage(world, [&] {
    root = resolve_data_dir(o.data);
    data = core::scan_dataset(root);
  });
  // Named members, not a structured binding: clang before 16 cannot capture bindings in lambdas.
  const LimitedFiles limited = limited_files(data, o.limit);
  const std::vector<std::filesystem::path>& files = limited.files;
  const std::vector<int>& labels = limited.labels;
  const auto start = std::chrono::steady_clock::now();
  DescribeCounts counts(data.class_names.size());
  core::run_stage(world, [&] {
    const core::ImageParams image{core::ResolutionChoice::parse(o.image_size).resolve(files), core::min_image_side(o.dense)};
    const std::size_t batch = describe_batch_images(image, o.dense, memory_limit_from(o.memory_limit));
    describe_in_batches(files, labels, core::shard_of(files.size(), world), image, o.dense, batch, counts, progress);
  });
  counts.combine(world);
  const double seconds = core::seconds_since(start);
  if (world.rank() != 0) return 0;  // rank 0 prints and sets the job's status
  print_describe(o, root, data.class_names, counts, seconds);
  for (const auto& f : counts.failures) std::fprintf(stderr, "centrist: skipped %s\n", f.message.c_str());
  return counts.failures.empty() ? 0 : 3;
}

}  // namespace

void add_describe_command(CLI::App& app, core::Collective& world) {
  auto options = std::make_shared<DescribeOptions>();
  CLI::App* cmd = app.add_subcommand("describe", "compute dense CENTRIST descriptors of a dataset and print their statistics");
  add_data_option(*cmd, options->data);
  cmd->add_option("--patch", options->dense.patch_size, "patch side in pixels")->capture_default_str()->check(CLI::Range(2, 255));
  cmd->add_option("--step", options->dense.step, "grid step in pixels")->capture_default_str()->check(CLI::Range(1, 1024));
  cmd->add_option("--limit", options->limit, "at most this many images per class (0: all)")->capture_default_str();
  cmd->add_option("--format", options->format, "table or json")->check(CLI::IsMember({"table", "json"}))->capture_default_str();
  add_image_size_option(*cmd, options->image_size);
  add_memory_limit_option(*cmd, options->memory_limit);
  add_common_options(*cmd, options->common);
  set_command_run(*cmd, [options, &world] { return run_describe(*options, world); });
}

}  // namespace centrist::tools
