#include "config/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "geometry/roll_pitch_yaw.h"

namespace pbvs {
namespace {

constexpr char kSource[] = "test.yaml";

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

YamlReader Read(const std::string& text) { return YamlReader::FromString(text, kSource); }

// Runs `body`, expects a ConfigError and returns its message.
template <typename Body>
std::string ErrorOf(Body body) {
  try {
    body();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError, none was thrown";
  return "";
}

// The message names the file, the key path, and what was expected and received.
void ExpectMessage(const std::string& message, const std::string& key_path,
                   std::initializer_list<std::string> parts) {
  EXPECT_TRUE(Contains(message, std::string(kSource) + ": key '" + key_path + "': expected "));
  EXPECT_TRUE(Contains(message, ", received "));
  for (const std::string& part : parts) EXPECT_TRUE(Contains(message, part));
}

// A fresh directory under the test temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::path(::testing::TempDir()) /
            (std::string("pbvs_") + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string file = (path_ / name).string();
    std::ofstream(file) << text;
    return file;
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

TEST(YamlReaderTest, ScalarGetters) {
  const YamlReader reader = Read(
      "rate: 30.5\n"
      "count: -4\n"
      "hex: 0x10\n"
      "whole: 7\n"
      "on: true\n"
      "off: no\n"
      "name: wrist camera\n"
      "quoted: '3'\n");
  EXPECT_EQ(reader.GetDouble("rate"), 30.5);
  EXPECT_EQ(reader.GetDouble("whole"), 7.0);
  EXPECT_EQ(reader.GetInt("count"), -4);
  EXPECT_EQ(reader.GetInt("hex"), 16);
  EXPECT_TRUE(reader.GetBool("on"));
  EXPECT_FALSE(reader.GetBool("off"));
  EXPECT_EQ(reader.GetString("name"), "wrist camera");
  EXPECT_EQ(reader.GetString("quoted"), "3");
  EXPECT_EQ(reader.GetString("count"), "-4");
}

TEST(YamlReaderTest, DefaultsOnlyWhenAbsent) {
  const YamlReader reader = Read("rate: 10\nflag: false\nname: x\ncount: 2\n");
  EXPECT_EQ(reader.GetDouble("rate", 1.0), 10.0);
  EXPECT_EQ(reader.GetDouble("other", 1.5), 1.5);
  EXPECT_EQ(reader.GetInt("count", 9), 2);
  EXPECT_EQ(reader.GetInt("other", 9), 9);
  EXPECT_FALSE(reader.GetBool("flag", true));
  EXPECT_TRUE(reader.GetBool("other", true));
  EXPECT_EQ(reader.GetString("name", "y"), "x");
  EXPECT_EQ(reader.GetString("other", "y"), "y");
}

TEST(YamlReaderTest, PresentKeyMustBeValidEvenWithDefault) {
  const YamlReader reader = Read("rate: fast\ncount: 2.5\nflag: maybe\nempty:\n");
  ExpectMessage(ErrorOf([&] { reader.GetDouble("rate", 1.0); }), "rate",
                {"a finite number", "received fast"});
  ExpectMessage(ErrorOf([&] { reader.GetInt("count", 1); }), "count",
                {"an integer", "received 2.5"});
  ExpectMessage(ErrorOf([&] { reader.GetBool("flag", true); }), "flag",
                {"true or false", "received maybe"});
  ExpectMessage(ErrorOf([&] { reader.GetString("empty", "x"); }), "empty",
                {"a string", "received an empty value (null)"});
}

TEST(YamlReaderTest, EmptyDocumentIsAnEmptyMapping) {
  const YamlReader reader = Read("# only a comment\n");
  EXPECT_TRUE(reader.Keys().empty());
  EXPECT_EQ(reader.GetDouble("rate", 2.0), 2.0);
}

TEST(YamlReaderTest, MissingKey) {
  const YamlReader reader = Read("a: 1\n");
  for (const auto& get : std::initializer_list<std::function<void()>>{
           [&] { reader.GetDouble("rate"); }, [&] { reader.GetInt("rate"); },
           [&] { reader.GetBool("rate"); }, [&] { reader.GetString("rate"); },
           [&] { reader.GetVector("rate"); }, [&] { reader.GetIntList("rate"); },
           [&] { reader.GetPath("rate"); }, [&] { reader.GetPose("rate"); },
           [&] { reader.Child("rate"); }, [&] { reader.Sequence("rate"); }}) {
    ExpectMessage(ErrorOf(get), "rate", {"expected a value, received nothing (key missing)"});
  }
}

TEST(YamlReaderTest, WrongTypeShowsReceivedText) {
  const YamlReader reader = Read(
      "px: eight hundred\n"
      "quoted: \"800\"\n"
      "tagged: !!str 800\n"
      "list: [1, 2]\n"
      "map: {a: 1, b: 2}\n"
      "big: 99999999999\n");
  ExpectMessage(ErrorOf([&] { reader.GetDouble("px"); }), "px",
                {"expected a finite number", "received eight hundred"});
  // Quoted text is a string on purpose, even if it looks like a number.
  ExpectMessage(ErrorOf([&] { reader.GetDouble("quoted"); }), "quoted",
                {"a finite number", "received \"800\""});
  ExpectMessage(ErrorOf([&] { reader.GetInt("tagged"); }), "tagged",
                {"an integer", "received \"800\""});
  ExpectMessage(ErrorOf([&] { reader.GetDouble("list"); }), "list",
                {"a finite number", "received a list of 2"});
  ExpectMessage(ErrorOf([&] { reader.GetString("map"); }), "map",
                {"a string", "received a mapping {a, b}"});
  ExpectMessage(ErrorOf([&] { reader.GetInt("big"); }), "big",
                {"an integer", "received 99999999999"});
  ExpectMessage(ErrorOf([&] { reader.GetBool("px"); }), "px",
                {"true or false", "received eight hundred"});
}

TEST(YamlReaderTest, RejectsNonFiniteNumbers) {
  const YamlReader reader = Read("a: .nan\nb: .inf\nc: -.inf\nd: 1e400\nv: [1, .nan]\n");
  ExpectMessage(ErrorOf([&] { reader.GetDouble("a"); }), "a",
                {"expected a finite number, received .nan"});
  ExpectMessage(ErrorOf([&] { reader.GetDouble("b"); }), "b", {"received .inf"});
  ExpectMessage(ErrorOf([&] { reader.GetDouble("c", 0.0); }), "c", {"received -.inf"});
  ExpectMessage(ErrorOf([&] { reader.GetDouble("d"); }), "d", {"received 1e400"});
  ExpectMessage(ErrorOf([&] { reader.GetVector("v"); }), "v[1]",
                {"a finite number", "received .nan"});
}

TEST(YamlReaderTest, GetVector) {
  const YamlReader reader = Read("p: [0.1, -2, 3e-3]\nempty: []\nshort: [1, 2]\nscalar: 4\n");
  const Eigen::VectorXd p = reader.GetVector("p", 3);
  ASSERT_EQ(p.size(), 3);
  EXPECT_EQ(p[0], 0.1);
  EXPECT_EQ(p[1], -2.0);
  EXPECT_EQ(p[2], 3e-3);
  EXPECT_EQ(reader.GetVector("p").size(), 3);
  EXPECT_EQ(reader.GetVector("empty").size(), 0);
  ExpectMessage(ErrorOf([&] { reader.GetVector("short", 3); }), "short",
                {"expected a list of 3 numbers, received a list of 2"});
  ExpectMessage(ErrorOf([&] { reader.GetVector("scalar", 3); }), "scalar",
                {"expected a list of 3 numbers, received 4"});
  ExpectMessage(ErrorOf([&] { reader.GetVector("scalar"); }), "scalar",
                {"expected a list of numbers, received 4"});
}

TEST(YamlReaderTest, GetIntList) {
  const YamlReader reader = Read("ids: [5, 1, 4]\nbad: [1, 2.5]\nnone: []\n");
  EXPECT_EQ(reader.GetIntList("ids"), (std::vector<int>{5, 1, 4}));
  EXPECT_TRUE(reader.GetIntList("none").empty());
  ExpectMessage(ErrorOf([&] { reader.GetIntList("bad"); }), "bad[1]",
                {"an integer", "received 2.5"});
  ExpectMessage(ErrorOf([&] { reader.GetIntList("ids[0]"); }), "ids[0]", {"key missing"});
}

TEST(YamlReaderTest, ChildAndNestedKeyPaths) {
  const YamlReader reader = Read("camera:\n  intrinsics:\n    px: -3\n  name: 7\n");
  const YamlReader intrinsics = reader.Child("camera").Child("intrinsics");
  EXPECT_EQ(reader.key_path(), "");
  EXPECT_EQ(intrinsics.key_path(), "camera.intrinsics");
  EXPECT_EQ(intrinsics.file(), kSource);
  EXPECT_EQ(intrinsics.GetDouble("px"), -3.0);
  ExpectMessage(ErrorOf([&] { intrinsics.GetDouble("py"); }), "camera.intrinsics.py",
                {"key missing"});
  ExpectMessage(ErrorOf([&] { reader.Child("camera").Child("name"); }), "camera.name",
                {"expected a mapping, received 7"});
}

TEST(YamlReaderTest, SequenceElementsHaveIndexedPaths) {
  const YamlReader reader = Read(
      "joints:\n"
      "  - {name: waist, alpha: 1.5}\n"
      "  - {name: shoulder, alpha: 0}\n"
      "  - {name: elbow, alpha: x}\n"
      "flat: [1, 2]\n"
      "scalar: 3\n");
  const std::vector<YamlReader> joints = reader.Sequence("joints");
  ASSERT_EQ(joints.size(), 3u);
  EXPECT_EQ(joints[0].GetString("name"), "waist");
  EXPECT_EQ(joints[0].GetDouble("alpha"), 1.5);
  EXPECT_EQ(joints[2].key_path(), "joints[2]");
  ExpectMessage(ErrorOf([&] { joints[2].GetDouble("alpha"); }), "joints[2].alpha",
                {"expected a finite number, received x"});
  ExpectMessage(ErrorOf([&] { reader.Sequence("flat"); }), "flat[0]",
                {"expected a mapping, received 1"});
  ExpectMessage(ErrorOf([&] { reader.Sequence("scalar"); }), "scalar",
                {"expected a list, received 3"});
}

TEST(YamlReaderTest, HasAndKeysInFileOrder) {
  const YamlReader reader = Read("zeta: 1\nalpha: 2\nmid: ~\n");
  EXPECT_TRUE(reader.Has("zeta"));
  EXPECT_TRUE(reader.Has("mid"));
  EXPECT_FALSE(reader.Has("beta"));
  EXPECT_EQ(reader.Keys(), (std::vector<std::string>{"zeta", "alpha", "mid"}));
}

TEST(YamlReaderTest, RejectUnknownKeysNamesKeyAndListsKnownOnes) {
  const YamlReader reader = Read("intrinsics: {px: 1, pxx: 2}\n");
  const YamlReader section = reader.Child("intrinsics");
  EXPECT_NO_THROW(section.RejectUnknownKeys({"px", "pxx"}));
  const std::string message = ErrorOf([&] { section.RejectUnknownKeys({"px", "py"}); });
  ExpectMessage(message, "intrinsics.pxx", {"{px, py}", "received the unknown key 'pxx'"});
}

TEST(YamlReaderTest, RejectsDuplicateKeys) {
  const std::string message = ErrorOf([] { Read("a:\n  b: 1\n  b: 2\n"); });
  ExpectMessage(message, "a.b", {"expected each key once", "line 3", "line 2"});
}

TEST(YamlReaderTest, TopLevelMustBeAMapping) {
  const std::string message = ErrorOf([] { Read("- 1\n- 2\n"); });
  EXPECT_TRUE(Contains(message, "test.yaml: top level: expected a mapping"));
  EXPECT_TRUE(Contains(message, "received a list of 2"));
}

TEST(YamlReaderTest, SyntaxErrorNamesFileAndLine) {
  const std::string message = ErrorOf([] { Read("a: 1\nb: [1, 2\nc: 3\n"); });
  EXPECT_TRUE(Contains(message, "test.yaml: line "));
  EXPECT_TRUE(Contains(message, "expected valid YAML"));
  const std::string tab_message = ErrorOf([] { Read("a: 1\n  b: 2\n"); });
  EXPECT_TRUE(Contains(tab_message, "test.yaml: line 2"));
}

TEST(YamlReaderTest, FailFormatsTheSameMessage) {
  const YamlReader section = Read("intrinsics: {px: -3}\n").Child("intrinsics");
  EXPECT_EQ(ErrorOf([&] { section.Fail("px", "a finite number > 0", "-3"); }),
            "test.yaml: key 'intrinsics.px': expected a finite number > 0, received -3");
  // An empty key fails the section itself.
  EXPECT_EQ(ErrorOf([&] { section.Fail("", "px and py", "px only"); }),
            "test.yaml: key 'intrinsics': expected px and py, received px only");
}

TEST(YamlReaderTest, GetPoseRadiansAndDegreesAgree) {
  const YamlReader reader = Read(
      "rad: {translation: [0.1, -0.2, 0.3], rpy: [0.5235987755982988, -0.7853981633974483, "
      "1.5707963267948966]}\n"
      "deg: {translation: [0.1, -0.2, 0.3], rpy_deg: [30, -45, 90]}\n");
  const Pose X_rad = reader.GetPose("rad");
  const Pose X_deg = reader.GetPose("deg");
  EXPECT_TRUE(X_rad.translation().isApprox(Vector3(0.1, -0.2, 0.3)));
  EXPECT_TRUE(X_deg.translation().isApprox(Vector3(0.1, -0.2, 0.3)));
  const Matrix3 R_expected = RotationFromRpy(Vector3(M_PI / 6, -M_PI / 4, M_PI / 2));
  EXPECT_LT((X_rad.linear() - R_expected).norm(), 1e-12);
  EXPECT_LT((X_deg.linear() - R_expected).norm(), 1e-12);
}

TEST(YamlReaderTest, GetPoseErrors) {
  const YamlReader reader = Read(
      "both: {translation: [0, 0, 0], rpy: [0, 0, 0], rpy_deg: [0, 0, 0]}\n"
      "neither: {translation: [0, 0, 0]}\n"
      "no_translation: {rpy: [0, 0, 0]}\n"
      "short: {translation: [0, 0], rpy: [0, 0, 0]}\n"
      "typo: {translation: [0, 0, 0], rpy: [0, 0, 0], rpy_rad: [0, 0, 0]}\n"
      "bad_angle: {translation: [0, 0, 0], rpy_deg: [0, ninety, 0]}\n"
      "scalar: 3\n");
  ExpectMessage(ErrorOf([&] { reader.GetPose("both"); }), "both",
                {"either 'rpy' (rad) or 'rpy_deg' (deg)", "received both"});
  ExpectMessage(ErrorOf([&] { reader.GetPose("neither"); }), "neither", {"received neither"});
  ExpectMessage(ErrorOf([&] { reader.GetPose("no_translation"); }),
                "no_translation.translation", {"key missing"});
  ExpectMessage(ErrorOf([&] { reader.GetPose("short"); }), "short.translation",
                {"expected a list of 3 numbers, received a list of 2"});
  ExpectMessage(ErrorOf([&] { reader.GetPose("typo"); }), "typo.rpy_rad",
                {"translation, rpy, rpy_deg", "unknown key 'rpy_rad'"});
  ExpectMessage(ErrorOf([&] { reader.GetPose("bad_angle"); }), "bad_angle.rpy_deg[1]",
                {"a finite number", "received ninety"});
  ExpectMessage(ErrorOf([&] { reader.GetPose("scalar"); }), "scalar",
                {"expected a mapping, received 3"});
}

TEST(YamlReaderTest, FromFileAndPathsRelativeToIt) {
  const TempDir dir;
  const std::string file = dir.Write("robot.yaml", "mesh: meshes/arm.stl\nabs: /opt/x.xml\n");
  const YamlReader reader = YamlReader::FromFile(file);
  EXPECT_EQ(reader.file(), file);
  EXPECT_EQ(reader.directory(), dir.path().string());
  EXPECT_EQ(reader.GetPath("mesh"), (dir.path() / "meshes/arm.stl").string());
  EXPECT_EQ(reader.GetPath("abs"), "/opt/x.xml");
  EXPECT_EQ(Read("a: b\n").directory(), ".");
  EXPECT_EQ(Read("a: ../b/c.xml\n").GetPath("a"), "../b/c.xml");
  ExpectMessage(ErrorOf([] { Read("a: ''\n").GetPath("a"); }), "a",
                {"a file path", "received an empty string"});
}

TEST(YamlReaderTest, FileErrors) {
  const TempDir dir;
  const std::string missing = (dir.path() / "missing.yaml").string();
  EXPECT_TRUE(Contains(ErrorOf([&] { YamlReader::FromFile(missing); }),
                       "cannot open config file '" + missing + "'"));
  EXPECT_TRUE(Contains(ErrorOf([&] { YamlReader::FromFile(dir.path().string()); }),
                       "cannot open config file '" + dir.path().string() + "'"));
  const std::string broken = dir.Write("broken.yaml", "a: 1\nb: {c: 2\n");
  const std::string message = ErrorOf([&] { YamlReader::FromFile(broken); });
  EXPECT_TRUE(Contains(message, broken + ": line "));
  EXPECT_TRUE(Contains(message, "expected valid YAML"));
  const std::string file = dir.Write("bad_value.yaml", "rate: x\n");
  EXPECT_EQ(ErrorOf([&] { YamlReader::FromFile(file).GetDouble("rate"); }),
            file + ": key 'rate': expected a finite number, received x");
}

}  // namespace
}  // namespace pbvs

namespace pbvs {
namespace {

TEST(YamlReaderCheckTest, ReportsALibraryCheckAtTheKey) {
  const YamlReader reader = YamlReader::FromString("gain: {lambda: -1}\n", "controller.yaml");
  const YamlReader gain = reader.Child("gain");
  gain.Check("lambda", "a gain > 0", [] {});  // a passing check does nothing
  try {
    gain.Check("lambda", "a gain > 0", [] { throw std::invalid_argument("lambda is -1"); });
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("controller.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find("gain.lambda"), std::string::npos) << message;
    EXPECT_NE(message.find("expected a gain > 0"), std::string::npos) << message;
    EXPECT_NE(message.find("lambda is -1"), std::string::npos) << message;
  }
}

TEST(YamlReaderTest, WithOverridesMergesMappingsAndReplacesTheRest) {
  const YamlReader base = Read(
      "a: 1\n"
      "b: {c: 2, d: {e: 3, f: 4}}\n"
      "list: [1, 2, 3]\n");
  const YamlReader overrides = Read("b: {d: {f: 40}, g: 5}\nlist: [7]\nh: x\n");
  const YamlReader merged = base.WithOverrides(overrides, "merged source");
  EXPECT_EQ(merged.GetInt("a"), 1);
  EXPECT_EQ(merged.Child("b").GetInt("c"), 2);
  EXPECT_EQ(merged.Child("b").Child("d").GetInt("e"), 3);
  EXPECT_EQ(merged.Child("b").Child("d").GetInt("f"), 40);
  EXPECT_EQ(merged.Child("b").GetInt("g"), 5);
  EXPECT_EQ(merged.GetIntList("list"), std::vector<int>{7});
  EXPECT_EQ(merged.GetString("h"), "x");
  EXPECT_EQ(merged.file(), "merged source");
  // The base itself is unchanged.
  EXPECT_EQ(base.Child("b").Child("d").GetInt("f"), 4);
  EXPECT_FALSE(base.Has("h"));
  // Messages name the merged source.
  EXPECT_TRUE(Contains(ErrorOf([&] { merged.GetDouble("h"); }), "merged source: key 'h'"));
}

TEST(YamlReaderTest, WithOverridesKeepsTheBaseDirectoryForPaths) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "pbvs_overrides";
  std::filesystem::create_directories(dir / "sub");
  const std::string file = (dir / "sub" / "base.yaml").string();
  std::ofstream(file) << "target: ../t.yaml\n";
  const YamlReader merged =
      YamlReader::FromFile(file).WithOverrides(Read("target: ../other.yaml\n"), "variant");
  EXPECT_EQ(std::filesystem::path(merged.GetPath("target")).lexically_normal(),
            (dir / "other.yaml").lexically_normal());
  std::filesystem::remove_all(dir);
}

TEST(YamlReaderTest, ExtendsIsItsBaseWithItsOwnKeysOver) {
  TempDir dir;
  dir.Write("base.yaml", "robot: robot.yaml\nrate: 10\nexcite: {plan: target, period: 4}\n");
  const std::string variant =
      dir.Write("variant.yaml", "extends: base.yaml\nrobot: other.yaml\nexcite: {period: 6}\n");
  const YamlReader reader = YamlReader::FromFile(variant);
  EXPECT_FALSE(reader.Has("extends"));
  EXPECT_EQ(reader.GetInt("rate"), 10);
  EXPECT_EQ(reader.Child("excite").GetString("plan"), "target");
  EXPECT_EQ(reader.Child("excite").GetInt("period"), 6);
  EXPECT_EQ(std::filesystem::path(reader.GetPath("robot")).filename(), "other.yaml");
  // Chains, and messages that name both files.
  const std::string again = dir.Write("again.yaml", "extends: variant.yaml\nrate: 20\n");
  const YamlReader chained = YamlReader::FromFile(again);
  EXPECT_EQ(chained.GetInt("rate"), 20);
  EXPECT_EQ(chained.Child("excite").GetInt("period"), 6);
  const std::string message = ErrorOf([&] { chained.GetDouble("robot"); });
  EXPECT_TRUE(Contains(message, "again.yaml (extending ")) << message;
}

TEST(YamlReaderTest, ExtendsRefusesAMissingBaseAndACycle) {
  TempDir dir;
  const std::string missing = dir.Write("missing.yaml", "extends: nowhere.yaml\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { YamlReader::FromFile(missing); }),
                       "nowhere.yaml' (no such file)"));
  const std::string self = dir.Write("self.yaml", "extends: self.yaml\na: 1\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { YamlReader::FromFile(self); }),
                       "key 'extends': expected a chain of at most 8 base files"));
  const std::string mapping = dir.Write("mapping.yaml", "extends: {a: 1}\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { YamlReader::FromFile(mapping); }),
                       "key 'extends': expected the path of the config file"));
}

}  // namespace
}  // namespace pbvs
