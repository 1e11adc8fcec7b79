#include "benchmarks/tools/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/isa.hpp"

namespace centrist::bench {
namespace fs = std::filesystem;

ComparisonArgs parse_comparison_args(int argc, const char* const* argv) {
  ComparisonArgs args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") {
      if (i + 1 >= argc) throw std::invalid_argument("--json needs a file name");
      args.json = fs::path(argv[++i]);
    } else if (a.rfind("--json=", 0) == 0) {
      if (a.size() == 7) throw std::invalid_argument("--json= needs a file name");
      args.json = fs::path(a.substr(7));
    } else {
      args.rest.push_back(a);
    }
  }
  return args;
}

std::string format_seconds(double seconds) {
  struct Unit {
    double scale;
    const char* name;
  };
  static constexpr Unit units[] = {{1e-9, "ns"}, {1e-6, "us"}, {1e-3, "ms"}, {1.0, "s"}};
  const double a = std::fabs(seconds);
  const Unit* u = &units[0];
  for (const Unit& candidate : units)
    if (a >= candidate.scale) u = &candidate;
  const double v = seconds / u->scale;
  char buf[64];
  std::snprintf(buf, sizeof buf, v >= 100 ? "%.0f %s" : v >= 10 ? "%.1f %s" : "%.2f %s", v, u->name);
  return buf;
}

std::string machine_description() {
  return "CPU: " + core::cpu_model_name() + "; instruction set: " + core::isa_description();
}

void print_machine(std::ostream& out) {
  out << machine_description() << "\n\n";
  out.flush();
}

void print_markdown(std::ostream& out, const std::vector<ComparisonRow>& rows) {
  out << "| stage | ours | peer | peer time | ours/peer |\n";
  out << "|---|---:|---|---:|---:|\n";
  for (const ComparisonRow& r : rows) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.3g", r.ratio());
    out << "| " << r.stage << " | " << format_seconds(r.ours_s) << " | " << r.peer << " | "
        << format_seconds(r.peer_s) << " | " << ratio << " |\n";
  }
}

void write_json(const fs::path& file, const std::vector<ComparisonRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const ComparisonRow& r : rows) {
    j.push_back({{"stage", r.stage},
                 {"ours_s", r.ours_s},
                 {"peer", r.peer},
                 {"peer_s", r.peer_s},
                 {"ratio", r.ratio()},
                 {"isa", r.isa.empty() ? std::string(core::to_string(core::isa_level())) : r.isa},
                 {"cpu", r.cpu.empty() ? core::cpu_model_name() : r.cpu}});
  }
  try {
    core::write_file_atomically(file, j.dump(2) + "\n");
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("write_json: ") + e.what());
  }
}

std::vector<ComparisonRow> read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open for reading");
  std::vector<ComparisonRow> rows;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_array()) throw std::runtime_error("top level is not an array of rows");
    for (const nlohmann::json& r : j) {
      ComparisonRow row;
      row.stage = r.at("stage").get<std::string>();
      row.ours_s = r.at("ours_s").get<double>();
      row.peer = r.at("peer").get<std::string>();
      row.peer_s = r.at("peer_s").get<double>();
      row.isa = r.value("isa", std::string());
      row.cpu = r.value("cpu", std::string());
      rows.push_back(std::move(row));
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file.string() + ": malformed comparison JSON (" + e.what() + ")");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + ": malformed comparison JSON (" + e.what() + ")");
  }
  return rows;
}

std::optional<fs::path> scene15_dir() {
  fs::path dir = CENTRIST_SCENE15_DIR;
  if (const char* env = std::getenv("CENTRIST_SCENE15"); env && *env) dir = env;
  std::error_code ec;
  if (fs::is_directory(dir / "MITcoast", ec)) return dir;
  return std::nullopt;
}

std::optional<fs::path> scene15_or_skip(const char* program, const ComparisonArgs& args) {
  auto root = scene15_dir();
  if (!root) {
    std::cout << program << ": 15-scene dataset not found (set CENTRIST_SCENE15); nothing measured\n";
    if (args.json) write_json(*args.json, {});
  }
  return root;
}

std::vector<fs::path> scene15_sample(const fs::path& root, std::size_t n) {
  std::vector<std::vector<fs::path>> classes;
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& d : dirs) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(d)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (e.is_regular_file() && (ext == ".jpg" || ext == ".jpeg" || ext == ".png")) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (!files.empty()) classes.push_back(std::move(files));
  }
  std::vector<fs::path> out;
  for (std::size_t k = 0; out.size() < n; ++k) {
    bool any = false;
    for (const auto& files : classes) {
      if (k < files.size() && out.size() < n) {
        out.push_back(files[k]);
        any = true;
      }
    }
    if (!any) break;
  }
  return out;
}

}  // namespace centrist::bench
