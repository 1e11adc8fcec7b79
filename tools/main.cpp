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

  // A CENTRIST_ISA the machine cannot honour runs at another level: say so.
  if (const std::string& warning = centrist::core::isa_selection().warning; !warning.empty())
    std::fprintf(stderr, "centrist: warning: %s\n", warning.c_str());
  install_interrupt_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);  // usage errors: exit code 2 (CLI11's own codes), help: 0
  } catch (const centrist::Cancelled&) {
    std::fprintf(stderr, "\ncentrist: interrupted; no partial output was written\n");
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "centrist: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
