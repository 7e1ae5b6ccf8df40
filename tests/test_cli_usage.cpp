// Every command answers --help with its usage (exit 0) and a usage error with exit 64
// (batch: 2, its own contract).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "commands.hpp"

namespace {

using pem::cli::pemrender_command;

// The exit code, and whether stdout named `usage` (the command's own usage line).
bool prints_usage(const std::vector<std::string>& args, const std::string& usage) {
  ::testing::internal::CaptureStdout();
  const int rc = pemrender_command(args);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, 0);
  return out.find("Usage: " + usage) != std::string::npos;
}

TEST(CliUsage, TopLevelHelpPrintsItsUsage) { EXPECT_TRUE(prints_usage({"--help"}, "pemrender [OPTIONS]")); }
TEST(CliUsage, TopLevelWithoutACommandIsAUsageError) { EXPECT_EQ(pemrender_command({}), 64); }
TEST(CliUsage, UnknownCommandIsAUsageError) { EXPECT_EQ(pemrender_command({"paint"}), 64); }
TEST(CliUsage, VersionExitsZero) { EXPECT_EQ(pemrender_command({"--version"}), 0); }

TEST(CliUsage, RenderHelpPrintsItsUsage) { EXPECT_TRUE(prints_usage({"render", "--help"}, "pemrender render")); }
TEST(CliUsage, RenderUnknownFlagIsAUsageError) { EXPECT_EQ(pemrender_command({"render", "--bogus", "-o", "x.png"}), 64); }
TEST(CliUsage, RenderWithoutAnOutputIsAUsageError) { EXPECT_EQ(pemrender_command({"render"}), 64); }
TEST(CliUsage, RenderSizeThatIsNotANumberIsAUsageError) {
  EXPECT_EQ(pemrender_command({"render", "--size", "axb", "-o", "x.png"}), 64);
}
TEST(CliUsage, RenderCameraWithTooFewNumbersIsAUsageError) {
  EXPECT_EQ(pemrender_command({"render", "--camera", "1,2,3", "-o", "x.png"}), 64);
}
// A number the flag parser accepts still meets the request parser, the one validator.
TEST(CliUsage, RenderFractionalLightsAreRefusedByTheRequestParser) {
  EXPECT_EQ(pemrender_command({"render", "--lights", "2.5", "-o", "x.png"}), 64);
}

TEST(CliUsage, BatchHelpPrintsItsUsage) { EXPECT_TRUE(prints_usage({"batch", "--help"}, "pemrender batch")); }
// A batch's usage errors are 2, so a wrapper tells them from failed items (1).
TEST(CliUsage, BatchUnknownFlagIsAUsageErrorOfTwo) { EXPECT_EQ(pemrender_command({"batch", "--bogus", "m.jsonl"}), 2); }
TEST(CliUsage, BatchManifestWithScenesIsAUsageErrorOfTwo) {
  EXPECT_EQ(pemrender_command({"batch", "m.jsonl", "--scenes", "d", "--out-dir", "o"}), 2);
}
TEST(CliUsage, BatchZeroJobsIsAUsageErrorOfTwo) { EXPECT_EQ(pemrender_command({"batch", "--jobs", "0", "m.jsonl"}), 2); }

TEST(CliUsage, ProbeHelpPrintsItsUsage) { EXPECT_TRUE(prints_usage({"probe", "--help"}, "pemrender probe")); }
TEST(CliUsage, ProbeWithoutASubcommandIsAUsageError) { EXPECT_EQ(pemrender_command({"probe"}), 64); }
TEST(CliUsage, ProbeInfoHelpPrintsItsUsage) { EXPECT_TRUE(prints_usage({"probe", "info", "--help"}, "pemrender probe info")); }
TEST(CliUsage, ProbeInfoLightsOutOfRangeIsAUsageError) {
  EXPECT_EQ(pemrender_command({"probe", "info", "default", "--lights", "0"}), 64);
}
TEST(CliUsage, ProbeInfoUnknownSplitIsAUsageError) {
  EXPECT_EQ(pemrender_command({"probe", "info", "default", "--split", "halves"}), 64);
}
TEST(CliUsage, ProbePemHelpPrintsItsUsage) { EXPECT_TRUE(prints_usage({"probe", "pem", "--help"}, "pemrender probe pem")); }
TEST(CliUsage, ProbePemWithoutItsLevelIsAUsageError) {
  EXPECT_EQ(pemrender_command({"probe", "pem", "default", "--lights", "4", "--light", "0", "-o", "x.exr"}), 64);
}
TEST(CliUsage, ProbePemLightPastTheLightsIsAUsageError) {
  EXPECT_EQ(pemrender_command({"probe", "pem", "default", "--lights", "4", "--light", "4", "--level", "0", "-o",
                               "x.exr"}),
            64);
}

TEST(CliUsage, DiffHelpPrintsItsUsage) { EXPECT_TRUE(prints_usage({"diff", "--help"}, "pemrender diff")); }
TEST(CliUsage, DiffWithOneImageIsAUsageError) { EXPECT_EQ(pemrender_command({"diff", "a.exr"}), 64); }

TEST(CliUsage, DevicesHelpPrintsItsUsage) { EXPECT_TRUE(prints_usage({"devices", "--help"}, "pemrender devices")); }
TEST(CliUsage, DevicesUnknownFlagIsAUsageError) { EXPECT_EQ(pemrender_command({"devices", "--bogus"}), 64); }

}  // namespace
