// The ldy command line as a user meets it: every subcommand answers --help,
// and the training commands, which run in ldy-train, answer through ldy.
#include <string>

#include <gtest/gtest.h>

#include "tests/test_process.h"

namespace ldy {
namespace {

using Result = testing::ProcessResult;

Result run(const std::string& arguments) { return testing::run_command(std::string(LDY_BINARY) + " " + arguments); }

TEST(Cli, EverySubcommandAnswersHelp) {
  const Result top = run("--help");
  ASSERT_EQ(top.status, 0) << top.output;
  for (const char* command : {"render", "generate", "merge", "validate", "convert", "train", "anchors", "export",
                              "track", "eval", "stress"}) {
    EXPECT_NE(top.output.find(command), std::string::npos) << "ldy --help does not list " << command;
    const Result help = run(std::string(command) + " --help");
    EXPECT_EQ(help.status, 0) << command << ": " << help.output;
    EXPECT_NE(help.output.find(std::string("ldy ") + command), std::string::npos) << help.output;
    EXPECT_NE(help.output.find("--"), std::string::npos) << command << " lists no options";
  }
}

TEST(Cli, TrainingCommandsCheckTheirOptionsThroughLdy) {
  // Handled by ldy-train: a missing required option is its error, reported through ldy.
  const Result train = run("train --out /nonexistent-ldy-run");
  EXPECT_NE(train.status, 0);
  EXPECT_NE(train.output.find("--data"), std::string::npos) << train.output;
  const Result unknown = run("export --run . --out /nonexistent-ldy-dir/model.onnx --no-such-option");
  EXPECT_NE(unknown.status, 0);
  EXPECT_NE(unknown.output.find("no-such-option"), std::string::npos) << unknown.output;
}

// Numbers that used to wrap or print CLI11's whole type range are refused by
// name, before anything runs.
TEST(Cli, RefusesSeedsThatWouldWrapThreadCountsAndZeroFrames) {
  for (const char* seed : {"-1", "18446744073709551616", "1180591620717411303424", "1e3"}) {
    const Result r = run(std::string("render --out /nonexistent-ldy-out --seed ") + seed);
    EXPECT_NE(r.status, 0) << seed;
    EXPECT_NE(r.output.find(std::string("'") + seed + "' is not a whole number from 0 to 18446744073709551615"),
              std::string::npos)
        << r.output;
  }
  const Result threads = run("generate --scene " LDY_SOURCE_DIR "/scenes/default.yaml --out /nonexistent-ldy-out --threads 100000");
  EXPECT_NE(threads.status, 0);
  EXPECT_NE(threads.output.find("'100000' is not a whole number from 0 to 256"), std::string::npos) << threads.output;
  const Result track = run("track --input /nonexistent --threads 100000");
  EXPECT_NE(track.status, 0);
  EXPECT_NE(track.output.find("'100000' is not a whole number from 1 to 256"), std::string::npos) << track.output;
  const Result frames = run("render --out /nonexistent-ldy-out --frames 0");
  EXPECT_NE(frames.status, 0);
  EXPECT_NE(frames.output.find("'0' is not a whole number from 1 to 10000000"), std::string::npos) << frames.output;
  EXPECT_LT(frames.output.size(), 400u) << frames.output;  // no 300-digit range
}

TEST(Cli, UnknownSubcommandFails) {
  const Result r = run("fly");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("fly"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace ldy
