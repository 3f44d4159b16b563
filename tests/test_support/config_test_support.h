#pragma once
// Helpers for the config and experiment tests: message checks, caught error messages, a
// per-test temporary directory, and text edits of shipped config files.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace pbvs {
namespace test {

// The shipped config directory of the source tree.
inline std::string SourceConfigDir() { return std::string(PBVS_SOURCE_DIR) + "/config"; }

inline ::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// A config error message names the file and the key path, and says what was expected and
// what was received: "<source>: key '<key_path>': expected <expected>, received <received>".
inline void ExpectKeyMessage(const std::string& message, const std::string& source,
                             const std::string& key_path, const std::string& expected,
                             const std::string& received) {
  EXPECT_TRUE(Contains(message, source + ": key '" + key_path + "': expected "));
  EXPECT_TRUE(Contains(message, expected));
  EXPECT_TRUE(Contains(message, ", received " + received));
}

// Runs `body`, expects an `Exception` and returns its message ("" and a failure otherwise).
template <typename Exception, typename Body>
std::string ErrorOf(const Body& body) {
  try {
    body();
  } catch (const Exception& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type, message: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected an exception, none was thrown";
  return "";
}

inline std::string ReadText(const std::string& path) {
  std::ifstream stream(path);
  EXPECT_TRUE(stream.good()) << "cannot read " << path;
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

// `text` with its only occurrence of `from` replaced by `to`; fails the test if `from` does
// not occur exactly once (so an edited fixture cannot silently stop testing anything).
inline std::string ReplaceOnce(const std::string& text, const std::string& from,
                               const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    ADD_FAILURE() << "'" << from << "' does not occur exactly once in:\n" << text;
    return text;
  }
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// A fresh directory under the test temp dir, named after the test, removed at the end.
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
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  // Writes `text` to `name` in the directory and returns the file's path.
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string file = (path_ / name).string();
    std::ofstream(file) << text;
    return file;
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace test
}  // namespace pbvs
