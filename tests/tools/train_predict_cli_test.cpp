// `centrist train`, `centrist predict` and `centrist model info` on
// generated datasets: outputs, formats, exit codes, error messages and
// interruption.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "classifiers/pipeline/model.hpp"
#include "core/model_file.hpp"
#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::run_command;

using centrist::testing::quote;

// `centrist <args...>`.
std::string centrist_cmd(std::initializer_list<std::string> args) { return centrist::testing::centrist_command("", args); }

// The command with its stderr discarded (for machine-readable stdout).
std::string stdout_only(const std::string& command) {
  std::string s = "{ ";
  s += command;
  s += " 2>/dev/null; }";
  return s;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::size_t count_files(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

bool has_temporary_file(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

constexpr int kClasses = 4;
constexpr int kPerClass = 12;

// One dataset and one bag-of-words model trained through the CLI, shared by
// the tests that only read them.
class TrainedCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-train-predict");
    testing::write_synthetic_dataset(*dir_ / "data", kClasses, kPerClass);
    train_output_ = new std::string;
    train_code_ = run_command(centrist_cmd({"train --data", quote(*dir_ / "data"), "--out", quote(model()),
                                            "--words 16 --seed 2 -q"}),
                              train_output_);
  }
  static void TearDownTestSuite() {
    delete train_output_;
    delete dir_;
  }
  void SetUp() override { ASSERT_EQ(train_code_, 0) << *train_output_; }
  static fs::path data() { return *dir_ / "data"; }
  static fs::path model() { return *dir_ / "model.cnt"; }

  static testing::ScratchDir* dir_;
  static std::string* train_output_;
  static int train_code_;
};
testing::ScratchDir* TrainedCli::dir_ = nullptr;
std::string* TrainedCli::train_output_ = nullptr;
int TrainedCli::train_code_ = -1;

TEST_F(TrainedCli, TrainWritesALoadableModelAndReports) {
  EXPECT_NE(train_output_->find("trained bow model on 48 images of 4 classes"), std::string::npos) << *train_output_;
  EXPECT_NE(train_output_->find("training mean per-class accuracy"), std::string::npos) << *train_output_;
  const Model m = Model::load(model());
  EXPECT_EQ(m.encoder(), pipeline::EncoderKind::bow);
  EXPECT_EQ(m.num_classes(), kClasses);
  EXPECT_EQ(m.bow()->words(), 16);
  EXPECT_EQ(m.provenance().seed, 2u);
  EXPECT_EQ(m.provenance().training_images, 48u);
  EXPECT_EQ(fs::path(m.provenance().data_path), fs::absolute(data()));
  EXPECT_FALSE(has_temporary_file(dir_->path()));
}

TEST_F(TrainedCli, PredictTablePrintsOneLinePerImage) {
  std::string output;
  ASSERT_EQ(run_command(stdout_only(centrist_cmd({"predict -q --model", quote(model()), quote(data())})), &output), 0)
      << output;
  const std::vector<std::string> lines = lines_of(output);
  ASSERT_EQ(lines.size(), 1u + kClasses * kPerClass) << output;
  EXPECT_NE(lines[0].find("class"), std::string::npos);
  int correct = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::istringstream in(lines[i]);
    std::string file, cls;
    double score = 0;
    ASSERT_TRUE(in >> file >> cls >> score) << lines[i];
    EXPECT_TRUE(fs::exists(file)) << file;
    EXPECT_EQ(cls.rfind("class", 0), 0u) << lines[i];
    correct += fs::path(file).parent_path().filename().string() == cls ? 1 : 0;
  }
  EXPECT_GE(correct, kClasses * kPerClass * 8 / 10);  // training images
}

TEST_F(TrainedCli, PredictJsonLinesParse) {
  std::string output;
  ASSERT_EQ(run_command(stdout_only(centrist_cmd({"predict -q --format json --top 2 --model", quote(model()),
                                                  quote(data() / "class2")})),
                        &output),
            0)
      << output;
  const std::vector<std::string> lines = lines_of(output);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kPerClass)) << output;
  for (const std::string& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    ASSERT_TRUE(j.contains("class") && j.contains("top") && j.contains("file") && j.contains("score")) << line;
    ASSERT_EQ(j["top"].size(), 2u) << line;
    EXPECT_EQ(j["top"][0]["class"], j["class"]);
    EXPECT_EQ(j["top"][0]["score"], j["score"]);
    EXPECT_GE(j["top"][0]["score"].get<double>(), j["top"][1]["score"].get<double>());
    EXPECT_NE(j["top"][0]["class"], j["top"][1]["class"]);
    EXPECT_TRUE(fs::exists(j["file"].get<std::string>()));
  }
}

TEST_F(TrainedCli, PredictCsvTopThree) {
  std::string output;
  ASSERT_EQ(run_command(stdout_only(centrist_cmd({"predict -q --format csv --top 3 --model", quote(model()),
                                                  quote(data() / "class0"), quote(data() / "class1" / "img_0003.png")})),
                        &output),
            0)
      << output;
  const std::vector<std::string> lines = lines_of(output);
  const std::size_t images = kPerClass + 1;
  ASSERT_EQ(lines.size(), 1 + 3 * images) << output;
  EXPECT_EQ(lines[0], "file,rank,class,score");
  for (std::size_t i = 0; i < images; ++i) {
    std::set<std::string> classes;
    std::string first_file;
    for (int r = 0; r < 3; ++r) {
      const std::string& line = lines[1 + 3 * i + static_cast<std::size_t>(r)];
      std::vector<std::string> cells;
      std::stringstream in(line);
      for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
      ASSERT_EQ(cells.size(), 4u) << line;
      if (r == 0) first_file = cells[0];
      EXPECT_EQ(cells[0], first_file) << line;
      EXPECT_EQ(cells[1], std::to_string(r + 1)) << line;
      classes.insert(cells[2]);
    }
    EXPECT_EQ(classes.size(), 3u);
  }
  EXPECT_NE(lines.back().find("img_0003.png"), std::string::npos);
}

TEST_F(TrainedCli, PredictWithAnUnreadableImagePredictsTheRestAndExits3) {
  const fs::path folder = *dir_ / "mixed";
  fs::create_directories(folder);
  for (int i = 0; i < 3; ++i) {
    const std::string name = "img_000" + std::to_string(i) + ".png";
    fs::copy_file(data() / "class3" / name, folder / name, fs::copy_options::overwrite_existing);
  }
  { std::ofstream(folder / "broken.jpg"); }  // zero bytes
  std::string output;
  EXPECT_EQ(run_command(centrist_cmd({"predict -q --format json --model", quote(model()), quote(folder)}), &output), 3)
      << output;
  EXPECT_NE(output.find("broken.jpg"), std::string::npos) << output;
  std::size_t predicted = 0;
  for (const std::string& line : lines_of(output)) {
    if (line.front() != '{') continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j["file"].get<std::string>().find("broken"), std::string::npos);
    ++predicted;
  }
  EXPECT_EQ(predicted, 3u) << output;
}

TEST_F(TrainedCli, ModelInfoDescribesTheModel) {
  std::string table;
  ASSERT_EQ(run_command(centrist_cmd({"model info", quote(model())}), &table), 0) << table;
  for (const char* text : {"encoder", "bow", "class0", "class3", "provenance", "training_images", "hik-svm", "words"})
    EXPECT_NE(table.find(text), std::string::npos) << text << "\n" << table;

  std::string output;
  ASSERT_EQ(run_command(stdout_only(centrist_cmd({"model info --format json", quote(model())})), &output), 0) << output;
  const nlohmann::json j = nlohmann::json::parse(output);
  EXPECT_EQ(j["kind"], "model");
  EXPECT_EQ(j["archive"], "binary");
  EXPECT_EQ(j["bytes"].get<std::uintmax_t>(), fs::file_size(model()));
  const auto& m = j["model"];
  EXPECT_EQ(m["encoder"], "bow");
  EXPECT_EQ(m["classifier"], "hik-svm");
  EXPECT_EQ(m["codebook"]["words"], 16);
  EXPECT_EQ(m["classes"], (std::vector<std::string>{"class0", "class1", "class2", "class3"}));
  EXPECT_EQ(m["feature_dimension"].get<std::size_t>(), Model::load(model()).feature_dimension());
  EXPECT_EQ(m["provenance"]["training_images"], 48);
  EXPECT_EQ(m["provenance"]["seed"], 2);
  EXPECT_EQ(fs::path(m["provenance"]["data"].get<std::string>()), fs::absolute(data()));
  EXPECT_FALSE(m["provenance"]["created"].get<std::string>().empty());
  EXPECT_GT(m["provenance"]["training_mean_per_class_accuracy"].get<double>(), 0.5);
  // How it will treat images: the working resolution (the training images' median), mirroring, probability output.
  const int side = Model::load(model()).resolution().side;
  EXPECT_GT(side, 0);
  EXPECT_EQ(m["working_resolution"], std::to_string(side) + " px (sqrt of width x height)");
  EXPECT_EQ(m["codebook"]["working_resolution"], m["working_resolution"]);
  EXPECT_EQ(m["provenance"]["image_size"], "auto");
  EXPECT_TRUE(m["provenance"]["mirror_training"].is_boolean());
  EXPECT_EQ(m["probability_output"], false);
  for (const char* text : {"working_resolution", "mirror_training", "probability_output"})
    EXPECT_NE(table.find(text), std::string::npos) << text << "\n" << table;
}

TEST_F(TrainedCli, TruncatedModelIsRejected) {
  const std::string bytes = core::read_whole_file(model());
  const fs::path cut = *dir_ / "cut.cnt";
  {
    std::ofstream out(cut, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  std::string output;
  EXPECT_EQ(run_command(centrist_cmd({"predict --model", quote(cut), quote(data() / "class0")}), &output), 1) << output;
  EXPECT_NE(output.find("truncated"), std::string::npos) << output;
  EXPECT_NE(output.find("cut.cnt"), std::string::npos) << output;
  EXPECT_EQ(run_command(centrist_cmd({"model info", quote(cut)}), &output), 1) << output;
  EXPECT_NE(output.find("truncated"), std::string::npos) << output;
}

TEST_F(TrainedCli, TrainIntoAMissingFolderFailsAndWritesNothing) {
  const std::size_t before = count_files(dir_->path());
  const fs::path target = *dir_ / "no-such-dir" / "m.cnt";
  std::string output;
  EXPECT_EQ(run_command(centrist_cmd({"train -q --words 16 --data", quote(data()), "--out", quote(target)}), &output), 1)
      << output;
  EXPECT_NE(output.find("no-such-dir"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(target.parent_path()));
  EXPECT_EQ(count_files(dir_->path()), before);
}

TEST_F(TrainedCli, TrainPerClassAsLargeAsAClassIsAClearError) {
  std::string output;
  EXPECT_EQ(run_command(centrist_cmd({"train -q --words 16 --data", quote(data()), "--out", quote(*dir_ / "tpc.cnt"),
                                      "--train-per-class", std::to_string(kPerClass)}),
                        &output),
            1)
      << output;
  EXPECT_NE(output.find("train-per-class"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(*dir_ / "tpc.cnt"));
}

TEST_F(TrainedCli, TrainPerClassReportsHeldOutAccuracy) {
  std::string output;
  ASSERT_EQ(run_command(centrist_cmd({"train -q --words 16 --data", quote(data()), "--out", quote(*dir_ / "half.cnt"),
                                      "--train-per-class 6"}),
                        &output),
            0)
      << output;
  EXPECT_NE(output.find("held-out images (24)"), std::string::npos) << output;
  const Model m = Model::load(*dir_ / "half.cnt");
  EXPECT_EQ(m.provenance().training_images, 24u);
  EXPECT_EQ(m.provenance().train_per_class, 6u);
}

TEST(TrainCli, MissingDataFolderIsNamed) {
  testing::ScratchDir dir("cli-train-missing");
  std::string output;
  EXPECT_EQ(run_command(centrist_cmd({"train --data", quote(dir / "nowhere-data"), "--out", quote(dir / "m.cnt")}),
                        &output),
            1)
      << output;
  EXPECT_NE(output.find("nowhere-data"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "m.cnt"));
}

TEST(TrainCli, OneClassIsAClearError) {
  testing::ScratchDir dir("cli-train-oneclass");
  testing::write_synthetic_dataset(dir / "data", 1, 4);
  std::string output;
  EXPECT_EQ(run_command(centrist_cmd({"train --words 16 --data", quote(dir / "data"), "--out", quote(dir / "m.cnt")}),
                        &output),
            1)
      << output;
  EXPECT_NE(output.find("at least two"), std::string::npos) << output;
  EXPECT_NE(output.find("class0"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "m.cnt"));
}

TEST(TrainCli, PactTrainsAndPredicts) {
  testing::ScratchDir dir("cli-train-pact");
  testing::write_synthetic_dataset(dir / "data", 3, 10);
  std::string output;
  ASSERT_EQ(run_command(centrist_cmd({"train -q --encoder pact --data", quote(dir / "data"), "--out",
                                      quote(dir / "pact.cnt"), "--train-per-class 6"}),
                        &output),
            0)
      << output;
  EXPECT_NE(output.find("trained pact model"), std::string::npos) << output;
  const Model m = Model::load(dir / "pact.cnt");
  EXPECT_EQ(m.encoder(), pipeline::EncoderKind::pact);
  EXPECT_EQ(m.classifier().kind(), classifiers::ClassifierKind::kernel_svm);
  ASSERT_EQ(run_command(stdout_only(centrist_cmd({"predict -q --format json --model", quote(dir / "pact.cnt"),
                                                  quote(dir / "data")})),
                        &output),
            0)
      << output;
  const std::vector<std::string> lines = lines_of(output);
  ASSERT_EQ(lines.size(), 30u) << output;
  int correct = 0;
  for (const std::string& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    correct += fs::path(j["file"].get<std::string>()).parent_path().filename().string() == j["class"] ? 1 : 0;
  }
  EXPECT_GE(correct, 24) << output;
  ASSERT_EQ(run_command(stdout_only(centrist_cmd({"model info --format json", quote(dir / "pact.cnt")})), &output), 0);
  const nlohmann::json info = nlohmann::json::parse(output);
  EXPECT_EQ(info["model"]["encoder"], "pact");
  EXPECT_EQ(info["model"]["pact"]["levels"], 2);
  EXPECT_EQ(info["model"]["classifier"], "kernel-svm");
  EXPECT_EQ(info["model"]["probability_output"], true);  // PACT's default RBF SVM: LIBSVM -b 1
}

TEST(TrainCli, AugmentScalesTrainOnShrunkCopiesAndAreRecorded) {
  testing::ScratchDir dir("cli-train-augment");
  testing::write_synthetic_dataset(dir / "data", 3, 6);
  std::string output;
  ASSERT_EQ(run_command(centrist_cmd({"train -q --words 16 --augment-scales 0.5,0.75 --data", quote(dir / "data"),
                                      "--out", quote(dir / "multi.cnt")}),
                        &output),
            0)
      << output;
  EXPECT_EQ(Model::load(dir / "multi.cnt").provenance().augment_scales, (std::vector<double>{0.5, 0.75}));
  ASSERT_EQ(run_command(stdout_only(centrist_cmd({"model info --format json", quote(dir / "multi.cnt")})), &output), 0);
  EXPECT_EQ(nlohmann::json::parse(output)["model"]["provenance"]["augment_scales"], nlohmann::json::parse("[0.5, 0.75]"));
  // Factors outside [0.1, 1), and copies under the paper's protocol, are usage errors.
  for (const std::string bad : {"1", "1.5", "0", "0.05", "-0.5", "half"}) {
    EXPECT_EQ(run_command(centrist_cmd({"train -q --words 16 --augment-scales", bad, "--data", quote(dir / "data"),
                                        "--out", quote(dir / "bad.cnt")}),
                          &output),
              2)
        << bad << ": " << output;
    EXPECT_NE(output.find("--augment-scales"), std::string::npos) << bad << ": " << output;
  }
  EXPECT_EQ(run_command(centrist_cmd({"train -q --words 16 --protocol paper --augment-scales 0.5 --data",
                                      quote(dir / "data"), "--out", quote(dir / "bad.cnt")}),
                        &output),
            2)
      << output;
  EXPECT_FALSE(fs::exists(dir / "bad.cnt"));
}

TEST(TrainCli, ModelInfoNamesOtherKinds) {
  testing::ScratchDir dir("cli-info-kinds");
  testing::write_synthetic_dataset(dir / "data", 2, 3);
  ASSERT_EQ(run_command(centrist_cmd({"codebook -q --words 8 --data", quote(dir / "data"), "--out", quote(dir / "w.cnt")})), 0);
  std::string output;
  ASSERT_EQ(run_command(stdout_only(centrist_cmd({"model info --format json", quote(dir / "w.cnt")})), &output), 0)
      << output;
  const nlohmann::json j = nlohmann::json::parse(output);
  EXPECT_EQ(j["kind"], "codebook");
  EXPECT_EQ(j["codebook"]["words"], 8);
  // ... and predict refuses it, naming the kind.
  EXPECT_EQ(run_command(centrist_cmd({"predict --model", quote(dir / "w.cnt"), quote(dir / "data")}), &output), 1);
  EXPECT_NE(output.find("codebook"), std::string::npos) << output;
}

// Runs `centrist train ...` as a child, interrupts it with SIGINT after
// `delay`, returns its exit status (or 128 + signal).
int train_and_interrupt(const std::vector<std::string>& args, std::chrono::milliseconds delay) {
  const std::string exe = testing::centrist_executable().string();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  if (pid < 0) return -1;
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

TEST(TrainCli, InterruptLeavesNoPartialModel) {
  testing::ScratchDir dir("cli-train-interrupt");
  testing::write_synthetic_dataset(dir / "data", 5, 30, 192, 224);
  const fs::path out_dir = dir / "out";
  fs::create_directories(out_dir);
  int interrupted = 0;
  for (int delay_ms : {150, 600, 1500}) {
    const fs::path model = out_dir / ("m" + std::to_string(delay_ms) + ".cnt");
    const int code = train_and_interrupt({"train", "-q", "--words", "100", "--data", (dir / "data").string(), "--out",
                                          model.string()},
                                         std::chrono::milliseconds(delay_ms));
    if (code == 130) {
      ++interrupted;
      EXPECT_FALSE(fs::exists(model)) << delay_ms << " ms";
    } else {
      // It finished before the signal arrived: a whole model.
      EXPECT_EQ(code, 0) << delay_ms << " ms";
      EXPECT_NO_THROW((void)Model::load(model)) << delay_ms << " ms";
    }
    EXPECT_FALSE(has_temporary_file(out_dir)) << delay_ms << " ms";
  }
  // On this dataset training takes seconds: at least the first one is cut short.
  EXPECT_GE(interrupted, 1);
}

}  // namespace
}  // namespace centrist
