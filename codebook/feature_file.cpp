#include "codebook/feature_file.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <deque>
#include <cstring>
#include <functional>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/checksum.hpp"
#include "core/enum_names.hpp"
#include "core/errors.hpp"
#include "core/file_bytes.hpp"
#include "core/spill_file.hpp"

namespace centrist::codebook {
namespace fs = std::filesystem;

namespace {

static_assert(std::endian::native == std::endian::little, "feature files are written on little-endian hosts");

constexpr char kMagic[8] = {'C', 'N', 'T', 'R', 'F', 'E', 'A', 'T'};
constexpr char kNpyMagic[6] = {'\x93', 'N', 'U', 'M', 'P', 'Y'};
constexpr std::size_t kAlign = 64;
constexpr std::string_view kCsvTag = "# centrist-features ";

bool valid_key(std::string_view key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '-';
  });
}

bool has_newline(std::string_view s) { return s.find_first_of("\r\n") != std::string_view::npos; }

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

void put_string(std::string& out, std::string_view s) {
  put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}

// Bounds-checked reads from a byte buffer; failures throw InputError.
class Reader {
 public:
  Reader(const std::string& bytes, std::size_t end, const fs::path& file) : bytes_(bytes), end_(end), file_(file) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string get_string() {
    const auto n = get<std::uint32_t>();
    need(n);
    std::string s(bytes_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  std::size_t pos() const noexcept { return pos_; }

 private:
  void need(std::size_t n) const {
    if (end_ - pos_ < n) throw InputError(file_, "truncated or damaged features header");
  }
  const std::string& bytes_;
  std::size_t end_;
  std::size_t pos_ = 0;
  const fs::path& file_;
};

// ---- CSV helpers ----------------------------------------------------------

std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

void append_float(std::string& out, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// Splits one CSV line (RFC 4180 quoting, no embedded newlines). Quoted
// fields are unescaped into `storage` (a deque: the views stay valid).
std::vector<std::string_view> split_csv(std::string_view line, std::deque<std::string>& storage) {
  std::vector<std::string_view> fields;
  storage.clear();
  std::size_t i = 0;
  while (true) {
    if (i < line.size() && line[i] == '"') {
      std::string f;
      ++i;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        f += line[i++];
      }
      storage.push_back(std::move(f));
      fields.emplace_back(storage.back());
    } else {
      const std::size_t end = std::min(line.find(',', i), line.size());
      fields.push_back(line.substr(i, end - i));
      i = end;
    }
    // Anything but a comma after a field ends the line; junk after a
    // closing quote then shows up as a wrong field count.
    if (i >= line.size() || line[i] != ',') break;
    ++i;
    if (i == line.size()) {
      fields.emplace_back();
      break;
    }
  }
  return fields;
}

std::string metadata_lines(const FeatureTable& t) {
  std::string out;
  out += kCsvTag;
  out += std::to_string(kFeatureFileVersion);
  out += '\n';
  for (const auto& [k, v] : t.metadata) out += "# meta " + k + "=" + v + "\n";
  for (const auto& c : t.class_names) out += "# class " + c + "\n";
  return out;
}

// Parses the "# ..." lines at the top of a CSV text; returns the offset of
// the first other line.
std::size_t parse_metadata(const std::string& text, const fs::path& file, FeatureTable& t) {
  if (text.compare(0, kCsvTag.size(), kCsvTag) != 0) {
    throw InputError(file, "not a features file (no binary or .npy magic, and no '# centrist-features' CSV line)");
  }
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size() && text[pos] == '#') {
    ++line_no;
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line(text.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_no == 1) {
      const std::string_view version = line.substr(kCsvTag.size());
      unsigned v = 0;
      const auto r = std::from_chars(version.data(), version.data() + version.size(), v);
      if (r.ec != std::errc() || r.ptr != version.data() + version.size()) {
        throw InputError(file, "line 1: bad features version '" + std::string(version) + "'");
      }
      if (v > kFeatureFileVersion) {
        throw InputError(file, "features format version " + std::to_string(v) + " is newer than this program's (" +
                                   std::to_string(kFeatureFileVersion) + ")");
      }
    } else if (line.rfind("# meta ", 0) == 0) {
      const std::string_view kv = line.substr(7);
      const std::size_t eq = kv.find('=');
      if (eq == std::string_view::npos || !valid_key(kv.substr(0, eq))) {
        throw InputError(file, "line " + std::to_string(line_no) + ": metadata must be '# meta key=value'");
      }
      t.metadata.emplace_back(std::string(kv.substr(0, eq)), std::string(kv.substr(eq + 1)));
    } else if (line.rfind("# class ", 0) == 0) {
      t.class_names.emplace_back(line.substr(8));
    }  // other comment lines are ignored
    pos = end + 1;
  }
  return std::min(pos, text.size());
}

// The whole of `s` as a T; `what` ends the error message ("'x' is not a number").
template <class T>
T parse_field(std::string_view s, const fs::path& file, std::size_t line_no, std::string_view field,
              std::string_view what) {
  T v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw InputError(file, "line " + std::to_string(line_no) + ": " + std::string(field) + "'" + std::string(s) +
                               "' is not " + std::string(what));
  }
  return v;
}

float parse_float(std::string_view s, const fs::path& file, std::size_t line_no) {
  return parse_field<float>(s, file, line_no, "", "a number");
}

int parse_label(std::string_view s, const fs::path& file, std::size_t line_no) {
  return parse_field<int>(s, file, line_no, "label ", "an integer");
}

// Iterates over the data lines of a CSV text from `pos`: fn(line, line_no).
template <typename Fn>
void for_lines(const std::string& text, std::size_t pos, std::size_t first_line_no, const Fn& fn) {
  std::size_t line_no = first_line_no;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line(text.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty()) fn(line, line_no);
    ++line_no;
    pos = end + 1;
  }
}

std::size_t count_lines(const std::string& text, std::size_t end) {
  return static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
}

// ---- writers ----------------------------------------------------------------

// The rows a writer emits, a chunk at a time: in memory (write_features) or
// read back from a spill file (FeatureFileWriter).
struct RowSource {
  std::size_t rows = 0;
  std::size_t dims = 0;
  /// Rows [first, first + count) as a pointer valid until the next call.
  std::function<const float*(std::size_t first, std::size_t count)> chunk;
};

constexpr std::size_t kChunkRows = 1024;

template <typename Fn>
void for_chunks(const RowSource& src, const Fn& fn) {
  for (std::size_t first = 0; first < src.rows; first += kChunkRows) {
    const std::size_t count = std::min(kChunkRows, src.rows - first);
    fn(first, count, src.chunk(first, count));
  }
}

void write_binary(const fs::path& file, const FeatureTable& t, const RowSource& src) {
  std::string head;
  head.append(kMagic, sizeof kMagic);
  put<std::uint32_t>(head, kFeatureFileVersion);
  put<std::uint32_t>(head, 0);  // header size, patched below
  put<std::uint64_t>(head, src.rows);
  put<std::uint64_t>(head, src.dims);
  put<std::uint32_t>(head, static_cast<std::uint32_t>(t.class_names.size()));
  put<std::uint32_t>(head, static_cast<std::uint32_t>(t.metadata.size()));
  for (const auto& [k, v] : t.metadata) {
    put_string(head, k);
    put_string(head, v);
  }
  for (const auto& c : t.class_names) put_string(head, c);
  for (std::size_t i = 0; i < src.rows; ++i) {
    put<std::int32_t>(head, t.labels[i]);
    put_string(head, t.paths[i]);
  }
  head.resize((head.size() + kAlign - 1) / kAlign * kAlign, '\0');
  const auto header_size = static_cast<std::uint32_t>(head.size());
  std::memcpy(head.data() + 12, &header_size, 4);
  core::write_file_atomically(file, [&](std::ostream& out) {
    out.write(head.data(), static_cast<std::streamsize>(head.size()));
    std::uint32_t sum = core::crc32(head.data(), head.size());
    for_chunks(src, [&](std::size_t, std::size_t count, const float* rows) {
      const std::size_t bytes = count * src.dims * sizeof(float);
      out.write(reinterpret_cast<const char*>(rows), static_cast<std::streamsize>(bytes));
      sum = core::crc32(rows, bytes, sum);
    });
    out.write(reinterpret_cast<const char*>(&sum), 4);
  });
}

void write_csv(const fs::path& file, const FeatureTable& t, const RowSource& src) {
  core::write_file_atomically(file, [&](std::ostream& out) {
    std::string line = metadata_lines(t);
    line += "path,label,class";
    for (std::size_t d = 0; d < src.dims; ++d) line += ",f" + std::to_string(d);
    line += '\n';
    out << line;
    for_chunks(src, [&](std::size_t first, std::size_t count, const float* rows) {
      for (std::size_t i = first; i < first + count; ++i) {
        line = csv_field(t.paths[i]);
        line += ',' + std::to_string(t.labels[i]) + ',';
        if (t.labels[i] >= 0) line += csv_field(t.class_names[static_cast<std::size_t>(t.labels[i])]);
        const float* row = rows + (i - first) * src.dims;
        for (std::size_t d = 0; d < src.dims; ++d) {
          line += ',';
          append_float(line, row[d]);
        }
        line += '\n';
        out << line;
      }
    });
  });
}

void write_npy(const fs::path& file, const FeatureTable& t, const RowSource& src) {
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(src.rows) + ", " +
                     std::to_string(src.dims) + "), }";
  // Magic (6) + version (2) + header length (2) + dict + padding + '\n' is a
  // multiple of 64 (NumPy format 1.0).
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((kAlign - unpadded % kAlign) % kAlign, ' ');
  dict += '\n';
  if (dict.size() > 65535) throw std::invalid_argument("write_features: .npy header too long");
  std::string head(kNpyMagic, sizeof kNpyMagic);
  head += '\x01';
  head += '\x00';
  put<std::uint16_t>(head, static_cast<std::uint16_t>(dict.size()));
  head += dict;
  core::write_file_atomically(file, [&](std::ostream& out) {
    out.write(head.data(), static_cast<std::streamsize>(head.size()));
    for_chunks(src, [&](std::size_t, std::size_t count, const float* rows) {
      out.write(reinterpret_cast<const char*>(rows), static_cast<std::streamsize>(count * src.dims * sizeof(float)));
    });
  });
  core::write_file_atomically(npy_labels_path(file), [&](std::ostream& out) {
    std::string text = metadata_lines(t);
    text += "index,label,class,path\n";
    for (std::size_t i = 0; i < src.rows; ++i) {
      text += std::to_string(i) + ',' + std::to_string(t.labels[i]) + ',';
      if (t.labels[i] >= 0) text += csv_field(t.class_names[static_cast<std::size_t>(t.labels[i])]);
      text += ',' + csv_field(t.paths[i]) + '\n';
    }
    out << text;
  });
}

// ---- readers ----------------------------------------------------------------

FeatureTable read_binary(const std::string& bytes, const fs::path& file) {
  if (bytes.size() < 44) throw InputError(file, "truncated features file (" + std::to_string(bytes.size()) + " bytes)");
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  Reader in(bytes, bytes.size() - 4, file);
  in.get<std::uint64_t>();  // magic, checked by the caller
  const auto version = in.get<std::uint32_t>();
  if (version > kFeatureFileVersion) {
    throw InputError(file, "features format version " + std::to_string(version) + " is newer than this program's (" +
                               std::to_string(kFeatureFileVersion) + ")");
  }
  if (version == 0) throw InputError(file, "features format version 0 is invalid");
  {
    if (core::crc32(bytes.data(), bytes.size() - 4) != stored) throw InputError(file, "features file is damaged (CRC mismatch) or truncated");
  }
  const auto header_size = in.get<std::uint32_t>();
  const auto rows = in.get<std::uint64_t>();
  const auto dims = in.get<std::uint64_t>();
  const auto classes = in.get<std::uint32_t>();
  const auto entries = in.get<std::uint32_t>();
  if (dims > 0 && rows > (std::numeric_limits<std::uint64_t>::max() / sizeof(float)) / dims) {
    throw InputError(file, "features header with an impossible shape");
  }
  if (header_size % kAlign != 0 || header_size > bytes.size() - 4 ||
      (bytes.size() - 4 - header_size) != rows * dims * sizeof(float)) {
    throw InputError(file, "features file size does not match its header (" + std::to_string(rows) + " x " +
                               std::to_string(dims) + ")");
  }
  Reader header(bytes, header_size, file);
  for (int i = 0; i < 5; ++i) header.get<std::uint64_t>();  // the 40 bytes of fixed fields read above
  FeatureTable t;
  for (std::uint32_t i = 0; i < entries; ++i) {
    std::string k = header.get_string();
    std::string v = header.get_string();
    t.metadata.emplace_back(std::move(k), std::move(v));
  }
  for (std::uint32_t i = 0; i < classes; ++i) t.class_names.push_back(header.get_string());
  if (rows > bytes.size()) throw InputError(file, "features header with an impossible row count");
  t.labels.reserve(static_cast<std::size_t>(rows));
  t.paths.reserve(static_cast<std::size_t>(rows));
  for (std::uint64_t i = 0; i < rows; ++i) {
    t.labels.push_back(header.get<std::int32_t>());
    t.paths.push_back(header.get_string());
  }
  t.features.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(dims));
  if (rows * dims > 0) {
    std::memcpy(t.features.data(), bytes.data() + header_size, static_cast<std::size_t>(rows * dims) * sizeof(float));
  }
  return t;
}

FeatureTable read_csv(const std::string& text, const fs::path& file) {
  FeatureTable t;
  std::size_t pos = parse_metadata(text, file, t);
  const std::size_t header_line_no = count_lines(text, pos) + 1;
  const std::size_t header_end = std::min(text.find('\n', pos), text.size());
  std::string_view header(text.data() + pos, header_end - pos);
  if (!header.empty() && header.back() == '\r') header.remove_suffix(1);
  if (header.rfind("path,label,class", 0) != 0) {
    throw InputError(file, "line " + std::to_string(header_line_no) + ": expected the header 'path,label,class,f0,...'");
  }
  const std::size_t dims = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) - 2;
  std::vector<float> values;
  std::deque<std::string> scratch;
  for_lines(text, header_end + 1, header_line_no + 1, [&](std::string_view line, std::size_t line_no) {
    const auto fields = split_csv(line, scratch);
    if (fields.size() != dims + 3) {
      throw InputError(file, "line " + std::to_string(line_no) + ": " + std::to_string(fields.size()) +
                                 " fields, expected " + std::to_string(dims + 3));
    }
    t.paths.emplace_back(fields[0]);
    t.labels.push_back(parse_label(fields[1], file, line_no));
    for (std::size_t d = 0; d < dims; ++d) values.push_back(parse_float(fields[3 + d], file, line_no));
  });
  t.features = Eigen::Map<const RowMatrixXf>(values.data(), static_cast<Eigen::Index>(t.paths.size()),
                                             static_cast<Eigen::Index>(dims));
  return t;
}

FeatureTable read_npy(const std::string& bytes, const fs::path& file) {
  if (bytes.size() < 10 || static_cast<unsigned char>(bytes[6]) != 1) {
    throw InputError(file, "unsupported .npy version (expected 1.0)");
  }
  std::uint16_t header_len = 0;
  std::memcpy(&header_len, bytes.data() + 8, 2);
  if (bytes.size() < 10u + header_len) throw InputError(file, "truncated .npy header");
  const std::string dict = bytes.substr(10, header_len);
  if (dict.find("'descr': '<f4'") == std::string::npos || dict.find("'fortran_order': False") == std::string::npos) {
    throw InputError(file, ".npy array is not little-endian float32 in C order");
  }
  const std::size_t shape = dict.find("'shape': (");
  unsigned long long rows = 0, cols = 0;
  if (shape == std::string::npos ||
      std::sscanf(dict.c_str() + shape, "'shape': (%llu, %llu)", &rows, &cols) != 2) {
    throw InputError(file, ".npy array is not two-dimensional");
  }
  if (cols > 0 && rows > bytes.size() / cols) throw InputError(file, ".npy shape does not match the file size");
  if (bytes.size() - 10 - header_len != rows * cols * sizeof(float)) {
    throw InputError(file, ".npy data size does not match its shape (" + std::to_string(rows) + " x " +
                               std::to_string(cols) + ")");
  }
  const fs::path labels_file = npy_labels_path(file);
  std::error_code ec;
  if (!fs::exists(labels_file, ec)) throw InputError(labels_file, "labels file of " + file.string() + " is missing");
  const std::string text = core::read_file_text(labels_file, "a labels file");
  FeatureTable t;
  const std::size_t pos = parse_metadata(text, labels_file, t);
  const std::size_t header_line_no = count_lines(text, pos) + 1;
  const std::size_t header_end = std::min(text.find('\n', pos), text.size());
  if (text.compare(pos, 22, "index,label,class,path") != 0) {
    throw InputError(labels_file, "line " + std::to_string(header_line_no) + ": expected 'index,label,class,path'");
  }
  std::deque<std::string> scratch;
  for_lines(text, header_end + 1, header_line_no + 1, [&](std::string_view line, std::size_t line_no) {
    const auto fields = split_csv(line, scratch);
    if (fields.size() != 4) {
      throw InputError(labels_file, "line " + std::to_string(line_no) + ": expected 4 fields");
    }
    t.labels.push_back(parse_label(fields[1], labels_file, line_no));
    t.paths.emplace_back(fields[3]);
  });
  if (t.labels.size() != rows) {
    throw InputError(labels_file, std::to_string(t.labels.size()) + " rows, but " + file.string() + " holds " +
                                      std::to_string(rows));
  }
  t.features.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  if (rows * cols > 0) {
    std::memcpy(t.features.data(), bytes.data() + 10 + header_len, static_cast<std::size_t>(rows * cols) * sizeof(float));
  }
  return t;
}

}  // namespace

CENTRIST_ENUM_NAMES(FeatureFormat, feature_format_from_string, "feature format",
                    {FeatureFormat::binary, "binary"}, {FeatureFormat::csv, "csv"}, {FeatureFormat::npy, "npy"})

std::optional<FeatureFormat> feature_format_from_extension(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".csv") return FeatureFormat::csv;
  if (ext == ".npy") return FeatureFormat::npy;
  return std::nullopt;
}

std::optional<std::string> FeatureTable::meta(std::string_view key) const {
  for (const auto& [k, v] : metadata)
    if (k == key) return v;
  return std::nullopt;
}

void FeatureTable::validate() const { validate_rows(rows()); }

void FeatureTable::validate_rows(std::size_t rows) const {
  if (paths.size() != rows || labels.size() != rows) {
    throw std::invalid_argument("FeatureTable: " + std::to_string(rows) + " feature rows, " +
                                std::to_string(labels.size()) + " labels and " + std::to_string(paths.size()) +
                                " paths");
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < -1 || labels[i] >= static_cast<int>(class_names.size())) {
      throw std::invalid_argument("FeatureTable: label " + std::to_string(labels[i]) + " of row " + std::to_string(i) +
                                  " is not in [-1, " + std::to_string(class_names.size()) + ")");
    }
  }
  for (const auto& [k, v] : metadata) {
    if (!valid_key(k) || has_newline(v)) {
      throw std::invalid_argument("FeatureTable: metadata '" + k + "' must be a [A-Za-z0-9_.-]+ key with a one-line value");
    }
  }
  for (const auto& c : class_names) {
    if (c.empty() || has_newline(c)) throw std::invalid_argument("FeatureTable: empty or multi-line class name");
  }
  for (const auto& p : paths) {
    if (has_newline(p)) throw std::invalid_argument("FeatureTable: image path with a newline: " + p);
  }
}

fs::path npy_labels_path(const fs::path& npy_file) {
  fs::path p = npy_file;
  p.replace_extension(".labels.csv");
  return p;
}

namespace {

void write_rows(const fs::path& file, const FeatureTable& table, const RowSource& src, FeatureFormat format) {
  switch (format) {
    case FeatureFormat::binary: write_binary(file, table, src); return;
    case FeatureFormat::csv: write_csv(file, table, src); return;
    case FeatureFormat::npy: write_npy(file, table, src); return;
  }
  throw std::invalid_argument("write_features: invalid format");
}

}  // namespace

void write_features(const fs::path& file, const FeatureTable& table, FeatureFormat format) {
  table.validate();
  RowSource src{table.rows(), table.dims(), [&table](std::size_t first, std::size_t) {
                  return table.features.data() + first * table.dims();
                }};
  write_rows(file, table, src, format);
}

FeatureFileWriter::FeatureFileWriter(fs::path file, FeatureFormat format, FeatureTable header, std::size_t dims,
                                     const fs::path& spill_directory, std::uint64_t memory_budget)
    : file_(std::move(file)), format_(format), table_(std::move(header)), dims_(dims),
      spill_directory_(spill_directory.empty() ? fs::temp_directory_path() : spill_directory),
      memory_budget_(memory_budget) {
  table_.features.resize(0, static_cast<Eigen::Index>(dims));
  table_.validate();
}

FeatureFileWriter::~FeatureFileWriter() = default;

void FeatureFileWriter::append(const RowMatrixXf& rows, const std::vector<std::string>& paths,
                               const std::vector<int>& labels) {
  if (finished_) throw std::logic_error("FeatureFileWriter::append after finish");
  if (static_cast<std::size_t>(rows.cols()) != dims_ || paths.size() != static_cast<std::size_t>(rows.rows()) ||
      labels.size() != paths.size()) {
    throw std::invalid_argument("FeatureFileWriter::append: " + std::to_string(rows.rows()) + " x " +
                                std::to_string(rows.cols()) + " rows with " + std::to_string(paths.size()) +
                                " paths and " + std::to_string(labels.size()) + " labels (dimension " +
                                std::to_string(dims_) + ")");
  }
  const auto values = static_cast<std::size_t>(rows.size());
  if (!rows_ && (memory_.size() + values) * sizeof(float) > memory_budget_) {
    rows_ = std::make_unique<core::SpillFile>(spill_directory_);
    rows_->append(memory_.data(), static_cast<std::uint64_t>(memory_.size()) * sizeof(float));
    core::LargeVector<float>().swap(memory_);
  }
  if (rows_) {
    rows_->append(rows.data(), static_cast<std::uint64_t>(values) * sizeof(float));
  } else {
    memory_.insert(memory_.end(), rows.data(), rows.data() + values);
  }
  table_.paths.insert(table_.paths.end(), paths.begin(), paths.end());
  table_.labels.insert(table_.labels.end(), labels.begin(), labels.end());
}

void FeatureFileWriter::finish() {
  if (finished_) return;
  table_.validate_rows(table_.paths.size());
  std::vector<float> buffer;
  RowSource src{table_.paths.size(), dims_, [&](std::size_t first, std::size_t count) -> const float* {
                  if (!rows_) return memory_.data() + first * dims_;
                  buffer.resize(count * dims_);
                  rows_->read(first * dims_ * sizeof(float), buffer.data(), buffer.size() * sizeof(float));
                  return buffer.data();
                }};
  write_rows(file_, table_, src, format_);
  finished_ = true;
}

FeatureTable read_features(const fs::path& file) {
  const std::string bytes = core::read_file_text(file, "a features file");
  FeatureTable t;
  if (bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0) {
    t = read_binary(bytes, file);
  } else if (bytes.size() >= sizeof kNpyMagic && std::memcmp(bytes.data(), kNpyMagic, sizeof kNpyMagic) == 0) {
    t = read_npy(bytes, file);
  } else {
    t = read_csv(bytes, file);
  }
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(file, e.what());
  }
  return t;
}

}  // namespace centrist::codebook
