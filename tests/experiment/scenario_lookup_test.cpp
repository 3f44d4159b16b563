#include "experiment/scenario_lookup.h"

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

TEST(ScenarioLookupTest, NameIsFoundInTheSourceTree) {
  const std::string found = FindScenarioFile("paper_table1");
  EXPECT_TRUE(Contains(found, "config/scenarios/paper_table1.yaml"));
  EXPECT_TRUE(std::filesystem::equivalent(
      found, test::SourceConfigDir() + "/scenarios/paper_table1.yaml"));
}

TEST(ScenarioLookupTest, PathIsKept) {
  const test::TempDir dir;
  const std::string file = dir.Write("mine.yaml", "name: mine\n");
  EXPECT_EQ(FindScenarioFile(file), file);
}

TEST(ScenarioLookupTest, UnknownNameListsWhereItLooked) {
  const std::string message =
      test::ErrorOf<std::runtime_error>([] { FindScenarioFile("no_such_scenario"); });
  EXPECT_TRUE(Contains(message, "scenario 'no_such_scenario': expected "));
  EXPECT_TRUE(Contains(message, "config/scenarios/no_such_scenario.yaml"));
  EXPECT_TRUE(Contains(message, std::string(PBVS_SOURCE_DIR) + "/config/scenarios/"));
}

}  // namespace
}  // namespace pbvs
