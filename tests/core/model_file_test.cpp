#include "core/model_file.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include <boost/crc.hpp>

#include "core/serialization.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {
namespace fs = std::filesystem;

struct Sample {
  std::string name;
  Eigen::MatrixXf weights;
  std::vector<int> labels;
  template <class Archive>
  void serialize(Archive& ar, const unsigned int /*version*/) {
    ar& boost::serialization::make_nvp("name", name);
    ar& boost::serialization::make_nvp("weights", weights);
    ar& boost::serialization::make_nvp("labels", labels);
  }
};

Sample make_sample() {
  Sample s{"demo", Eigen::MatrixXf::Random(5, 7), {1, 2, 3}};
  return s;
}

TEST(ModelFile, RoundTripInEveryArchiveFormat) {
  testing::ScratchDir dir("model-file");
  const Sample s = make_sample();
  for (ArchiveFormat f : {ArchiveFormat::binary, ArchiveFormat::text, ArchiveFormat::xml}) {
    const fs::path file = dir / ("s-" + to_string(f));
    save_object(file, "sample", s, f);
    const Sample back = load_object<Sample>(file, "sample");
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(back.weights, s.weights);
    EXPECT_EQ(back.labels, s.labels);
    EXPECT_EQ(serialize_to_string(back, f), serialize_to_string(s, f));
    EXPECT_EQ(read_model_header(file).kind, "sample");
  }
}

std::string load_error(const fs::path& file, const char* kind = "sample") {
  try {
    load_object<Sample>(file, kind);
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFile, EveryTruncationAndEveryBitFlipIsRejected) {
  testing::ScratchDir dir("model-file-damage");
  const fs::path good = dir / "good";
  save_object(good, "sample", make_sample());
  const std::string bytes = read_whole_file(good);
  const fs::path bad = dir / "bad";
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    std::ofstream(bad, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(n));
    ASSERT_FALSE(load_error(bad).empty()) << "prefix " << n << " accepted";
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string flipped = bytes;
    flipped[i] = static_cast<char>(flipped[i] ^ (1 << (i % 8)));
    std::ofstream(bad, std::ios::binary | std::ios::trunc).write(flipped.data(), static_cast<std::streamsize>(flipped.size()));
    ASSERT_FALSE(load_error(bad).empty()) << "bit flip at " << i << " accepted";
  }
  EXPECT_NE(load_error(good, "codebook").find("expected a 'codebook' file"), std::string::npos);
  EXPECT_NE(load_error(dir / "nothing").find("no such file"), std::string::npos);
}

TEST(ModelFile, NewerFormatVersionIsRejectedWithItsNumber) {
  testing::ScratchDir dir("model-file-version");
  std::string bytes = pack_model_file("sample", ArchiveFormat::binary, serialize_to_string(make_sample()));
  bytes[8] = 9;  // format version 9, then fix the header checksum so only the version differs
  std::string fixed = pack_model_file("sample", ArchiveFormat::binary, bytes.substr(kHeaderSize));
  fixed[8] = 9;
  // Recompute the header CRC the way the writer does.
  boost::crc_32_type crc;
  crc.process_bytes(fixed.data(), 60);
  for (int i = 0; i < 4; ++i) fixed[60 + i] = static_cast<char>((crc.checksum() >> (8 * i)) & 0xFF);
  std::ofstream(dir / "new", std::ios::binary).write(fixed.data(), static_cast<std::streamsize>(fixed.size()));
  EXPECT_NE(load_error(dir / "new").find("newer centrist"), std::string::npos);
}

TEST(ModelFile, FailedWriteLeavesTargetUntouched) {
  testing::ScratchDir dir("model-file-atomic");
  const fs::path file = dir / "keep";
  save_object(file, "sample", make_sample());
  const std::string before = read_whole_file(file);
  EXPECT_THROW(save_object(dir / "no-such-dir" / "x", "sample", make_sample()), InputError);
  EXPECT_EQ(read_whole_file(file), before);
  std::size_t entries = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1u) << "temporary file left behind";
}

}  // namespace
}  // namespace centrist::core
