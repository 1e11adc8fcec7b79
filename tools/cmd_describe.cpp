// `centrist describe`: dense CENTRIST descriptors of a dataset and their
// statistics — the quickest check that images load and descriptors look sane.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>

#include <nlohmann/json.hpp>

#include "classifiers/pipeline/memory_plan.hpp"
#include "core/dataset.hpp"
#include "core/describe.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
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

// Statistics per class: images, patches, mean size, share of nearly
// uniform patches (pixel variance < 5, the libHIK threshold), and the CT
// values most frequent overall. Sums of integers and of sizes in file
// order, so they do not depend on the batch size.
struct DescribeStats {
  std::vector<std::size_t> images, patches, flat;
  std::vector<double> width, height;
  std::vector<std::uint64_t> bins = std::vector<std::uint64_t>(256, 0);
  std::vector<core::ImageFailure> failures;

  explicit DescribeStats(std::size_t classes)
      : images(classes, 0), patches(classes, 0), flat(classes, 0), width(classes, 0), height(classes, 0) {}
  void add(const core::DenseDescriptors& d, std::size_t c) {
    if (d.count() == 0) return;
    ++images[c];
    patches[c] += d.count();
    width[c] += d.image_width;
    height[c] += d.image_height;
    flat[c] += static_cast<std::size_t>(std::count_if(d.variances.begin(), d.variances.end(), [](float v) { return v < 5.0f; }));
    for (std::size_t p = 0; p < d.count(); ++p)
      for (int b = 0; b < 256; ++b) bins[static_cast<std::size_t>(b)] += d.row(p)[b];
  }
};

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

DescribeStats describe_in_batches(const std::vector<std::filesystem::path>& files, const std::vector<int>& labels,
                                  const core::ImageParams& image, const core::DenseParams& dense, std::size_t classes,
                                  std::size_t batch, Progress& progress) {
  DescribeStats stats(classes);
  ProgressTask task(progress, "describing images", files.size());
  for (std::size_t first = 0; first < files.size(); first += batch) {
    const std::size_t end = std::min(files.size(), first + batch);
    const std::vector<std::filesystem::path> part(files.begin() + static_cast<std::ptrdiff_t>(first),
                                                  files.begin() + static_cast<std::ptrdiff_t>(end));
    const core::BatchDescriptors described = core::describe_files(part, image, dense);
    for (std::size_t i = 0; i < part.size(); ++i)
      stats.add(described.images[i], static_cast<std::size_t>(labels[first + i]));
    for (core::ImageFailure f : described.failures) {
      f.index += first;
      stats.failures.push_back(std::move(f));
    }
    task.advance(end - first);
  }
  return stats;
}

void print_describe(const DescribeOptions& o, const std::filesystem::path& root,
                    const std::vector<std::string>& class_names, const DescribeStats& st, double seconds) {
  const auto& [images, patches, flat, width, height, bins, failures] = st;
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
    for (const auto& f : st.failures) j["failures"].push_back(f.message);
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

int run_describe(const DescribeOptions& o) {
  ThreadLimit threads(o.common.threads);
  TerminalProgress progress(o.common.quiet);
  const auto root = resolve_data_dir(o.data);
  const core::Dataset data = core::scan_dataset(root);
  const auto [files, labels] = limited_files(data, o.limit);
  const core::ImageParams image{core::ResolutionChoice::parse(o.image_size).resolve(files), core::min_image_side(o.dense)};
  const std::size_t batch = describe_batch_images(image, o.dense, memory_limit_from(o.memory_limit));
  const auto start = std::chrono::steady_clock::now();
  const std::size_t classes = data.class_names.size();
  const DescribeStats st = describe_in_batches(files, labels, image, o.dense, classes, batch, progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_describe(o, root, data.class_names, st, seconds);
  for (const auto& f : st.failures) std::fprintf(stderr, "centrist: skipped %s\n", f.message.c_str());
  return st.failures.empty() ? 0 : 3;
}

}  // namespace

void add_describe_command(CLI::App& app) {
  auto options = std::make_shared<DescribeOptions>();
  CLI::App* cmd = app.add_subcommand("describe", "compute dense CENTRIST descriptors of a dataset and print their statistics");
  cmd->add_option("--data", options->data, "dataset folder, one sub-folder per class (default ../shared/datasets/scene15)");
  cmd->add_option("--patch", options->dense.patch_size, "patch side in pixels")->capture_default_str()->check(CLI::Range(2, 255));
  cmd->add_option("--step", options->dense.step, "grid step in pixels")->capture_default_str()->check(CLI::Range(1, 1024));
  cmd->add_option("--limit", options->limit, "at most this many images per class (0: all)")->capture_default_str();
  cmd->add_option("--format", options->format, "table or json")->check(CLI::IsMember({"table", "json"}))->capture_default_str();
  add_image_size_option(*cmd, options->image_size);
  add_memory_limit_option(*cmd, options->memory_limit);
  add_common_options(*cmd, options->common);
  cmd->callback([options] {
    const int code = run_describe(*options);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace centrist::tools
