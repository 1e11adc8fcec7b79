// `centrist predict`: classify images with a saved model, through the public
// deployment API (Model::load, Model::predict).
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <optional>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "classifiers/pipeline/model.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/rank_bytes.hpp"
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

// Every rank's block of predictions and errors on rank 0.
void gather_predictions(core::Collective& world, std::vector<Prediction>& predictions, std::vector<std::string>& errors) {
  if (!world.distributed()) return;
  const core::Shard mine = core::shard_of(predictions.size(), world);
  ByteWriter w;
  for (std::size_t i = mine.begin; i < mine.end; ++i) {
    const Prediction& p = predictions[i];
    w.put<std::int32_t>(p.label);
    w.put_string(p.class_name);
    w.put<float>(p.score);
    w.put_vector(p.scores);
    w.put_string(errors[i]);
  }
  const auto parts = world.gather(w.bytes(), 0);
  for (std::size_t r = 0; r < parts.size(); ++r) {
    const core::Shard theirs = core::shard_of(predictions.size(), static_cast<int>(r), world.size());
    ByteReader in(parts[r]);
    for (std::size_t i = theirs.begin; i < theirs.end; ++i) {
      Prediction& p = predictions[i];
      p.label = in.get<std::int32_t>();
      p.class_name = in.get_string();
      p.score = in.get<float>();
      p.scores = in.get_vector<float>();
      errors[i] = in.get_string();
    }
  }
}

int run_predict(const PredictOptions& o, core::Collective& world) {
  ThreadLimit threads(o.common.threads);
  TerminalProgress progress(o.common.quiet || world.rank() != 0);
  std::optional<Model> loaded;
  std::vector<fs::path> files;
  core::run_stage(world, [&] {
    loaded.emplace(Model::load(o.model));
    files = collect_inputs(o.inputs);
  });
  const Model& model = *loaded;
  std::vector<Prediction> predictions(files.size());
  std::vector<std::string> errors(files.size());
  core::run_stage(world, [&] {
    const core::Shard mine = core::shard_of(files.size(), world);
    ProgressTask task(progress, "predicting", mine.size());
    tbb::parallel_for(mine.begin, mine.end, [&](std::size_t i) {
      try {
        predictions[i] = model.predict_file(files[i]);
      } catch (const InputError& e) {
        errors[i] = e.what();
      }
      task.advance();
    });
  });
  gather_predictions(world, predictions, errors);
  if (world.rank() != 0) return 0;  // rank 0 prints and sets the job's status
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

void add_predict_command(CLI::App& app, core::Collective& world) {
  auto o = std::make_shared<PredictOptions>();
  CLI::App* cmd = app.add_subcommand("predict", "classify images (files or folders) with a trained model");
  cmd->add_option("--model,-m", o->model, "model file written by `centrist train`")->required();
  cmd->add_option("inputs", o->inputs, "image files or folders (searched recursively)")->required();
  cmd->add_option("--top", o->top, "also show the next best classes")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--format", o->format, "table, json (one object per line) or csv")->check(format_validator())->capture_default_str();
  add_common_options(*cmd, o->common);
  cmd->footer("Exit status: 0 all images predicted, 3 some images could not be read (the others are predicted), 1 error.");
  set_command_run(*cmd, [o, &world] { return run_predict(*o, world); });
}

}  // namespace centrist::tools
