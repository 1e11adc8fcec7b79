#include "tools/cli_common.hpp"

#include <stdexcept>

#include <tbb/info.h>

#include "core/image_input.hpp"
#include "core/memory.hpp"

namespace centrist::tools {
namespace fs = std::filesystem;

void add_mirror_flags(CLI::App& c, bool& mirror) {
  // Two flags rather than CLI11's "--mirror,!--no-mirror", whose help shows a stray "{false}".
  c.add_flag_callback("--mirror", [&mirror] { mirror = true; },
                      "also train the classifier on the left-right mirror image of every training image (default; "
                      "not in the paper: docs/experiments.md)");
  c.add_flag_callback("--no-mirror", [&mirror] { mirror = false; }, "train on the original training images only");
}

void add_image_size_option(CLI::App& c, std::string& value) {
  c.add_option("--image-size", value,
               "working resolution: every larger image is shrunk so that sqrt(width x height) is this many "
               "pixels before it is described (smaller ones are used as they are), here and wherever the model "
               "is used; auto: the median of the training images; native: no resizing")
      ->check([](const std::string& v) {
        try {
          (void)core::ResolutionChoice::parse(v);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      })
      ->capture_default_str();
}

void add_memory_limit_option(CLI::App& c, std::string& value) {
  c.add_option("--memory-limit", value,
               "memory the job may use: bytes with K, M, G or T (powers of 1024) or a percentage of the machine's "
               "memory (default " + core::format_bytes(core::default_memory_limit()) +
                   ", 3/4 of the least of RAM, RLIMIT_AS and the cgroup limit); checked before work starts")
      ->check([](const std::string& v) {
        try {
          (void)core::parse_memory_size(v);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
}

std::uint64_t memory_limit_from(const std::string& value) {
  return value.empty() ? core::default_memory_limit() : core::parse_memory_size(value);
}

LimitedFiles limited_files(const core::Dataset& data, std::size_t per_class) {
  LimitedFiles out;
  std::vector<std::size_t> taken(data.class_names.size(), 0);
  for (const auto& image : data.images) {
    auto& n = taken[static_cast<std::size_t>(image.label)];
    if (per_class != 0 && n >= per_class) continue;
    out.files.push_back(image.path);
    out.labels.push_back(image.label);
    ++n;
  }
  return out;
}

void add_data_option(CLI::App& command, std::string& value) {
  command.add_option("--data", value, "dataset folder, one sub-folder per class (default ../shared/datasets/scene15)");
}

void add_common_options(CLI::App& command, CommonOptions& options) {
  command.add_option("--threads", options.threads, "worker threads (0: all cores); results do not depend on it")
      ->check(CLI::Range(0, 1024));
  command.add_flag("--quiet,-q", options.quiet, "no progress output");
}

void set_command_run(CLI::App& command, std::function<int()> run) {
  command.callback([run = std::move(run)] {
    if (const int code = run(); code != 0) throw CLI::RuntimeError(code);
  });
}

ThreadLimit::ThreadLimit(int threads) {
  if (threads > 0) {
    control_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                     static_cast<std::size_t>(threads));
  }
}

fs::path resolve_data_dir(const std::string& data_option) {
  if (!data_option.empty()) return data_option;
  const fs::path candidates[] = {fs::path("../shared/datasets/scene15"),
                                 fs::path(CENTRIST_SOURCE_DIR) / ".." / "shared" / "datasets" / "scene15"};
  std::error_code ec;
  for (const fs::path& c : candidates) {
    if (fs::is_directory(c, ec)) return fs::weakly_canonical(c, ec);
  }
  throw std::runtime_error(
      "no dataset given and the default ../shared/datasets/scene15 was not found: pass --data DIR "
      "(a folder with one sub-folder of images per class)");
}

OutputFormat output_format_from_string(const std::string& name) {
  if (name == "table") return OutputFormat::table;
  if (name == "json") return OutputFormat::json;
  if (name == "csv") return OutputFormat::csv;
  throw std::invalid_argument("--format must be table, json or csv, got '" + name + "'");
}

CLI::Validator format_validator() { return CLI::IsMember({"table", "json", "csv"}); }

}  // namespace centrist::tools
