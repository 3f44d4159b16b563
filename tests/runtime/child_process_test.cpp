#include "runtime/child_process.h"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

ChildExit WaitFor(ChildProcess* child) {
  for (int k = 0; k < 1000; ++k) {  // up to 10 s on a loaded machine
    if (auto exit = child->Poll()) return *exit;
    usleep(10000);
  }
  return {false, "still running"};
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ChildProcessTest, ReportsTheExitCodeAndLogsTheOutput) {
  test::TempDir dir;
  const std::string log = (dir.path() / "child.log").string();
  {
    ChildProcess child("echo hello; echo oops >&2; exit 3", log);
    const ChildExit exit = WaitFor(&child);
    EXPECT_FALSE(exit.clean);
    EXPECT_EQ(exit.what, "exit code 3");
  }
  EXPECT_EQ(ReadAll(log), "hello\noops\n");
  ChildProcess ok("true", log);
  EXPECT_TRUE(WaitFor(&ok).clean);
}

TEST(ChildProcessTest, SignalsReachTheWholeGroup) {
  test::TempDir dir;
  // A shell that waits on a helper: SIGINT to the group ends both.
  ChildProcess child("sleep 30 & wait", (dir.path() / "child.log").string());
  usleep(100000);
  EXPECT_FALSE(child.Poll().has_value());
  child.SignalGroup(SIGINT);
  const ChildExit exit = WaitFor(&child);
  EXPECT_FALSE(exit.clean);
  EXPECT_NE(exit.what, "still running");
}

TEST(ChildProcessTest, ALoneProgramIsTheChildItselfSoItsExitIsTheOneJudged) {
  test::TempDir dir;
  ChildProcess lone("sleep 30", (dir.path() / "child.log").string());
  ChildProcess compound("sleep 30; true", (dir.path() / "child.log").string());
  usleep(200000);
  EXPECT_EQ(ReadAll("/proc/" + std::to_string(lone.pid()) + "/comm"), "sleep\n");
  EXPECT_EQ(ReadAll("/proc/" + std::to_string(compound.pid()) + "/comm"), "sh\n");
}

TEST(ChildProcessTest, AnUnopenableLogIsAClearError) {
  EXPECT_TRUE(test::Contains(
      test::ErrorOf<std::runtime_error>([] { ChildProcess child("true", "/nonexistent/dir/log"); }),
      "cannot open the log '/nonexistent/dir/log'"));
}

}  // namespace
}  // namespace pbvs
