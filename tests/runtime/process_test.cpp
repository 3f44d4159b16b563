#include "runtime/process.h"

#include "runtime/lcm_url.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pbvs {
namespace {

// Runs a tool with the given arguments; returns its exit and what it wrote to stderr.
struct ToolRun {
  int exit = -1;
  std::string err;
  bool body_ran = false;
};

ToolRun RunWith(const std::vector<const char*>& args,
                const std::function<int(const CommandLine&)>& body = nullptr) {
  const ToolSpec spec{"pbvs_tool", "usage: pbvs_tool LOG\n", {"max"}, {"quiet"}, 1, 1, "one log file"};
  std::vector<const char*> argv{"pbvs_tool"};
  argv.insert(argv.end(), args.begin(), args.end());
  ToolRun run;
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  run.exit = RunTool(spec, static_cast<int>(argv.size()), argv.data(), [&](const CommandLine& cli) {
    run.body_ran = true;
    return body ? body(cli) : 0;
  });
  testing::internal::GetCapturedStdout();
  run.err = testing::internal::GetCapturedStderr();
  return run;
}

TEST(RunToolTest, RunsTheBodyWithTheParsedLine) {
  const ToolRun run = RunWith({"run.lcmlog", "--max", "2"}, [](const CommandLine& cli) {
    EXPECT_EQ(cli.positional(), std::vector<std::string>{"run.lcmlog"});
    EXPECT_EQ(cli.GetDouble("max", 0.0), 2.0);
    return 7;
  });
  EXPECT_TRUE(run.body_ran);
  EXPECT_EQ(run.exit, 7);
  EXPECT_EQ(run.err, "");
}

TEST(RunToolTest, HelpPrintsTheUsageAndSkipsTheBody) {
  const ToolRun run = RunWith({"--help"});
  EXPECT_FALSE(run.body_ran);
  EXPECT_EQ(run.exit, 0);
}

TEST(RunToolTest, AWrongCountIsACommandLineErrorNamingWhatWasExpected) {
  for (const std::vector<const char*>& args :
       {std::vector<const char*>{}, std::vector<const char*>{"a.lcmlog", "b.lcmlog"}}) {
    const ToolRun run = RunWith(args);
    EXPECT_FALSE(run.body_ran);
    EXPECT_EQ(run.exit, 2);
    const std::string expected = "pbvs_tool: expected one log file, received " +
                                 std::to_string(args.size()) + " arguments\n\nusage: pbvs_tool LOG\n";
    EXPECT_EQ(run.err, expected);
  }
}

TEST(RunToolTest, AnUnknownFlagExitsTwoWithTheUsage) {
  const ToolRun run = RunWith({"run.lcmlog", "--maxx", "2"});
  EXPECT_FALSE(run.body_ran);
  EXPECT_EQ(run.exit, 2);
  EXPECT_NE(run.err.find("usage: pbvs_tool LOG"), std::string::npos) << run.err;
}

TEST(RunToolTest, TheBodysErrorsBecomeExitsOneAndTwo) {
  const ToolRun failed = RunWith({"run.lcmlog"}, [](const CommandLine&) -> int {
    throw std::runtime_error("cannot open run.lcmlog");
  });
  EXPECT_EQ(failed.exit, 1);
  EXPECT_EQ(failed.err, "pbvs_tool: cannot open run.lcmlog\n");
  const ToolRun refused = RunWith({"run.lcmlog", "--max", "x"}, [](const CommandLine& cli) {
    return static_cast<int>(cli.GetDouble("max", 0.0));
  });
  EXPECT_EQ(refused.exit, 2);
  EXPECT_NE(refused.err.find("--max: expected a number, received 'x'"), std::string::npos)
      << refused.err;
}

// With neither --lcm-url nor LCM_DEFAULT_URL a process gets the project's URL (the image
// receive buffer), not LCM's bare default.
TEST(ResolveLcmUrlTest, FlagThenEnvironmentThenTheProjectsUrl) {
  const char* saved = std::getenv("LCM_DEFAULT_URL");
  const std::string saved_value = saved != nullptr ? saved : "";
  unsetenv("LCM_DEFAULT_URL");
  const std::vector<std::string> flags{"lcm-url"};
  const char* bare[] = {"p"};
  EXPECT_EQ(ResolveLcmUrl(CommandLine(1, bare, flags, {})), kProjectLcmUrl);
  setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7667?ttl=1", 1);
  EXPECT_EQ(ResolveLcmUrl(CommandLine(1, bare, flags, {})), "udpm://239.255.76.67:7667?ttl=1");
  const char* with_flag[] = {"p", "--lcm-url", "memq://"};
  EXPECT_EQ(ResolveLcmUrl(CommandLine(3, with_flag, flags, {})), "memq://");
  if (saved != nullptr) {
    setenv("LCM_DEFAULT_URL", saved_value.c_str(), 1);
  } else {
    unsetenv("LCM_DEFAULT_URL");
  }
}

}  // namespace
}  // namespace pbvs
