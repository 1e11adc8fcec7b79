// bench_report: merges the JSON rows of the comparison programs of one run
// (benchmarks/README.md) into Markdown tables of ratios ours/peer, one per
// instruction-set level the rows were measured at (their "isa" field), and
// a PNG bar chart of the same ratios.
//
//   bench_report --md results/latest.md --png results/latest.png
//                [--title TEXT] [--preamble FILE] results/json/*/*.json   (one line)
//
// The program name of each row is the JSON file's stem. --preamble is a
// Markdown file (machine, compiler, command) copied above the tables.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "benchmarks/tools/comparison.hpp"
#include "benchmarks/tools/ratio_chart.hpp"
#include "core/atomic_file.hpp"
#include "core/isa.hpp"

namespace fs = std::filesystem;
using centrist::bench::ComparisonRow;

namespace {

struct Options {
  fs::path md, png, preamble;
  std::string title = "centrist vs peers: time ratios measured in one run";
  std::vector<fs::path> inputs;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--md") o.md = value();
    else if (a == "--png") o.png = value();
    else if (a == "--title") o.title = value();
    else if (a == "--preamble") o.preamble = value();
    else if (a == "-h" || a == "--help") {
      std::cout << "usage: bench_report --md OUT.md --png OUT.png [--title T] [--preamble FILE.md] ROWS.json...\n";
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option " + a);
    else o.inputs.emplace_back(a);
  }
  if (o.md.empty() || o.png.empty()) throw std::invalid_argument("--md and --png are required");
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  std::ostringstream md;
  if (!o.preamble.empty()) {
    std::ifstream in(o.preamble);
    if (!in) throw std::runtime_error(o.preamble.string() + ": cannot open for reading");
    md << in.rdbuf() << "\n";
  }
  // Rows by level, levels in increasing order (unknown names last).
  const auto rank = [](const std::string& isa) {
    const auto level = centrist::core::isa_level_from_string(isa);
    return level ? static_cast<int>(*level) : 99;
  };
  std::map<std::pair<int, std::string>, std::vector<std::pair<std::string, ComparisonRow>>> by_level;
  for (const fs::path& file : o.inputs) {
    const std::string program = file.stem().string();
    const std::vector<ComparisonRow> rows = centrist::bench::read_json(file);
    if (rows.empty()) std::cerr << "bench_report: " << file << " has no rows (program skipped its comparisons)\n";
    for (const ComparisonRow& r : rows) {
      const std::string isa = r.isa.empty() ? "unrecorded" : r.isa;
      by_level[{rank(isa), isa}].emplace_back(program, r);
    }
  }
  std::vector<centrist::bench::RatioBar> bars;
  for (const auto& [key, rows] : by_level) {
    md << "### Instruction set " << key.second << (rows.front().second.cpu.empty() ? "" : " on " + rows.front().second.cpu)
       << "\n\n| program | stage | ours | peer | peer time | ours/peer |\n|---|---|---:|---|---:|---:|\n";
    for (const auto& [program, r] : rows) {
      char ratio[32];
      std::snprintf(ratio, sizeof ratio, "%.3g", r.ratio());
      md << "| " << program << " | " << r.stage << " | " << centrist::bench::format_seconds(r.ours_s) << " | "
         << r.peer << " | " << centrist::bench::format_seconds(r.peer_s) << " | " << ratio << " |\n";
      bars.push_back({by_level.size() > 1 ? key.second + " " + program : program, r.stage, r.peer, r.ratio()});
    }
    md << "\n";
  }
  md << "Chart: `" << o.png.filename().string() << "` (bars left of 1: ours faster).\n";
  centrist::core::write_file_atomically(o.md, md.str());
  const cv::Mat3b chart = centrist::bench::draw_ratio_chart(bars, o.title);
  if (!cv::imwrite(o.png.string(), chart)) throw std::runtime_error(o.png.string() + ": cannot write the PNG");
  std::cout << "bench_report: " << bars.size() << " rows -> " << o.md.string() << ", " << o.png.string() << "\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_report: " << e.what() << "\n";
  return 1;
}
