// `centrist predict`: classify images with a saved model, through the public
// deployment API (Model::load, Model::predict).
#include <algorithm>
#include <cstdio>
#include <numeric>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "classifiers/pipeline/model.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/terminal_progress.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace fs = std::filesystem;
namespace {

struct PredictOptions {
  std::string model;
  std::vector<std::string> inputs;
  int top = 1;
  std::string format = "table";
  CommonOptions common;
};

// Files named directly are taken as they are; folders are searched
// recursively for image files, in sorted order.
std::vector<fs::path> collect_inputs(const std::vector<std::string>& inputs) {
  std::vector<fs::path> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<fs::path> found;
      for (fs::recursive_directory_iterator it(input, ec), end; !ec && it != end; it.increment(ec)) {
        if (it->is_regular_file(ec) && core::has_image_extension(it->path())) found.push_back(it->path());
      }
      if (ec) throw InputError(input, "cannot read folder (" + ec.message() + ")");
      if (found.empty()) throw InputError(input, "folder holds no image files");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.emplace_back(input);
    }
  }
  return files;
}

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

int run_predict(const PredictOptions& o) {
  ThreadLimit threads(o.common.threads);
  TerminalProgress progress(o.common.quiet);
  const Model model = Model::load(o.model);
  const std::vector<fs::path> files = collect_inputs(o.inputs);
  std::vector<Prediction> predictions(files.size());
  std::vector<std::string> errors(files.size());
  {
    ProgressTask task(progress, "predicting", files.size());
    tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
      try {
        predictions[i] = model.predict_file(files[i]);
      } catch (const InputError& e) {
        errors[i] = e.what();
      }
      task.advance();
    });
  }
  const int k = std::min(o.top, model.num_classes());
  auto top_k = [&](const Prediction& p) {
    std::vector<int> order(p.scores.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return p.scores[static_cast<std::size_t>(a)] > p.scores[static_cast<std::size_t>(b)]; });
    order.resize(static_cast<std::size_t>(k));
    return order;
  };
  const auto& names = model.class_names();
  if (o.format == "csv") {
    std::printf("file,rank,class,score\n");
  } else if (o.format == "table") {
    std::printf("%-48s %-18s %9s%s\n", "image", "class", "score", k > 1 ? "  next" : "");
  }
  std::size_t failed = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!errors[i].empty()) {
      ++failed;
      std::fprintf(stderr, "centrist: skipped %s\n", errors[i].c_str());
      continue;
    }
    const Prediction& p = predictions[i];
    const std::vector<int> order = top_k(p);
    if (o.format == "json") {
      nlohmann::json j;
      j["file"] = files[i].string();
      j["class"] = p.class_name;
      j["score"] = p.score;
      for (int c : order) j["top"].push_back({{"class", names[static_cast<std::size_t>(c)]}, {"score", p.scores[static_cast<std::size_t>(c)]}});
      std::printf("%s\n", j.dump().c_str());
    } else if (o.format == "csv") {
      for (std::size_t r = 0; r < order.size(); ++r) {
        std::printf("%s,%zu,%s,%.6g\n", csv_quote(files[i].string()).c_str(), r + 1,
                    csv_quote(names[static_cast<std::size_t>(order[r])]).c_str(), p.scores[static_cast<std::size_t>(order[r])]);
      }
    } else {
      std::string rest;
      for (std::size_t r = 1; r < order.size(); ++r) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "  %s (%.3f)", names[static_cast<std::size_t>(order[r])].c_str(), p.scores[static_cast<std::size_t>(order[r])]);
        rest += buf;
      }
      std::printf("%-48s %-18s %9.3f%s\n", files[i].string().c_str(), p.class_name.c_str(), p.score, rest.c_str());
    }
  }
  if (failed > 0) std::fprintf(stderr, "centrist: %zu of %zu images could not be read\n", failed, files.size());
  return failed > 0 ? 3 : 0;
}

}  // namespace

void add_predict_command(CLI::App& app) {
  auto o = std::make_shared<PredictOptions>();
  CLI::App* cmd = app.add_subcommand("predict", "classify images (files or folders) with a trained model");
  cmd->add_option("--model,-m", o->model, "model file written by `centrist train`")->required();
  cmd->add_option("inputs", o->inputs, "image files or folders (searched recursively)")->required();
  cmd->add_option("--top", o->top, "also show the next best classes")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--format", o->format, "table, json (one object per line) or csv")->check(format_validator())->capture_default_str();
  add_common_options(*cmd, o->common);
  cmd->footer("Exit status: 0 all images predicted, 3 some images could not be read (the others are predicted), 1 error.");
  cmd->callback([o] {
    const int code = run_predict(*o);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace centrist::tools
