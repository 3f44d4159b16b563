#include "config/command_line.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

const std::vector<std::string> kValueFlags = {"trials", "seed", "json"};
const std::vector<std::string> kSwitchFlags = {"quiet", "help"};

// Parses `args` as if they followed the program name.
CommandLine Parse(std::vector<const char*> args) {
  args.insert(args.begin(), "pbvs_experiment");
  return CommandLine(static_cast<int>(args.size()), args.data(), kValueFlags, kSwitchFlags);
}

std::string ErrorOf(const std::vector<const char*>& args) {
  return test::ErrorOf<CommandLineError>([&] { Parse(args); });
}

TEST(CommandLineTest, ValuesSwitchesAndPositionals) {
  const CommandLine cli =
      Parse({"paper_dekf", "--trials", "5", "--json=out.json", "--quiet", "extra"});
  EXPECT_EQ(cli.positional(), (std::vector<std::string>{"paper_dekf", "extra"}));
  EXPECT_TRUE(cli.Has("trials"));
  EXPECT_EQ(cli.Get("trials", ""), "5");
  EXPECT_EQ(cli.GetInt("trials", 100, 1), 5);
  EXPECT_EQ(cli.Get("json", ""), "out.json");
  EXPECT_TRUE(cli.Has("quiet"));
  EXPECT_FALSE(cli.Has("help"));
  EXPECT_FALSE(cli.Has("seed"));
  EXPECT_EQ(cli.Get("seed", "1"), "1");
  EXPECT_EQ(cli.GetInt("seed", 7, 0), 7);
}

TEST(CommandLineTest, EqualsFormKeepsTheRestOfTheValue) {
  const CommandLine cli = Parse({"--json=a=b.json", "--seed="});
  EXPECT_EQ(cli.Get("json", ""), "a=b.json");
  EXPECT_TRUE(cli.Has("seed"));
  EXPECT_EQ(cli.Get("seed", "x"), "");
}

TEST(CommandLineTest, ValueMayStartWithADash) {
  // A separate value is taken as it is, so negative numbers reach GetInt's check.
  const CommandLine cli = Parse({"--seed", "-3"});
  EXPECT_EQ(cli.Get("seed", ""), "-3");
}

TEST(CommandLineTest, LaterValueWins) {
  EXPECT_EQ(Parse({"--trials", "3", "--trials=4"}).GetInt("trials", 1, 1), 4);
}

TEST(CommandLineTest, NoArguments) {
  const CommandLine cli = Parse({});
  EXPECT_TRUE(cli.positional().empty());
  EXPECT_FALSE(cli.Has("quiet"));
}

TEST(CommandLineTest, SingleDashArgumentsArePositional) {
  EXPECT_EQ(Parse({"-", "-x"}).positional(), (std::vector<std::string>{"-", "-x"}));
}

TEST(CommandLineTest, UnknownOption) {
  EXPECT_EQ(ErrorOf({"--trails", "3"}),
            "unknown option '--trails': expected one of --trials --seed --json --quiet --help");
  EXPECT_TRUE(Contains(ErrorOf({"--verbose=1"}), "unknown option '--verbose=1': expected"));
}

TEST(CommandLineTest, MissingValue) {
  EXPECT_EQ(ErrorOf({"scenario", "--json"}), "--json: expected a value, received nothing");
}

TEST(CommandLineTest, AnOptionIsNotAValue) {
  EXPECT_EQ(ErrorOf({"--json", "--quiet"}),
            "--json: expected a value, received the option '--quiet' (write --json=--quiet if "
            "meant)");
  EXPECT_EQ(Parse({"--json=--quiet"}).Get("json", ""), "--quiet");
  EXPECT_FALSE(Parse({"--json=--quiet"}).Has("quiet"));
}

TEST(CommandLineTest, SwitchWithAValue) {
  EXPECT_EQ(ErrorOf({"--quiet=yes"}), "--quiet: expected no value, received 'yes'");
}

TEST(CommandLineTest, GetIntRejectsBadValues) {
  for (const char* bad : {"abc", "5x", "2.5", "", "99999999999", "0", "-1"}) {
    const CommandLine cli = Parse({"--trials", bad});
    const std::string message =
        test::ErrorOf<CommandLineError>([&] { cli.GetInt("trials", 1, 1); });
    EXPECT_EQ(message, std::string("--trials: expected an integer >= 1, received '") + bad + "'")
        << "value '" << bad << "'";
  }
  EXPECT_EQ(Parse({"--seed", "0"}).GetInt("seed", 1, 0), 0);
  EXPECT_EQ(Parse({"--seed", "+12"}).GetInt("seed", 1, 0), 12);
}

}  // namespace
}  // namespace pbvs

namespace pbvs {
namespace {

TEST(CommandLineTest, GetDoubleParsesFiniteNumbersAndNamesTheFlag) {
  const char* argv[] = {"prog", "--rate", "2.5", "--bad", "abc", "--inf", "inf"};
  const CommandLine cli(7, argv, {"rate", "bad", "inf", "unset"}, {});
  EXPECT_DOUBLE_EQ(cli.GetDouble("rate", 1.0), 2.5);
  EXPECT_DOUBLE_EQ(cli.GetDouble("unset", 1.5), 1.5);
  for (const char* flag : {"bad", "inf"}) {
    try {
      cli.GetDouble(flag, 0.0);
      ADD_FAILURE() << flag;
    } catch (const CommandLineError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--") + flag + ": expected a number"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(CommandLineTest, NumbersAndListsParseOrSayWhatCame) {
  EXPECT_EQ(ParseNumber("rate", "2.5e1"), 25.0);
  EXPECT_EQ(ParseNumberList("joints", "0.1,-0.3,2"), (std::vector<double>{0.1, -0.3, 2.0}));
  for (const char* bad : {"", "1x", "nan", "inf", "--3"}) {
    try {
      ParseNumber("rate", bad);
      ADD_FAILURE() << bad;
    } catch (const CommandLineError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("--rate: expected a number, received '") + bad + "'");
    }
  }
  EXPECT_THROW(ParseNumberList("joints", "0.1,,2"), CommandLineError);
  EXPECT_THROW(ParseNumberList("joints", ""), CommandLineError);
}

}  // namespace
}  // namespace pbvs

namespace pbvs {
namespace {

TEST(CommandLineTest, BoundedGetDoubleRefusesValuesBelowTheMinimum) {
  const char* argv[] = {"prog", "--delay", "-0.5", "--from", "0"};
  const CommandLine cli(5, argv, {"delay", "from", "unset"}, {});
  EXPECT_EQ(cli.GetDouble("from", 3.0, 0.0), 0.0);
  EXPECT_EQ(cli.GetDouble("unset", 3.0, 0.0), 3.0);
  try {
    cli.GetDouble("delay", 1.0, 0.0);
    ADD_FAILURE() << "a negative delay was accepted";
  } catch (const CommandLineError& e) {
    EXPECT_STREQ(e.what(), "--delay: expected a number >= 0, received '-0.5'");
  }
}

}  // namespace
}  // namespace pbvs

namespace pbvs {
namespace {

TEST(CommandLineTest, FlagsThatNeedAnotherSaySo) {
  const char* with[] = {"prog", "--replay", "run.lcmlog", "--out", "o.lcmlog"};
  const CommandLine ok(5, with, {"replay", "out"}, {"quiet"});
  EXPECT_NO_THROW(ok.RequireWith({"out", "quiet"}, "replay", "--replay LOG"));
  EXPECT_NO_THROW(ok.RequireNoPositional());
  const char* without[] = {"prog", "--quiet", "extra"};
  const CommandLine bad(3, without, {"replay", "out"}, {"quiet"});
  try {
    bad.RequireWith({"out", "quiet"}, "replay", "--replay LOG");
    ADD_FAILURE() << "--quiet without --replay was accepted";
  } catch (const CommandLineError& e) {
    EXPECT_STREQ(e.what(), "--quiet needs --replay LOG");
  }
  try {
    bad.RequireNoPositional();
    ADD_FAILURE() << "a positional argument was accepted";
  } catch (const CommandLineError& e) {
    EXPECT_STREQ(e.what(), "unexpected argument 'extra'");
  }
}

}  // namespace
}  // namespace pbvs
