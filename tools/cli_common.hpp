// Options and helpers every subcommand shares, so that flags mean the same
// everywhere (--data, --out, --seed, --threads, --format, --quiet).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include "core/dataset.hpp"

namespace centrist::tools {

struct CommonOptions {
  int threads = 0;  ///< 0: all cores
  bool quiet = false;
};

/// Adds `--data DIR` (a dataset folder, one sub-folder per class; empty:
/// resolve_data_dir's default), bound to `value`.
void add_data_option(CLI::App& command, std::string& value);

/// Adds --threads and --quiet to a subcommand.
void add_common_options(CLI::App& command, CommonOptions& options);

/// Makes `run` the subcommand's action; a status other than 0 ends the
/// program with it (CLI11's RuntimeError, which main() turns into the status).
void set_command_run(CLI::App& command, std::function<int()> run);

/// Adds `--mirror` (the default) and `--no-mirror`, bound to `mirror`:
/// whether classifiers also train on the training images' mirror images.
void add_mirror_flags(CLI::App& command, bool& mirror);

/// Adds `--image-size auto|native|N` (the working resolution of
/// core/working_resolution.hpp: auto, the training images' median), bound to `value`.
void add_image_size_option(CLI::App& command, std::string& value);

/// Adds `--memory-limit SIZE` (core::parse_memory_size: 6G, 1500M, 50%),
/// bound to `value` (empty: core::default_memory_limit()).
void add_memory_limit_option(CLI::App& command, std::string& value);
/// The limit in bytes of a --memory-limit value (empty: the default).
/// @throws std::invalid_argument for a bad size.
std::uint64_t memory_limit_from(const std::string& value);

/// The images of `data` with at most `per_class` per class (0: all), in
/// dataset order: their files and labels (describe, encode: --limit).
struct LimitedFiles {
  std::vector<std::filesystem::path> files;
  std::vector<int> labels;
};
LimitedFiles limited_files(const core::Dataset& data, std::size_t per_class);

/// Limits TBB to the requested number of threads for the scope's lifetime.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);

 private:
  std::unique_ptr<tbb::global_control> control_;
};

/// --data when given, else the 15-scene dataset beside the project
/// (../shared/datasets/scene15 from the working directory or from the
/// source tree).
/// @throws std::runtime_error naming --data when none is found.
std::filesystem::path resolve_data_dir(const std::string& data_option);

/// Output formats of the report-like commands.
enum class OutputFormat { table, json, csv };
OutputFormat output_format_from_string(const std::string& name);

/// Validator for --format.
CLI::Validator format_validator();

}  // namespace centrist::tools
