// Registration of the `centrist` subcommands: each lives in its own
// cmd_<name>.cpp and adds itself to the app. Commands are thin: parse, call
// the libraries, print. Commands given the job's collective split their
// work over its ranks (rank 0 prints and writes the outputs).
#pragma once

#include <CLI/CLI.hpp>

#include "core/collective.hpp"

namespace centrist::tools {

void add_describe_command(CLI::App& app, core::Collective& world);
void add_codebook_command(CLI::App& app, core::Collective& world);
void add_encode_command(CLI::App& app, core::Collective& world);
void add_visualize_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_predict_command(CLI::App& app, core::Collective& world);
void add_model_command(CLI::App& app);
void add_experiment_command(CLI::App& app, core::Collective& world);
void add_bench_command(CLI::App& app);

}  // namespace centrist::tools
