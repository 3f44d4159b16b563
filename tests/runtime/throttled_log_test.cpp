#include "runtime/throttled_log.h"

#include <sstream>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

TEST(ThrottledLogTest, OneLinePerKindAndInterval) {
  std::ostringstream out;
  ThrottledLog log(&out, "p: ", 1000);
  log.Report("a", "first a", 0);
  log.Report("a", "second a", 500);
  log.Report("b", "first b", 600);
  log.Report("a", "third a", 999);
  log.Report("a", "fourth a", 1000);
  log.Note("a note");
  EXPECT_EQ(out.str(),
            "p: first a\n"
            "p: first b\n"
            "p: fourth a (3 such since the last report)\n"
            "p: a note\n");
  EXPECT_EQ(log.total("a"), 4);
  EXPECT_EQ(log.total("b"), 1);
  EXPECT_EQ(log.total("c"), 0);
}

TEST(ThrottledLogTest, CountsWithoutAStream) {
  ThrottledLog log(nullptr, "p: ");
  log.Report("a", "x", 0);
  log.Note("y");
  EXPECT_EQ(log.total("a"), 1);
}

}  // namespace
}  // namespace pbvs
