#include "core/dataset.hpp"

#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "core/random.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {
namespace fs = std::filesystem;

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";
}

TEST(Dataset, ScanSortsClassesAndFilesAndIgnoresOthers) {
  testing::ScratchDir dir("dataset-scan");
  touch(dir / "b/2.jpg");
  touch(dir / "b/10.png");
  touch(dir / "a/x.JPG");
  touch(dir / "a/readme.txt");
  touch(dir / "a/.hidden.jpg");
  touch(dir / "stray.jpg");
  const Dataset d = scan_dataset(dir.path());
  ASSERT_EQ(d.class_names, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(d.images.size(), 3u);
  EXPECT_EQ(d.images[0].path.filename(), "x.JPG");
  EXPECT_EQ(d.images[1].path.filename(), "10.png");
  EXPECT_EQ(d.images[2].path.filename(), "2.jpg");
  EXPECT_EQ(d.images[2].label, 1);
  EXPECT_EQ(d.class_counts(), (std::vector<std::size_t>{1, 2}));
}

TEST(Dataset, ErrorsNameTheFolder) {
  testing::ScratchDir dir("dataset-errors");
  EXPECT_THROW(scan_dataset(dir / "missing"), InputError);
  EXPECT_THROW(scan_dataset(dir.path()), InputError);  // no class folders
  touch(dir / "a/1.jpg");
  fs::create_directories(dir / "empty");
  try {
    scan_dataset(dir.path());
    FAIL() << "empty class folder accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no image"), std::string::npos);
  }
}

Dataset fake_dataset(std::vector<int> counts) {
  Dataset d;
  for (std::size_t c = 0; c < counts.size(); ++c) {
    // Appended, not `"c" + std::to_string(c)`: GCC 12 warns (-Wrestrict, a
    // false positive of its inlined string insert) on literal + temporary.
    std::string name = "c";
    name += std::to_string(c);
    d.class_names.push_back(name);
    for (int i = 0; i < counts[c]; ++i) {
      std::string path = name;
      path += '/';
      path += std::to_string(i);
      d.images.push_back({path, static_cast<int>(c)});
    }
  }
  return d;
}

TEST(Split, DeterministicDisjointAndComplete) {
  const Dataset d = fake_dataset({210, 410, 300});
  const Split a = random_split(d, 100, 42);
  const Split b = random_split(d, 100, 42);
  EXPECT_EQ(a.train, b.train);
  EXPECT_EQ(a.test, b.test);
  EXPECT_EQ(a.train.size(), 300u);
  EXPECT_EQ(a.test.size(), 620u);
  std::set<std::size_t> all(a.train.begin(), a.train.end());
  for (auto i : a.test) EXPECT_TRUE(all.insert(i).second) << "index in both train and test";
  EXPECT_EQ(all.size(), d.images.size());
  std::vector<int> per_class(3, 0);
  for (auto i : a.train) ++per_class[d.images[i].label];
  EXPECT_EQ(per_class, (std::vector<int>{100, 100, 100}));
  EXPECT_NE(random_split(d, 100, 43).train, a.train);
}

TEST(Split, KnownValuesDoNotDependOnThePlatform) {
  // Pinned: these come from our own xoshiro256** + Fisher-Yates, so they must
  // be the same on every machine and standard library.
  Rng rng(12345);
  EXPECT_EQ(rng.next(), 13720838825685603483ULL);
  EXPECT_EQ(rng.next(), 2398916695208396998ULL);
  // Class 0 of seed 1 shuffles 0..9 to 8 6 1 5 4 2 0 9 3 7: the first three train.
  const Split s = random_split(fake_dataset({10}), 3, 1);
  EXPECT_EQ(s.train, (std::vector<std::size_t>{1, 6, 8}));
  EXPECT_EQ(s.test, (std::vector<std::size_t>{0, 2, 3, 4, 5, 7, 9}));
}

TEST(Split, TooFewImagesIsAnError) {
  EXPECT_THROW(random_split(fake_dataset({5, 100}), 5, 1), std::invalid_argument);
}

TEST(Split, ReadFromAFileByClassAndName) {
  testing::ScratchDir dir("dataset-split-file");
  touch(dir / "a/1.jpg");
  touch(dir / "a/2.jpg");
  touch(dir / "b/3.jpg");
  touch(dir / "b/4.jpg");
  const Dataset d = scan_dataset(dir.path());
  std::ofstream(dir / "split.txt") << "# fixed split\ntest b/4.jpg\ntrain a/2.jpg\r\n\ntrain b/3.jpg\n";
  const Split s = read_split_file(d, dir / "split.txt");
  EXPECT_EQ(s.train, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(s.test, (std::vector<std::size_t>{3}));
  const auto error_of = [&](const std::string& text) {
    std::ofstream(dir / "bad.txt") << text;
    try {
      (void)read_split_file(d, dir / "bad.txt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("train a/1.jpg\nvalidate a/2.jpg\n").find("line 2"), std::string::npos);
  EXPECT_NE(error_of("train a/9.jpg\n").find("'a/9.jpg' is not an image"), std::string::npos);
  EXPECT_NE(error_of("train a/1.jpg\ntest a/1.jpg\n").find("listed twice"), std::string::npos);
  EXPECT_NE(error_of("train\n").find("bad.txt"), std::string::npos);
  EXPECT_THROW((void)read_split_file(d, dir / "missing.txt"), InputError);
}

TEST(Split, TheFixedSceneSplitHasOneHundredTrainingImagesPerClass) {
  const auto root = testing::scene15_dir();
  if (!root) GTEST_SKIP() << "15-scene not found (set CENTRIST_SCENE15)";
  const fs::path file = root->parent_path() / "scene15-fixed-split.txt";
  if (!fs::exists(file)) GTEST_SKIP() << file << " not found";
  const Dataset d = scan_dataset(*root);
  const Split s = read_split_file(d, file);
  EXPECT_EQ(s.train.size(), 1500u);
  EXPECT_EQ(s.train.size() + s.test.size(), d.images.size());
  std::vector<std::size_t> per_class(d.class_names.size(), 0);
  for (std::size_t i : s.train) ++per_class[static_cast<std::size_t>(d.images[i].label)];
  for (std::size_t n : per_class) EXPECT_EQ(n, 100u);
}

TEST(Split, FirstPerClass) {
  const Dataset d = fake_dataset({3, 5});
  EXPECT_EQ(first_per_class(d, 2), (std::vector<std::size_t>{0, 1, 3, 4}));
  EXPECT_EQ(first_per_class(d, 4), (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6}));
}

}  // namespace
}  // namespace centrist::core
