// The instruction-set level through the CLI: `centrist --version` and
// `centrist bench` (bench.json) report it, CENTRIST_ISA forces it, and a
// value the machine cannot honour is run clamped with a warning.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/isa.hpp"
#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::centrist_command;
using testing::quote;
using testing::run_command;

TEST(IsaCli, VersionNamesTheLevelAndTheCpu) {
  std::string output;
  ASSERT_EQ(run_command(centrist_command("", {"--version"}), &output), 0) << output;
  EXPECT_NE(output.find("instruction set: " + std::string(core::to_string(core::cpu_isa_level()))), std::string::npos)
      << output;
  EXPECT_NE(output.find(core::cpu_model_name()), std::string::npos) << output;
}

TEST(IsaCli, EnvironmentForcesTheLowestLevel) {
  const std::string lowest(core::to_string(core::lowest_isa_level()));
  std::string output;
  ASSERT_EQ(run_command("CENTRIST_ISA=" + lowest + " " + centrist_command("", {"--version"}), &output), 0) << output;
  EXPECT_NE(output.find("instruction set: " + lowest + " ("), std::string::npos) << output;
  EXPECT_NE(output.find("CENTRIST_ISA=" + lowest), std::string::npos) << output;
  EXPECT_EQ(output.find("warning"), std::string::npos) << output;
}

TEST(IsaCli, UnknownLevelRunsWithAWarning) {
  std::string output;
  ASSERT_EQ(run_command("CENTRIST_ISA=avx9000 " + centrist_command("", {"--version"}), &output), 0) << output;
  EXPECT_NE(output.find("centrist: warning: CENTRIST_ISA=avx9000 is not a level"), std::string::npos) << output;
  EXPECT_NE(output.find("instruction set: " + std::string(core::to_string(core::cpu_isa_level()))), std::string::npos)
      << output;
}

TEST(IsaCli, BenchRecordsTheLevel) {
  testing::ScratchDir dir("cli-isa-bench");
  testing::write_synthetic_dataset(dir / "data", 2, 2, 64, 64, 5);
  const std::string lowest(core::to_string(core::lowest_isa_level()));
  std::string output;
  const std::string cmd = "CENTRIST_ISA=" + lowest + " " +
                          centrist_command("bench", {"--data", quote(dir / "data"), "--stages decode --threads 1",
                                                     "--repeat 1 --warmup 0 -q --out", quote(dir / "out")});
  ASSERT_EQ(run_command(cmd, &output), 0) << output;
  EXPECT_NE(output.find("instruction set: " + lowest), std::string::npos) << output;
  std::ifstream in(dir / "out" / "bench.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["machine"]["isa_level"], lowest);
  EXPECT_EQ(j["machine"]["isa_requested"], lowest);
  EXPECT_EQ(j["machine"]["isa_cpu_level"], std::string(core::to_string(core::cpu_isa_level())));
  EXPECT_EQ(j["machine"]["cpu_model"], core::cpu_model_name());
}

}  // namespace
}  // namespace centrist
