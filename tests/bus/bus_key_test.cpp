#include "bus/bus_key.h"

#include <sys/stat.h>

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::Contains;
using test::TempDir;

constexpr char kHexKey[] = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

// Sets (or unsets, for nullopt) $PBVS_BUS_KEY_FILE for one test and restores it after.
class ScopedKeyEnvironment {
 public:
  explicit ScopedKeyEnvironment(const std::optional<std::string>& value) {
    if (const char* old = std::getenv(kBusKeyFileEnv)) saved_ = old;
    if (value) {
      setenv(kBusKeyFileEnv, value->c_str(), 1);
    } else {
      unsetenv(kBusKeyFileEnv);
    }
  }
  ~ScopedKeyEnvironment() {
    if (saved_) {
      setenv(kBusKeyFileEnv, saved_->c_str(), 1);
    } else {
      unsetenv(kBusKeyFileEnv);
    }
  }

 private:
  std::optional<std::string> saved_;
};

// A key file with `text` and `mode`.
std::string KeyFile(const TempDir& dir, const std::string& name, const std::string& text,
                    mode_t mode = 0600) {
  const std::string path = dir.Write(name, text);
  EXPECT_EQ(chmod(path.c_str(), mode), 0);
  return path;
}

std::string LoadError(const std::string& path) {
  return test::ErrorOf<std::runtime_error>([&] { LoadBusKey(path); });
}

mode_t ModeOf(const std::string& path) {
  struct stat info {};
  EXPECT_EQ(stat(path.c_str(), &info), 0);
  return info.st_mode & 07777;
}

TEST(BusKeyTest, CreateThenLoadGivesTheSameKey) {
  TempDir dir;
  const std::string path = (dir.path() / "pbvs_bus_key").string();
  const BusKey created = CreateBusKeyFile(path);
  EXPECT_EQ(ModeOf(path), 0600u);
  const std::string text = test::ReadText(path);
  ASSERT_EQ(text.size(), 65u);  // 64 hex digits and a newline
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.find_first_not_of("0123456789abcdef"), 64u);
  const BusKey loaded = LoadBusKey(path);
  EXPECT_EQ(loaded.bytes, created.bytes);
}

TEST(BusKeyTest, CreatedKeysAreRandom) {
  TempDir dir;
  const BusKey a = CreateBusKeyFile((dir.path() / "a").string());
  const BusKey b = CreateBusKeyFile((dir.path() / "b").string());
  EXPECT_NE(a.bytes, b.bytes);
  EXPECT_NE(a.bytes, BusKey().bytes);
}

TEST(BusKeyTest, CreateRefusesAnExistingFileAndLeavesItAlone) {
  TempDir dir;
  const std::string path = (dir.path() / "pbvs_bus_key").string();
  const BusKey first = CreateBusKeyFile(path);
  const std::string text = test::ReadText(path);
  test::ExpectThrowWithMessage<std::runtime_error>([&] { CreateBusKeyFile(path); },
                                                   {"bus key file '", "pbvs_bus_key",
                                                    "cannot create it"});
  EXPECT_EQ(test::ReadText(path), text);
  EXPECT_EQ(LoadBusKey(path).bytes, first.bytes);
  // Any existing file, not only a key.
  const std::string other = dir.Write("other", "not a key\n");
  EXPECT_THROW(CreateBusKeyFile(other), std::runtime_error);
  EXPECT_EQ(test::ReadText(other), "not a key\n");
}

TEST(BusKeyTest, CreateRefusesAMissingDirectory) {
  TempDir dir;
  const std::string path = (dir.path() / "no_such_dir" / "key").string();
  test::ExpectThrowWithMessage<std::runtime_error>([&] { CreateBusKeyFile(path); },
                                                   {path.c_str(), "cannot create it"});
}

TEST(BusKeyTest, LoadParsesTheHexDigits) {
  TempDir dir;
  const BusKey key = LoadBusKey(KeyFile(dir, "key", std::string(kHexKey) + "\n"));
  for (std::size_t i = 0; i < kBusKeyBytes; ++i) EXPECT_EQ(key.bytes[i], i);
  // Upper case, no newline, a CRLF, and the owner-read-only mode are all fine.
  std::string upper = "FF" + std::string(kHexKey).substr(2);
  EXPECT_EQ(LoadBusKey(KeyFile(dir, "upper", "Ab" + std::string(kHexKey).substr(2))).bytes[0],
            0xAB);
  EXPECT_EQ(LoadBusKey(KeyFile(dir, "bare", upper)).bytes[0], 0xFF);
  EXPECT_EQ(LoadBusKey(KeyFile(dir, "crlf", std::string(kHexKey) + "\r\n")).bytes, key.bytes);
  EXPECT_EQ(LoadBusKey(KeyFile(dir, "ro", kHexKey, 0400)).bytes, key.bytes);
}

TEST(BusKeyTest, LoadRefusesAFileOthersCanReadOrWrite) {
  TempDir dir;
  for (const mode_t mode : {0644, 0640, 0604, 0660, 0620, 0602, 0666, 0700 | 0044}) {
    const std::string path = KeyFile(dir, "key_" + std::to_string(mode), kHexKey, mode);
    const std::string message = LoadError(path);
    std::ostringstream octal;
    octal << "0" << std::oct << mode;
    EXPECT_TRUE(Contains(message, "bus key file '" + path + "'"));
    EXPECT_TRUE(Contains(message, "expected mode 0600"));
    EXPECT_TRUE(Contains(message, "received " + octal.str()));
    EXPECT_TRUE(Contains(message, "chmod 600"));
  }
}

TEST(BusKeyTest, LoadRefusesAWrongLengthNamingTheFile) {
  TempDir dir;
  const std::string key = kHexKey;
  const std::pair<std::string, std::size_t> cases[] = {
      {key.substr(0, 63), 63},       // one digit short
      {key + "0", 65},               // one digit long
      {key.substr(0, 62), 62},       // one byte short
      {"", 0},                       // empty
      {key + "\n" + key, 129},       // two keys
      {key + " \n", 65},             // a trailing space
      {" " + key, 65},               // a leading space
  };
  int i = 0;
  for (const auto& [text, length] : cases) {
    const std::string path = KeyFile(dir, "key" + std::to_string(i++), text);
    const std::string message = LoadError(path);
    EXPECT_TRUE(Contains(message, "bus key file '" + path + "'"));
    EXPECT_TRUE(Contains(message, "expected 64 hex digits, received " + std::to_string(length) +
                                      " characters"));
  }
}

TEST(BusKeyTest, LoadRefusesNonHexDigits) {
  TempDir dir;
  for (const std::size_t at : {std::size_t{0}, std::size_t{1}, std::size_t{31}, std::size_t{63}}) {
    for (const char bad : {'g', 'G', 'x', ' ', '-', '\0'}) {
      std::string text = kHexKey;
      text[at] = bad;
      const std::string path = KeyFile(dir, "key", text);
      const std::string message = LoadError(path);
      EXPECT_TRUE(Contains(message, "bus key file '" + path + "'"));
      EXPECT_TRUE(Contains(message, "expected 64 hex digits")) << "at " << at << " '" << bad << "'";
    }
  }
}

TEST(BusKeyTest, LoadRefusesAMissingFileAndADirectory) {
  TempDir dir;
  const std::string missing = (dir.path() / "missing").string();
  const std::string message = LoadError(missing);
  EXPECT_TRUE(Contains(message, "bus key file '" + missing + "': cannot read it"));
  const std::string directory = (dir.path() / "subdir").string();
  std::filesystem::create_directory(directory);
  chmod(directory.c_str(), 0700);
  EXPECT_TRUE(Contains(LoadError(directory), "expected a regular file"));
}

TEST(BusKeyTest, EnvironmentUnsetOrEmptyGivesNoKeyWithAReason) {
  for (const std::optional<std::string>& value :
       {std::optional<std::string>(), std::optional<std::string>("")}) {
    ScopedKeyEnvironment environment(value);
    std::string why;
    EXPECT_FALSE(LoadBusKeyFromEnvironment(&why).has_value());
    EXPECT_TRUE(Contains(why, "no bus key"));
    EXPECT_TRUE(Contains(why, "PBVS_BUS_KEY_FILE is not set"));
    EXPECT_FALSE(LoadBusKeyFromEnvironment(nullptr).has_value());  // why is optional
  }
}

TEST(BusKeyTest, EnvironmentNamingAMissingOrBadFileThrows) {
  TempDir dir;
  const std::string missing = (dir.path() / "missing_key").string();
  {
    ScopedKeyEnvironment environment(missing);
    std::string why;
    test::ExpectThrowWithMessage<std::runtime_error>([&] { LoadBusKeyFromEnvironment(&why); },
                                                     {missing.c_str(), "cannot read it"});
  }
  {
    const std::string readable = KeyFile(dir, "readable", kHexKey, 0644);
    ScopedKeyEnvironment environment(readable);
    test::ExpectThrowWithMessage<std::runtime_error>([&] { LoadBusKeyFromEnvironment(nullptr); },
                                                     {readable.c_str(), "expected mode 0600"});
  }
}

TEST(BusKeyTest, EnvironmentNamingAGoodFileGivesItsKey) {
  TempDir dir;
  const std::string path = (dir.path() / "pbvs_bus_key").string();
  const BusKey created = CreateBusKeyFile(path);
  ScopedKeyEnvironment environment(path);
  std::string why = "unchanged";
  const std::optional<BusKey> key = LoadBusKeyFromEnvironment(&why);
  ASSERT_TRUE(key.has_value());
  EXPECT_EQ(key->bytes, created.bytes);
}

TEST(BusKeyTest, RandomStreamIdsAreNonZeroAndDiffer) {
  const uint64_t a = RandomStreamId();
  const uint64_t b = RandomStreamId();
  EXPECT_NE(a, 0u);
  EXPECT_NE(b, 0u);
  EXPECT_NE(a, b);  // 2^-64 odds of a false failure
}

}  // namespace
}  // namespace pbvs
