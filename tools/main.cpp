// The `centrist` command-line program.
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "centrist_version.hpp"
#include "core/collective.hpp"
#include "core/errors.hpp"
#include "core/isa.hpp"
#include "tools/commands.hpp"
#include "tools/mpi/session.hpp"
#include "tools/terminal_progress.hpp"

namespace {

// Usage errors exit with status 2, as Unix tools do (CLI11 has a code per
// error kind); --help and --version exit 0. Unexpected arguments are
// named as unknown options of the command that got them.
// Under MPI only rank 0 speaks (speak = false: the status alone).
int usage_error(const CLI::App& app, const CLI::ParseError& e, bool speak = true) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return speak ? app.exit(e) : 0;
  // A command that ran and reported its own problems (exit 3: some inputs
  // were skipped) ends with CLI11's RuntimeError carrying the status.
  if (dynamic_cast<const CLI::RuntimeError*>(&e) != nullptr) return e.get_exit_code();
  if (!speak) return 2;
  std::string command = "centrist";
  std::vector<std::string> unknown;
  for (const CLI::App* sub : app.get_subcommands()) {
    command += " " + sub->get_name();
    for (const std::string& arg : sub->remaining())
      if (!arg.empty() && arg[0] == '-') unknown.push_back(arg);
  }
  // CLI11 checks the required options before the unknown ones, but a
  // misspelt option is the likelier cause ("--mdoel x.cnt": --model missing).
  if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && !unknown.empty()) {
    std::fprintf(stderr, "%s: unknown option %s\n", command.c_str(), unknown.front().c_str());
  } else if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
    const std::string what = e.what();
    const std::string args = what.substr(what.find(": ") == std::string::npos ? 0 : what.find(": ") + 2);
    const bool option = !args.empty() && args[0] == '-';
    std::fprintf(stderr, "%s: %s %s\n", command.c_str(), option ? "unknown option" : "unexpected argument",
                 args.c_str());
  } else {
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
  }
  std::fprintf(stderr, "Run '%s --help' for the options.\n", command.c_str());
  return 2;
}

// Commands whose work is split over the ranks of an MPI job; the others
// run on rank 0 alone (the other ranks would write the same files).
bool distributed_command(const std::string& name) {
  return name == "describe" || name == "codebook" || name == "encode" || name == "predict" || name == "experiment";
}

// The end of a command that failed on some rank: rank 0 names it.
int rank_failure(const centrist::core::Collective& world, const centrist::core::RankFailure& e) {
  if (world.rank() != 0) return e.cancelled() ? 130 : 1;
  if (e.cancelled()) {
    std::fprintf(stderr, "\ncentrist: interrupted; no partial output was written\n");
    return 130;
  }
  std::fprintf(stderr, "centrist: error: %s\n", e.what());
  return 1;
}

int run(int argc, char** argv, centrist::tools::mpi::Session& session);

}  // namespace

int main(int argc, char** argv) {
  try {
    centrist::tools::mpi::Session session(argc, argv);
    return run(argc, argv, session);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "centrist: error: %s\n", e.what());
    return 1;
  }
}

namespace {

int run(int argc, char** argv, centrist::tools::mpi::Session& session) {
  using namespace centrist::tools;
  // Keep freed large blocks in the heap for reuse. By default glibc returns
  // every block above a few MB to the kernel (mmap / munmap), so each
  // split's Gram, kernel and feature matrices were page-faulted in afresh:
  // a quarter of a PACT experiment's time was the kernel zeroing pages
  // (perf). The resident peak does not grow: the blocks are reused.
  mallopt(M_MMAP_THRESHOLD, 512 << 20);
  mallopt(M_TRIM_THRESHOLD, 1024 << 20);
  CLI::App app{"centrist: scene classification with the CENTRIST descriptor (Wu & Rehg)", "centrist"};
  app.set_version_flag("--version", [] {
    return std::string("centrist ") + CENTRIST_VERSION_STRING + "\ninstruction set: " + centrist::core::isa_description();
  });
  app.require_subcommand(1);
  app.fallthrough(false);
  centrist::core::Collective& world = session.world();
  add_describe_command(app, world);
  add_codebook_command(app, world);
  add_encode_command(app, world);
  add_visualize_command(app);
  add_train_command(app);
  add_predict_command(app, world);
  add_model_command(app);
  add_experiment_command(app, world);
  add_bench_command(app);

  // No command, or one that does not exist: the list of commands.
  const auto is_command = [&app](const char* name) {
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (sub->get_name() == name) return true;
    }
    return false;
  };
  if (argc == 1 || (argv[1][0] != '-' && !is_command(argv[1]))) {
    if (argc > 1) std::fprintf(stderr, "centrist: unknown command '%s'\n\n", argv[1]);
    std::fputs(app.help().c_str(), stderr);
    return 2;
  }
  // A CENTRIST_ISA the machine cannot honour runs at another level: say so.
  if (const std::string& warning = centrist::core::isa_selection().warning; !warning.empty())
    std::fprintf(stderr, "centrist: warning: %s\n", warning.c_str());
  if (world.distributed() && argv[1][0] != '-' && !distributed_command(argv[1])) {
    if (world.rank() != 0) return 0;
    std::fprintf(stderr, "centrist %s: not split over MPI ranks; rank 0 runs it alone\n", argv[1]);
  }
  install_interrupt_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e, world.rank() == 0);
  } catch (const centrist::core::RankFailure& e) {
    return rank_failure(world, e);
  } catch (const centrist::Cancelled&) {
    if (world.rank() == 0) std::fprintf(stderr, "\ncentrist: interrupted; no partial output was written\n");
    return 130;
  } catch (const std::exception& e) {
    if (!world.distributed()) {
      std::fprintf(stderr, "centrist: error: %s\n", e.what());
      return 1;
    }
    // A failure outside the agreed stages: the other ranks may wait for
    // this one in a collective, so the whole job ends here.
    std::fprintf(stderr, "centrist: error: rank %d: %s\n", world.rank(), e.what());
    session.abort(1);
    return 1;
  }
  return 0;
}

}  // namespace
