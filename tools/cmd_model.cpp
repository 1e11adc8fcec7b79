// `centrist model info`: what a model (or codebook, or PACT basis) file is,
// how it was trained, and its size — read through the checked file header
// first, so that a damaged file is named as such.
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "classifiers/pipeline/model.hpp"
#include "codebook/codebook.hpp"
#include "core/model_file.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace {

struct InfoOptions {
  std::string file;
  std::string format = "table";
};

nlohmann::json resolution_json(const core::WorkingResolution& r) {
  return r.native() ? nlohmann::json("native (images described at the size they come)")
                    : nlohmann::json(std::to_string(r.side) + " px (sqrt of width x height)");
}

nlohmann::json codebook_json(const codebook::Codebook& c) {
  const auto& p = c.patch_params();
  return {{"words", c.size()},
          {"working_resolution", resolution_json(c.resolution())},
          {"kernel", to_string(c.kernel())},
          {"patch_size", c.dense_params().patch_size},
          {"step", c.dense_params().step},
          {"patch_normalization", to_string(p.normalization)},
          {"patch_scale", p.scale},
          {"min_variance", p.min_variance},
          {"training_patches", c.training_info().patches},
          {"kmeans_iterations", c.training_info().iterations},
          {"kmeans_objective", c.training_info().objective},
          {"kmeans_seed", c.training_info().seed}};
}

nlohmann::json pact_json(const core::SpatialPact& p) {
  return {{"levels", p.params().levels},         {"components", p.params().components},
          {"sobel", p.params().sobel},           {"block_stats", p.params().block_stats},
          {"dimension", p.dimension()},          {"pca_images_per_class", p.params().pca_images_per_class}};
}

nlohmann::json model_json(const Model& m) {
  nlohmann::json j;
  j["encoder"] = to_string(m.encoder());
  j["working_resolution"] = resolution_json(m.resolution());
  if (const auto* bow = m.bow()) {
    j["codebook"] = codebook_json(bow->codebook());
    j["pyramid"] = {{"levels", bow->params().levels},
                    {"normalization", to_string(bow->params().normalization)},
                    {"weighting", to_string(bow->params().weighting)}};
    j["assignment"] = to_string(bow->assign_options().method);
  }
  if (const auto* pact = m.pact()) j["pact"] = pact_json(*pact);
  j["feature_dimension"] = m.feature_dimension();
  j["classifier"] = to_string(m.classifier().kind());
  const auto* svm = m.classifier().get_if<classifiers::KernelSvm>();
  j["probability_output"] = svm != nullptr && svm->params().probability;
  j["classes"] = m.class_names();
  const auto& p = m.provenance();
  j["provenance"] = {{"data", p.data_path},
                     {"training_images", p.training_images},
                     {"skipped_images", p.skipped_images},
                     {"train_per_class", p.train_per_class},
                     {"seed", p.seed},
                     {"library_version", p.library_version},
                     {"created", p.created},
                     {"training_mean_per_class_accuracy", p.training_accuracy},
                     {"mirror_training", p.mirror_training},
                     {"image_size", p.image_size},
                     {"augment_scales", p.augment_scales},
                     {"stage_seconds", p.stage_seconds}};
  return j;
}

void print_tree(const nlohmann::json& j, int indent) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it->is_object()) {
      std::printf("%*s%s:\n", indent, "", it.key().c_str());
      print_tree(*it, indent + 2);
    } else if (it->is_array()) {
      std::string items;
      for (const auto& v : *it) items += (items.empty() ? "" : ", ") + (v.is_string() ? v.get<std::string>() : v.dump());
      std::printf("%*s%s: %s\n", indent, "", it.key().c_str(), items.c_str());
    } else {
      std::printf("%*s%-22s %s\n", indent, "", (it.key() + ":").c_str(),
                  it->is_string() ? it->get<std::string>().c_str() : it->dump().c_str());
    }
  }
}

void run_info(const InfoOptions& o) {
  const core::FileHeader header = core::read_model_header(o.file);
  nlohmann::json j;
  j["file"] = o.file;
  j["bytes"] = std::filesystem::file_size(o.file);
  j["kind"] = header.kind;
  j["format_version"] = header.format_version;
  j["written_by"] = "centrist " + header.library_version;
  j["archive"] = core::to_string(header.archive);
  if (header.kind == kModelKind) {
    j["model"] = model_json(Model::load(o.file));
  } else if (header.kind == "codebook") {
    j["codebook"] = codebook_json(codebook::Codebook::load(o.file));
  } else if (header.kind == core::kPactKind) {
    j["pact"] = pact_json(core::SpatialPact::load(o.file));
  }
  if (o.format == "json") {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    print_tree(j, 0);
  }
}

}  // namespace

void add_model_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("model", "inspect model files");
  cmd->require_subcommand(1);
  auto o = std::make_shared<InfoOptions>();
  CLI::App* info = cmd->add_subcommand("info", "what a model, codebook or PACT file holds and how it was trained");
  info->add_option("file", o->file, "the file")->required();
  info->add_option("--format", o->format, "table or json")->check(CLI::IsMember({"table", "json"}))->capture_default_str();
  info->callback([o] { run_info(*o); });
}

}  // namespace centrist::tools
