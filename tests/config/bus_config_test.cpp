#include "config/bus_config.h"

#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;
using test::ReplaceOnce;

constexpr char kSource[] = "bus.yaml";

// The shipped file's values, written out: each error test edits one of them.
constexpr char kBus[] =
    "time_window:\n"
    "  max_future_s: 0.1\n"
    "  max_age_s: 1.0\n"
    "require_authentication: true\n"
    "stream_takeover_s: 1.5\n"
    "limits:\n"
    "  max_joints: 16\n"
    "  max_features: 256\n"
    "  max_string_bytes: 4096\n"
    "health_period_s: 1.0\n";

BusConfig Load(const std::string& text) { return LoadBusConfig(YamlReader::FromString(text, kSource)); }

std::string ErrorOf(const std::string& text) {
  return test::ErrorOf<ConfigError>([&] { Load(text); });
}

// `from` replaced by `to` in kBus must be refused at `key_path`.
void ExpectRefused(const std::string& from, const std::string& to, const std::string& key_path,
                   const std::string& expected, const std::string& received) {
  SCOPED_TRACE(to);
  const std::string message = ErrorOf(ReplaceOnce(kBus, from, to));
  test::ExpectKeyMessage(message, kSource, key_path, expected, received);
}

void ExpectDefaults(const BusConfig& config) {
  const BusGateOptions defaults;
  EXPECT_EQ(config.gate.window.max_future_s, defaults.window.max_future_s);
  EXPECT_EQ(config.gate.window.max_age_s, defaults.window.max_age_s);
  EXPECT_EQ(config.gate.require_authentication, defaults.require_authentication);
  EXPECT_EQ(config.gate.stream_takeover_s, defaults.stream_takeover_s);
  EXPECT_EQ(config.gate.limits.max_joints, defaults.limits.max_joints);
  EXPECT_EQ(config.gate.limits.max_features, defaults.limits.max_features);
  EXPECT_EQ(config.gate.limits.max_string_bytes, defaults.limits.max_string_bytes);
  EXPECT_EQ(config.gate.limits.max_image_bytes, defaults.limits.max_image_bytes);
  EXPECT_EQ(config.health_period_s, 1.0);
}

TEST(BusConfigTest, ShippedConfigLoadsAndHoldsTheDefaults) {
  const std::string path = test::SourceConfigDir() + "/bus.yaml";
  const BusConfig config = LoadBusConfig(path);
  EXPECT_EQ(config.path, path);
  EXPECT_DOUBLE_EQ(config.gate.window.max_future_s, 0.1);
  EXPECT_DOUBLE_EQ(config.gate.window.max_age_s, 1.0);
  EXPECT_TRUE(config.gate.require_authentication);
  EXPECT_DOUBLE_EQ(config.gate.stream_takeover_s, 1.5);
  EXPECT_EQ(config.gate.limits.max_joints, 16);
  EXPECT_EQ(config.gate.limits.max_features, 256);
  EXPECT_EQ(config.gate.limits.max_string_bytes, 4096);
  EXPECT_DOUBLE_EQ(config.health_period_s, 1.0);
  // The file and the built-in defaults agree (a config without `bus:` gets the latter).
  ExpectDefaults(config);
  EXPECT_NO_THROW(BusGate(config.gate, std::nullopt));
}

TEST(BusConfigTest, TheTestsCopyIsTheShippedFile) {
  const BusConfig shipped = LoadBusConfig(test::SourceConfigDir() + "/bus.yaml");
  const BusConfig copy = Load(kBus);
  EXPECT_EQ(BusConfigToYaml(copy), ReplaceOnce(BusConfigToYaml(shipped),
                                               shipped.path, "built-in defaults"));
}

TEST(BusConfigTest, EveryKeyIsOptional) {
  ExpectDefaults(Load("{}"));
  const BusConfig some = Load("stream_takeover_s: 3.0\nlimits: {max_joints: 7}\n");
  EXPECT_EQ(some.gate.stream_takeover_s, 3.0);
  EXPECT_EQ(some.gate.limits.max_joints, 7);
  EXPECT_EQ(some.gate.limits.max_features, 256);
  EXPECT_EQ(some.gate.window.max_age_s, 1.0);
  const BusConfig viewer = Load("require_authentication: false\n");
  EXPECT_FALSE(viewer.gate.require_authentication);
}

TEST(BusConfigTest, ValuesAreRead) {
  std::string text = kBus;
  text = ReplaceOnce(text, "max_future_s: 0.1", "max_future_s: 0.02");
  text = ReplaceOnce(text, "max_age_s: 1.0", "max_age_s: 0.5");
  text = ReplaceOnce(text, "require_authentication: true", "require_authentication: false");
  text = ReplaceOnce(text, "stream_takeover_s: 1.5", "stream_takeover_s: 2.5");
  text = ReplaceOnce(text, "max_joints: 16", "max_joints: 6");
  text = ReplaceOnce(text, "max_features: 256", "max_features: 12");
  text = ReplaceOnce(text, "max_string_bytes: 4096", "max_string_bytes: 200");
  text = ReplaceOnce(text, "health_period_s: 1.0", "health_period_s: 0.25");
  const BusConfig c = Load(text);
  EXPECT_EQ(c.gate.window.max_future_s, 0.02);
  EXPECT_EQ(c.gate.window.max_age_s, 0.5);
  EXPECT_FALSE(c.gate.require_authentication);
  EXPECT_EQ(c.gate.stream_takeover_s, 2.5);
  EXPECT_EQ(c.gate.limits.max_joints, 6);
  EXPECT_EQ(c.gate.limits.max_features, 12);
  EXPECT_EQ(c.gate.limits.max_string_bytes, 200);
  EXPECT_EQ(c.health_period_s, 0.25);
  EXPECT_EQ(c.path, "");  // from a string
}

TEST(BusConfigTest, TimeWindowValuesOutOfRangeAreRefusedAtTheirKey) {
  const std::string future = "time_window.max_future_s";
  for (const char* bad : {"0", "-0.1", "60.5"}) {
    ExpectRefused("max_future_s: 0.1", std::string("max_future_s: ") + bad, future,
                  "a time in (0, 60] s", bad);
  }
  ExpectRefused("max_future_s: 0.1", "max_future_s: soon", future, "a finite number", "soon");
  ExpectRefused("max_future_s: 0.1", "max_future_s: .nan", future, "a finite number", ".nan");
  const std::string age = "time_window.max_age_s";
  for (const char* bad : {"0", "-1", "3601"}) {
    ExpectRefused("max_age_s: 1.0", std::string("max_age_s: ") + bad, age,
                  "a time in (0, 3600] s", bad);
  }
  ExpectRefused("max_age_s: 1.0", "max_age_s: [1]", age, "a finite number", "a list of 1");
}

TEST(BusConfigTest, AuthenticationMustBeABool) {
  ExpectRefused("require_authentication: true", "require_authentication: maybe",
                "require_authentication", "true or false", "maybe");
  ExpectRefused("require_authentication: true", "require_authentication: \"true\"",
                "require_authentication", "true or false", "\"true\"");
}

TEST(BusConfigTest, TakeoverTimeOutOfRangeIsRefusedAtItsKey) {
  for (const char* bad : {"0", "-1.5", "3600.5"}) {
    ExpectRefused("stream_takeover_s: 1.5", std::string("stream_takeover_s: ") + bad,
                  "stream_takeover_s", "a time in (0, 3600] s", bad);
  }
  ExpectRefused("stream_takeover_s: 1.5", "stream_takeover_s: long", "stream_takeover_s",
                "a finite number", "long");
}

TEST(BusConfigTest, LimitsMustBePositiveIntegersAndAreRefusedAtTheirKey) {
  const std::pair<const char*, const char*> keys[] = {{"max_joints", "16"},
                                                      {"max_features", "256"},
                                                      {"max_string_bytes", "4096"}};
  for (const auto& [key, value] : keys) {
    const std::string from = std::string(key) + ": " + value;
    const std::string path = std::string("limits.") + key;
    for (const char* bad : {"0", "-1"}) {
      ExpectRefused(from, std::string(key) + ": " + bad, path, "> 0", std::string(bad));
    }
    ExpectRefused(from, std::string(key) + ": 1.5", path, "an integer", "1.5");
    ExpectRefused(from, std::string(key) + ": many", path, "an integer", "many");
  }
}

TEST(BusConfigTest, HealthPeriodOutOfRangeIsRefusedAtItsKey) {
  for (const char* bad : {"0", "-1", "61"}) {
    ExpectRefused("health_period_s: 1.0", std::string("health_period_s: ") + bad,
                  "health_period_s", "(0, 60] s", bad);
  }
}

TEST(BusConfigTest, UnknownKeysAreRefused) {
  ExpectRefused("stream_takeover_s: 1.5", "stream_takeover: 1.5", "stream_takeover",
                "one of the known keys {time_window, require_authentication, stream_takeover_s, "
                "limits, health_period_s}",
                "the unknown key 'stream_takeover'");
  ExpectRefused("max_age_s: 1.0", "max_age: 1.0", "time_window.max_age",
                "one of the known keys {max_future_s, max_age_s}", "the unknown key 'max_age'");
  // The image limits come from each process's camera config, not from here.
  ExpectRefused("max_joints: 16", "max_image_bytes: 16", "limits.max_image_bytes",
                "one of the known keys {max_joints, max_features, max_string_bytes}",
                "the unknown key 'max_image_bytes'");
}

TEST(BusConfigTest, SectionsMustBeMappings) {
  const std::string message = ErrorOf("time_window: 0.1\n");
  test::ExpectKeyMessage(message, kSource, "time_window", "a mapping", "0.1");
  test::ExpectKeyMessage(ErrorOf("limits: [16]\n"), kSource, "limits", "a mapping", "a list of 1");
}

TEST(BusConfigTest, MissingFileIsRefusedNamingIt) {
  test::TempDir dir;
  const std::string missing = (dir.path() / "missing_bus.yaml").string();
  const std::string message = test::ErrorOf<ConfigError>([&] { LoadBusConfig(missing); });
  EXPECT_TRUE(Contains(message, missing));
}

TEST(BusConfigTest, ProcessConfigNamesTheBusFileOrGetsTheDefaults) {
  test::TempDir dir;
  const BusConfig none = BusConfigOf(YamlReader::FromString("other: 1\n", "process.yaml"));
  EXPECT_EQ(none.path, "");
  ExpectDefaults(none);
  // A relative path resolves against the process config's directory.
  dir.Write("my_bus.yaml", ReplaceOnce(kBus, "max_joints: 16", "max_joints: 5"));
  const std::string process = dir.Write("process.yaml", "bus: my_bus.yaml\n");
  const BusConfig named = BusConfigOf(YamlReader::FromFile(process));
  EXPECT_EQ(named.gate.limits.max_joints, 5);
  EXPECT_EQ(named.path, (dir.path() / "my_bus.yaml").string());
  // An error in the bus file names the bus file.
  const std::string bad = dir.Write("bad_bus.yaml", ReplaceOnce(kBus, "max_joints: 16", "max_joints: 0"));
  const std::string bad_process = dir.Write("bad_process.yaml", "bus: bad_bus.yaml\n");
  const std::string message =
      test::ErrorOf<ConfigError>([&] { BusConfigOf(YamlReader::FromFile(bad_process)); });
  EXPECT_TRUE(Contains(message, bad + ": key 'limits.max_joints'"));
}

TEST(BusConfigTest, EchoShowsEveryValue) {
  const BusConfig config = Load(ReplaceOnce(kBus, "max_features: 256", "max_features: 12"));
  const std::string echo = BusConfigToYaml(config);
  EXPECT_TRUE(Contains(echo, "bus:  # built-in defaults\n"));
  EXPECT_TRUE(Contains(echo, "  time_window: {max_future_s: 0.1, max_age_s: 1}\n"));
  EXPECT_TRUE(Contains(echo, "  require_authentication: true\n"));
  EXPECT_TRUE(Contains(echo, "  stream_takeover_s: 1.5\n"));
  EXPECT_TRUE(Contains(echo, "max_joints: 16, max_features: 12, max_string_bytes: 4096"));
  EXPECT_TRUE(Contains(echo, "  health_period_s: 1\n"));
  const BusConfig shipped = LoadBusConfig(test::SourceConfigDir() + "/bus.yaml");
  EXPECT_TRUE(Contains(BusConfigToYaml(shipped), "bus:  # " + shipped.path + "\n"));
}

TEST(BusConfigTest, NarrowedToTheReceiversArmAndCamera) {
  const BusGateOptions options;
  EXPECT_EQ(ForJoints(options, 6).limits.max_joints, 6);
  EXPECT_EQ(ForJoints(options, 40).limits.max_joints, 16);  // never wider than the config
  EXPECT_EQ(ForJoints(options, 0).limits.max_joints, 1);    // never invalid
  const BusGateOptions camera = ForCamera(options, 640, 480);
  EXPECT_EQ(camera.limits.max_image_width, 640);
  EXPECT_EQ(camera.limits.max_image_height, 480);
  EXPECT_EQ(camera.limits.max_image_bytes, 640 * 480);
  EXPECT_EQ(camera.limits.max_joints, options.limits.max_joints);  // the rest unchanged
  EXPECT_NO_THROW(camera.Validate());
  const BusGateOptions degenerate = ForCamera(options, 0, -3);
  EXPECT_NO_THROW(degenerate.Validate());
}

}  // namespace
}  // namespace pbvs
