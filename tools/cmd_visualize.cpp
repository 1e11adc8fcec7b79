// `centrist visualize`: the paper's codeword maps (Wu & Rehg Fig. 16): every
// pixel coloured by the codeword nearest to the CENTRIST of the 16x16 window
// around it, plus a sheet (input | census transform | codeword map) with a
// legend of the most frequent codewords.
#include <cstdio>
#include <set>

#include <opencv2/imgproc.hpp>

#include "codebook/codebook.hpp"
#include "codebook/codeword_map.hpp"
#include "codebook/codeword_map_render.hpp"
#include "core/census_transform.hpp"
#include "core/errors.hpp"
#include "core/image_input.hpp"
#include "core/text_format.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/draw_sheet.hpp"
#include "tools/terminal_progress.hpp"

namespace centrist::tools {
namespace fs = std::filesystem;
namespace {

struct VisualizeOptions {
  std::string codebook;
  std::vector<std::string> images;
  std::string out;
  bool ct = false;
  std::size_t legend = 12;
  CommonOptions common;
};

// The census-transform image padded back to the input size (its one-pixel
// border has no census value: neutral grey).
cv::Mat3b ct_panel(const cv::Mat1b& ct, cv::Size size) {
  cv::Mat1b padded(size, static_cast<unsigned char>(128));
  ct.copyTo(padded(cv::Rect(core::kCensusBorder, core::kCensusBorder, ct.cols, ct.rows)));
  cv::Mat3b bgr;
  cv::cvtColor(padded, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// A file stem not used yet by this run (two inputs may share a name).
std::string unique_stem(const fs::path& image, std::set<std::string>& used) {
  const std::string stem = image.stem().string();
  std::string name = stem;
  for (int k = 2; !used.insert(name).second; ++k) name = stem + "-" + std::to_string(k);
  return name;
}

void visualize_one(const fs::path& image, const fs::path& out_dir, const std::string& stem,
                   const codebook::CodewordMapper& mapper, const VisualizeOptions& o) {
  const codebook::Codebook& book = mapper.codebook();
  const cv::Mat1b gray =
      core::read_image(image, core::ImageParams{book.resolution(), mapper.window() + 2 * core::kCensusBorder});
  codebook::CodewordMapStats stats;
  const cv::Mat1i words = mapper.map(gray, &stats);
  const cv::Mat3b map = codebook::render_codeword_map(words);
  const cv::Mat1b ct = core::census_transform(gray);

  const auto top = codebook::most_frequent_codewords(words, book.size(), o.legend);
  std::vector<LegendEntry> legend;
  for (const auto& s : top) legend.push_back({codebook::codeword_colour(s.word), "#" + std::to_string(s.word) + "  " + core::format_percent(s.fraction)});
  legend.push_back({codebook::outside_colour(), "window leaves the CT image"});
  if (book.patch_params().min_variance > 0.0f) {
    char label[96];
    std::snprintf(label, sizeof label, "uniform window (variance < %g), left out", book.patch_params().min_variance);
    legend.push_back({codebook::excluded_colour(), label});
  }
  cv::Mat3b input;
  cv::cvtColor(gray, input, cv::COLOR_GRAY2BGR);
  const std::string heading = image.filename().string() + "  " + std::to_string(gray.cols) + "x" +
                              std::to_string(gray.rows) + "   codebook " + fs::path(o.codebook).filename().string() +
                              ": " + std::to_string(book.size()) + " words, " + codebook::to_string(book.kernel()) +
                              ", " + codebook::to_string(book.patch_params().normalization) + " patches";
  const std::size_t used = codebook::most_frequent_codewords(words, book.size(), static_cast<std::size_t>(book.size())).size();
  const cv::Mat3b sheet = draw_sheet(
      heading,
      {{"input", input},
       {"census transform", ct_panel(ct, gray.size())},
       {"codeword map (" + std::to_string(used) + " codewords used)", map}},
      "most frequent codewords (share of the pixels that have one):", legend);

  const fs::path map_file = out_dir / (stem + "-codewords.png");
  const fs::path sheet_file = out_dir / (stem + "-sheet.png");
  write_png(map_file, map);
  write_png(sheet_file, sheet);
  std::string written = map_file.string() + ", " + sheet_file.string();
  if (o.ct) {
    const fs::path ct_file = out_dir / (stem + "-ct.png");
    write_png(ct_file, ct);
    written += ", " + ct_file.string();
  }
  std::printf("%s: wrote %s (%zu codewords used%s; %zu of %zu windows uniform, %zu re-checked exactly)\n",
              image.string().c_str(), written.c_str(), used,
              top.empty() ? "" : ("; most frequent #" + std::to_string(top[0].word) + " " + core::format_percent(top[0].fraction)).c_str(),
              stats.excluded, stats.windows, stats.fallbacks);
}

int run_visualize(const VisualizeOptions& o) {
  ThreadLimit threads(o.common.threads);
  const codebook::Codebook book = codebook::Codebook::load(o.codebook);
  const fs::path out_dir = o.out;
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) throw InputError(out_dir, "--out must be a folder");
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir, ec)) throw InputError(out_dir, "cannot create the output folder");
  const codebook::CodewordMapper mapper(book);
  std::set<std::string> stems;
  int failures = 0;
  for (const std::string& image : o.images) {
    if (interrupt_requested()) throw Cancelled();
    try {
      visualize_one(image, out_dir, unique_stem(image, stems), mapper, o);
    } catch (const InputError& e) {
      std::fprintf(stderr, "centrist: error: %s\n", e.what());
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

void add_visualize_command(CLI::App& app) {
  auto o = std::make_shared<VisualizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "visualize", "draw codeword maps: every pixel coloured by the codeword of the 16x16 window around it");
  cmd->add_option("--codebook", o->codebook, "codebook file (from `centrist codebook`)")->required();
  cmd->add_option("images", o->images, "input images")->required();
  cmd->add_option("--out", o->out, "output folder (created if missing): <name>-codewords.png, <name>-sheet.png")
      ->required();
  cmd->add_flag("--ct", o->ct, "also write the census-transform image, <name>-ct.png");
  cmd->add_option("--legend", o->legend, "codewords listed in the sheet's legend")->capture_default_str()->check(CLI::Range(0, 256));
  add_common_options(*cmd, o->common);
  set_command_run(*cmd, [o] { return run_visualize(*o); });
}

}  // namespace centrist::tools
