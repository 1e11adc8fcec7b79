#include "tools/bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "core/isa.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// Three significant digits, without an exponent for ordinary sizes.
std::string short_number(double v) {
  if (v >= 1e6) return format("%.3gM", v / 1e6);
  if (v >= 100) return format("%.0f", v);
  return format("%.3g", v);
}

std::string seconds_text(double s) {
  if (s >= 1.0) return format("%.2f s", s);
  if (s >= 1e-3) return format("%.1f ms", s * 1e3);
  return format("%.0f us", s * 1e6);
}

std::string mib_text(const std::optional<std::size_t>& bytes) {
  return bytes ? format("%.1f", static_cast<double>(*bytes) / kMiB) : std::string("?");
}

std::string memory_note(const BenchResult& r) {
  return r.memory_reset
             ? "peak memory: VmHWM after each run, reset before it (/proc/self/clear_refs); +MB: above the "
               "resident size at the run's start (the prepared inputs)"
             : "peak memory: VmHWM could not be reset (/proc/self/clear_refs refused), so it is the process-wide "
               "peak so far, not the stage's own";
}

std::string threads_text(int t) { return std::to_string(t) + (t == 1 ? " thread" : " threads"); }

}  // namespace

Spread spread_of(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("spread_of: no value");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  const double median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  return {values.front(), median, values.back()};
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("percentile: no value");
  if (!(q > 0.0 && q <= 1.0)) throw std::invalid_argument("percentile: q must be in (0, 1]");
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

double speedup(const StageResult& stage, const StageRun& run) {
  const auto base = std::min_element(stage.runs.begin(), stage.runs.end(),
                                     [](const StageRun& a, const StageRun& b) { return a.threads < b.threads; });
  const double own = spread_of(run.seconds).median;
  return own > 0.0 ? spread_of(base->seconds).median / own : 0.0;
}

std::string bench_table(const BenchResult& result, const BenchSample& sample, const BenchParams& params,
                        const BenchContext& context) {
  std::ostringstream out;
  out << "centrist bench on " << sample.root.string() << ": " << sample.files.size() << " images ("
      << sample.train.size() << " train, " << sample.test.size() << " test, " << sample.class_names.size()
      << " classes, " << short_number(static_cast<double>(result.sample_patches)) << " patches), "
      << params.warmup << " warm-up + " << params.repeat << " measured runs per stage and thread count\n";
  out << "instruction set: " << core::isa_description() << "\n";
  out << "time: min / median / max over the runs; throughput from the median run; latency over images\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %7s %10s %10s %10s %10s %10s %9s %9s %8s %8s %8s\n", "stage", "threads",
                "min", "median", "max", "images/s", "patches/s", "lat med", "lat p95", "peak MB", "+MB", "speed-up");
  out << line;
  for (const StageResult& s : result.stages) {
    for (const StageRun& run : s.runs) {
      const Spread t = spread_of(run.seconds);
      const double images_per_s = static_cast<double>(s.images) / t.median;
      const std::string patches = s.patches > 0 ? short_number(static_cast<double>(s.patches) / t.median) : "-";
      std::string lat_med = "-", lat_p95 = "-";
      if (s.per_image && !run.latencies.empty()) {
        lat_med = seconds_text(spread_of(run.latencies).median);
        lat_p95 = seconds_text(percentile(run.latencies, 0.95));
      }
      std::snprintf(line, sizeof line, "%-9s %7d %10s %10s %10s %10s %10s %9s %9s %8s %8s %7.2fx\n",
                    to_string(s.stage).c_str(), run.threads, seconds_text(t.min).c_str(),
                    seconds_text(t.median).c_str(), seconds_text(t.max).c_str(), short_number(images_per_s).c_str(),
                    patches.c_str(), lat_med.c_str(), lat_p95.c_str(), mib_text(run.peak_bytes).c_str(),
                    run.growth_bytes ? mib_text(run.growth_bytes).c_str() : "?", speedup(s, run));
      out << line;
    }
  }
  out << memory_note(result) << "\n";
  out << "speed-up: median time at " << threads_text(params.threads.front()) << " / median time; "
      << context.hardware_threads << " hardware threads";
  if (params.threads.back() > context.hardware_threads)
    out << " (counts above it cannot run more threads than the machine has)";
  out << "; load average " << format("%.2f", context.load_before[0]) << " at the start, "
      << format("%.2f", context.load_after[0]) << " at the end\n";
  if (result.codebook_patches > 0)
    out << "codebook: " << params.words << " words over " << result.codebook_patches << " patches of the "
        << sample.train.size() << " training images; patches/s counts the patches clustered\n";
  out << "preparation (untimed): " << seconds_text(result.prepare_seconds) << "; total "
      << seconds_text(context.total_seconds) << "\n";
  return out.str();
}

nlohmann::json bench_json(const BenchResult& result, const BenchSample& sample, const BenchParams& params,
                          const BenchContext& context) {
  nlohmann::json j;
  j["command"] = context.command;
  j["data"] = sample.root.string();
  j["images"] = sample.files.size();
  j["train_images"] = sample.train.size();
  j["test_images"] = sample.test.size();
  j["classes"] = sample.class_names.size();
  j["patches"] = result.sample_patches;
  j["file_bytes"] = sample.total_bytes();
  j["skipped"] = sample.skipped;
  j["settings"] = {{"stages", nlohmann::json::array()},
                   {"threads", params.threads},
                   {"repeat", params.repeat},
                   {"warmup", params.warmup},
                   {"images", params.images},
                   {"words", params.words},
                   {"codebook_kernel", params.hik_codebook ? "hik" : "euclidean"},
                   {"sample_fraction", params.sample},
                   {"seed", params.seed}};
  for (const BenchStage s : params.stages) j["settings"]["stages"].push_back(to_string(s));
  const core::IsaSelection& isa = core::isa_selection();
  j["machine"] = {{"hardware_threads", context.hardware_threads},
                  {"cpu_model", core::cpu_model_name()},
                  {"isa_level", core::to_string(isa.level)},
                  {"isa_cpu_level", core::to_string(isa.cpu)},
                  {"isa_requested", isa.requested},
                  {"load_average_start", std::vector<double>(context.load_before, context.load_before + 3)},
                  {"load_average_end", std::vector<double>(context.load_after, context.load_after + 3)}};
  j["memory"] = {{"reset_per_run", result.memory_reset}, {"note", memory_note(result)}};
  j["prepare_seconds"] = result.prepare_seconds;
  j["total_seconds"] = context.total_seconds;
  if (result.codebook_patches > 0) j["codebook_patches"] = result.codebook_patches;
  j["stages"] = nlohmann::json::array();
  for (const StageResult& s : result.stages) {
    nlohmann::json sj;
    sj["name"] = to_string(s.stage);
    sj["description"] = describe_stage(s.stage);
    sj["images"] = s.images;
    sj["patches"] = s.patches > 0 ? nlohmann::json(s.patches) : nlohmann::json(nullptr);
    sj["per_image"] = s.per_image;
    sj["runs"] = nlohmann::json::array();
    for (const StageRun& run : s.runs) {
      const Spread t = spread_of(run.seconds);
      nlohmann::json rj;
      rj["threads"] = run.threads;
      rj["seconds"] = {{"min", t.min}, {"median", t.median}, {"max", t.max}, {"repetitions", run.seconds}};
      rj["images_per_second"] = static_cast<double>(s.images) / t.median;
      rj["patches_per_second"] =
          s.patches > 0 ? nlohmann::json(static_cast<double>(s.patches) / t.median) : nlohmann::json(nullptr);
      if (s.per_image && !run.latencies.empty()) {
        rj["latency_seconds"] = {{"median", spread_of(run.latencies).median},
                                 {"p95", percentile(run.latencies, 0.95)},
                                 {"max", spread_of(run.latencies).max}};
      } else {
        rj["latency_seconds"] = nullptr;
      }
      rj["peak_memory_bytes"] = run.peak_bytes ? nlohmann::json(*run.peak_bytes) : nlohmann::json(nullptr);
      rj["memory_growth_bytes"] = run.growth_bytes ? nlohmann::json(*run.growth_bytes) : nlohmann::json(nullptr);
      rj["speedup"] = speedup(s, run);
      rj["speedup_base_threads"] = params.threads.front();
      sj["runs"].push_back(rj);
    }
    j["stages"].push_back(sj);
  }
  return j;
}

}  // namespace centrist::tools
