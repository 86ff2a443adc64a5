// The ldy command line as a user meets it: every subcommand answers --help,
// and the training commands, which run in ldy-train, answer through ldy.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace {

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& arguments) {
  Result result;
  FILE* pipe = ::popen((std::string(LDY_BINARY) + " " + arguments + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int raw = ::pclose(pipe);
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return result;
}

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

TEST(Cli, UnknownSubcommandFails) {
  const Result r = run("fly");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("fly"), std::string::npos) << r.output;
}

}  // namespace
