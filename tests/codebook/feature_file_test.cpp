#include "codebook/feature_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "core/errors.hpp"
#include "core/random.hpp"
#include "support/test_support.hpp"

namespace centrist::codebook {
namespace {
namespace fs = std::filesystem;

FeatureTable sample_table(int rows, int dims) {
  FeatureTable t;
  t.class_names = {"bedroom", "MITcoast", "odd,name \"quoted\""};
  t.metadata = {{"encoder", "bow"}, {"words", "200"}, {"note", "a=b, c"}};
  t.features.resize(rows, dims);
  core::Rng rng(5);
  for (int i = 0; i < rows; ++i) {
    t.labels.push_back(i % 4 == 3 ? -1 : i % 3);
    t.paths.push_back("/data/class " + std::to_string(i % 3) + "/img," + std::to_string(i) + ".jpg");
    for (int d = 0; d < dims; ++d) {
      // Awkward floats: tiny, huge, negative, exact zeros, many digits.
      const double u = rng.uniform();
      t.features(i, d) = d % 5 == 0 ? 0.0f : static_cast<float>((u - 0.3) * std::pow(10.0, static_cast<int>(rng.below(12)) - 6));
    }
  }
  return t;
}

void expect_equal(const FeatureTable& a, const FeatureTable& b) {
  EXPECT_EQ(a.class_names, b.class_names);
  EXPECT_EQ(a.paths, b.paths);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.metadata, b.metadata);
  ASSERT_EQ(a.features.rows(), b.features.rows());
  ASSERT_EQ(a.features.cols(), b.features.cols());
  EXPECT_TRUE(a.features == b.features);  // bit-exact, also through text
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& f, const std::string& bytes) { std::ofstream(f, std::ios::binary) << bytes; }

TEST(FeatureFile, RoundTripsInEveryFormat) {
  centrist::testing::ScratchDir dir("features-roundtrip");
  const FeatureTable t = sample_table(13, 37);
  for (const auto format : {FeatureFormat::binary, FeatureFormat::csv, FeatureFormat::npy}) {
    const fs::path file = dir / ("f." + std::string(format == FeatureFormat::binary ? "cfeat" : to_string(format)));
    write_features(file, t, format);
    expect_equal(read_features(file), t);
  }
  EXPECT_TRUE(fs::exists(dir / "f.labels.csv"));
  // Empty tables too.
  FeatureTable empty;
  empty.class_names = {"a"};
  empty.features.resize(0, 8);
  write_features(dir / "e.cfeat", empty, FeatureFormat::binary);
  expect_equal(read_features(dir / "e.cfeat"), empty);
}

TEST(FeatureFile, BinaryMatrixIsAlignedAndLittleEndian) {
  centrist::testing::ScratchDir dir("features-layout");
  FeatureTable t = sample_table(2, 3);
  write_features(dir / "f.cfeat", t, FeatureFormat::binary);
  const std::string bytes = slurp(dir / "f.cfeat");
  ASSERT_EQ(bytes.compare(0, 8, "CNTRFEAT"), 0);
  std::uint32_t header = 0;
  std::memcpy(&header, bytes.data() + 12, 4);
  EXPECT_EQ(header % 64, 0u);
  EXPECT_EQ(bytes.size(), header + 2 * 3 * 4 + 4);
  float first = 0;
  std::memcpy(&first, bytes.data() + header + 4, 4);
  EXPECT_EQ(first, t.features(0, 1));
  // .npy: the data starts at a multiple of 64 too.
  write_features(dir / "f.npy", t, FeatureFormat::npy);
  const std::string npy = slurp(dir / "f.npy");
  std::uint16_t len = 0;
  std::memcpy(&len, npy.data() + 8, 2);
  EXPECT_EQ((10 + len) % 64, 0);
  EXPECT_NE(npy.find("'shape': (2, 3)"), std::string::npos);
}

TEST(FeatureFile, DamageIsReportedWithTheFileName) {
  centrist::testing::ScratchDir dir("features-damage");
  const FeatureTable t = sample_table(5, 9);
  const fs::path file = dir / "f.cfeat";
  write_features(file, t, FeatureFormat::binary);
  const std::string good = slurp(file);
  auto expect_error = [&](const std::string& bytes, const std::string& words) {
    spit(file, bytes);
    try {
      read_features(file);
      ADD_FAILURE() << "no error for: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("f.cfeat"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  expect_error(flipped, "CRC");
  expect_error(good.substr(0, good.size() - 10), "CRC");
  expect_error(good.substr(0, 20), "truncated");
  std::string newer = good;
  newer[8] = 9;
  expect_error(newer, "newer");
  expect_error("", "not a features file");
  EXPECT_THROW(read_features(dir / "missing.cfeat"), InputError);
}

TEST(FeatureFile, MalformedCsvNamesTheLine) {
  centrist::testing::ScratchDir dir("features-csv");
  const fs::path file = dir / "f.csv";
  write_features(file, sample_table(3, 4), FeatureFormat::csv);
  std::string text = slurp(file);
  const std::size_t last = text.rfind(",", text.size() - 2);
  spit(file, text.substr(0, last + 1) + "oops\n");
  try {
    read_features(file);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 11"), std::string::npos) << e.what();  // 7 "#" lines, header, 2 rows
    EXPECT_NE(std::string(e.what()).find("oops"), std::string::npos) << e.what();
  }
  // A missing .npy labels file is named.
  write_features(dir / "g.npy", sample_table(2, 2), FeatureFormat::npy);
  fs::remove(dir / "g.labels.csv");
  try {
    read_features(dir / "g.npy");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("g.labels.csv"), std::string::npos) << e.what();
  }
}

TEST(FeatureFile, InvalidTablesAreRefused) {
  centrist::testing::ScratchDir dir("features-invalid");
  FeatureTable t = sample_table(3, 2);
  t.labels[1] = 3;
  EXPECT_THROW(write_features(dir / "x.cfeat", t, FeatureFormat::binary), std::invalid_argument);
  t = sample_table(3, 2);
  t.paths.pop_back();
  EXPECT_THROW(write_features(dir / "x.cfeat", t, FeatureFormat::binary), std::invalid_argument);
  t = sample_table(3, 2);
  t.metadata.emplace_back("bad key", "v");
  EXPECT_THROW(write_features(dir / "x.cfeat", t, FeatureFormat::csv), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "x.cfeat"));
  EXPECT_EQ(feature_format_from_string("npy"), FeatureFormat::npy);
  EXPECT_THROW(feature_format_from_string("hdf5"), std::invalid_argument);
  EXPECT_EQ(feature_format_from_extension("a/b.csv"), FeatureFormat::csv);
  EXPECT_EQ(feature_format_from_extension("a/b.cfeat"), std::nullopt);
}

}  // namespace
}  // namespace centrist::codebook
