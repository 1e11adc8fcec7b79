// The `centrist` command-line program.
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "centrist_version.hpp"
#include "core/errors.hpp"
#include "core/isa.hpp"
#include "tools/commands.hpp"
#include "tools/terminal_progress.hpp"

namespace {

// Usage errors exit with status 2, as Unix tools do (CLI11 has a code per
// error kind); --help and --version exit 0. Unexpected arguments are
// named as unknown options of the command that got them.
int usage_error(const CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
  // A command that ran and reported its own problems (exit 3: some inputs
  // were skipped) ends with CLI11's RuntimeError carrying the status.
  if (dynamic_cast<const CLI::RuntimeError*>(&e) != nullptr) return e.get_exit_code();
  std::string command = "centrist";
  for (const CLI::App* sub : app.get_subcommands()) command += " " + sub->get_name();
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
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

}  // namespace

int main(int argc, char** argv) {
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
  add_describe_command(app);
  add_codebook_command(app);
  add_encode_command(app);
  add_visualize_command(app);
  add_train_command(app);
  add_predict_command(app);
  add_model_command(app);
  add_experiment_command(app);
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
  install_interrupt_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e);
  } catch (const centrist::Cancelled&) {
    std::fprintf(stderr, "\ncentrist: interrupted; no partial output was written\n");
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "centrist: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
