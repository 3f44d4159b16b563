#include "metrics/plot.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Sets (or unsets, with nullptr) PBVS_PLOT for one test and restores it after.
class ScopedPlotScript {
 public:
  explicit ScopedPlotScript(const char* value) {
    if (const char* old = std::getenv("PBVS_PLOT")) old_ = old;
    if (value == nullptr) {
      ::unsetenv("PBVS_PLOT");
    } else {
      ::setenv("PBVS_PLOT", value, 1);
    }
  }
  ~ScopedPlotScript() {
    if (old_) {
      ::setenv("PBVS_PLOT", old_->c_str(), 1);
    } else {
      ::unsetenv("PBVS_PLOT");
    }
  }
  ScopedPlotScript(const ScopedPlotScript&) = delete;
  ScopedPlotScript& operator=(const ScopedPlotScript&) = delete;

 private:
  std::optional<std::string> old_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

uint32_t BigEndian(const std::string& bytes, size_t at) {
  uint32_t value = 0;
  for (size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

// The PNG signature, then IHDR (length 13) with width and height.
void ExpectPng(const std::string& path, uint32_t width, uint32_t height) {
  const std::string bytes = ReadFile(path);
  ASSERT_GE(bytes.size(), 24u) << path;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(BigEndian(bytes, 8), 13u);
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian(bytes, 16), width);
  EXPECT_EQ(BigEndian(bytes, 20), height);
}

// A stand-in for tools/pbvs_plot.py: keeps a copy of the spec it is given, then exits
// `code` after printing `message`.
std::string FakeScript(const test::TempDir& dir, int code, const std::string& message) {
  const std::string path = dir.Write(
      "fake_plot.py", "import shutil, sys\nshutil.copy(sys.argv[1], sys.argv[1] + '.seen')\n"
                      "print('" + message + "', file=sys.stderr)\nsys.exit(" +
                          std::to_string(code) + ")\n");
  ::chmod(path.c_str(), 0755);
  return path;
}

LinePlot LogPlot() {
  LinePlot plot{"model error", "t (s)", "mm", true, {}};
  PlotSeries a{"a", {}, {}}, b{"b \"quoted\"", {}, {}};
  for (int i = 0; i <= 50; ++i) {
    a.x.push_back(0.1 * i);
    a.y.push_back(100.0 * std::pow(10.0, -0.1 * i));  // 1e2 .. 1e-3
    b.x.push_back(0.1 * i);
    b.y.push_back(i % 10 == 0 ? 0.0 : 1e-3 * (1 + i));  // zeros are left out on a log axis
  }
  a.y[3] = kNaN;
  a.x[4] = kInf;
  b.y[5] = -1.0;
  plot.series = {a, b};
  return plot;
}

TEST(PlotTest, BinHasTheScriptBesideTheTests) {
  // The unit tests run from bin/, where the build copies tools/pbvs_plot.py.
  const std::filesystem::path bin = std::filesystem::read_symlink("/proc/self/exe").parent_path();
  EXPECT_TRUE(std::filesystem::is_regular_file(bin / "pbvs_plot")) << bin;
  EXPECT_EQ(::access((bin / "pbvs_plot").c_str(), X_OK), 0) << "not executable";
}

TEST(PlotTest, LogLinePlotIsA1000By600Png) {
  const ScopedPlotScript script(nullptr);  // the one beside the executable
  const test::TempDir dir;
  const std::string path = (dir.path() / "log.png").string();
  EXPECT_TRUE(WriteLinePlot(LogPlot(), path));
  ExpectPng(path, 1000, 600);
  EXPECT_FALSE(std::filesystem::exists(path + ".plot.json")) << "the spec is removed";
}

TEST(PlotTest, HistogramIsA1000By600Png) {
  const ScopedPlotScript script(nullptr);
  const test::TempDir dir;
  const std::string path = (dir.path() / "histogram.png").string();
  std::vector<double> values;
  for (int i = 0; i < 500; ++i) values.push_back(std::sin(i) * std::sin(i));
  values.push_back(kNaN);
  values.push_back(-kInf);
  EXPECT_TRUE(WriteHistogram(values, 40, "latency", "ms", path));
  ExpectPng(path, 1000, 600);
  EXPECT_FALSE(std::filesystem::exists(path + ".plot.json"));
}

TEST(PlotTest, EmptyPlotsAreDrawn) {
  // No points left (all non-positive on a log axis), no series, no values: still a PNG.
  const ScopedPlotScript script(nullptr);
  const test::TempDir dir;
  EXPECT_TRUE(WriteLinePlot({"zeros", "t", "mm", true, {{"z", {0.0, 1.0}, {0.0, -1.0}}}},
                            (dir.path() / "zeros.png").string()));
  ExpectPng((dir.path() / "zeros.png").string(), 1000, 600);
  EXPECT_TRUE(WriteLinePlot({}, (dir.path() / "none.png").string()));
  EXPECT_TRUE(WriteHistogram({kNaN}, 0, "", "", (dir.path() / "hist.png").string()));
  ExpectPng((dir.path() / "hist.png").string(), 1000, 600);
}

TEST(PlotTest, SpecHasNoNonFiniteOrNonPositiveLogValues) {
  const test::TempDir dir;
  const ScopedPlotScript script(FakeScript(dir, 0, "").c_str());
  const std::string path = (dir.path() / "log.png").string();
  LinePlot plot{"t", "x", "y", true, {{"s", {0.0, 1.0, 2.0, 3.0, kNaN, 5.0, 6.0},
                                       {1.5, kNaN, -2.0, 0.0, 4.0, kInf, 0.123456789012}}}};
  EXPECT_TRUE(WriteLinePlot(plot, path));
  const std::string spec = ReadFile(path + ".plot.json.seen");
  EXPECT_NE(spec.find("\"x\":[0,6],\"y\":[1.5,0.123456789]"), std::string::npos) << spec;
  for (const char* token : {"nan", "NaN", "inf", "Infinity"}) {
    EXPECT_EQ(spec.find(token), std::string::npos) << token << " in " << spec;
  }
  EXPECT_NE(spec.find("\"log_y\":true"), std::string::npos) << spec;
  EXPECT_NE(spec.find("\"out\":\"" + path + "\""), std::string::npos) << spec;

  EXPECT_TRUE(WriteHistogram({1.0, kNaN, kInf, 2.0}, 5, "h", "ms", path));
  const std::string histogram = ReadFile(path + ".plot.json.seen");
  EXPECT_NE(histogram.find("\"bins\":5,\"values\":[1,2]"), std::string::npos) << histogram;
  EXPECT_NE(histogram.find("\"kind\":\"histogram\""), std::string::npos) << histogram;
}

TEST(PlotTest, MissingScriptReturnsFalse) {
  const test::TempDir dir;
  const ScopedPlotScript script((dir.path() / "no_such_pbvs_plot").c_str());
  const std::string path = (dir.path() / "x.png").string();
  bool written = true;
  EXPECT_NO_THROW(written = WriteLinePlot(LogPlot(), path));
  EXPECT_FALSE(written);
  EXPECT_NO_THROW(written = WriteHistogram({1.0, 2.0}, 4, "h", "ms", path));
  EXPECT_FALSE(written);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".plot.json"));
}

TEST(PlotTest, MissingMatplotlibReturnsFalse) {
  // Exit 3 is the script's "python3-matplotlib is not installed".
  const test::TempDir dir;
  const ScopedPlotScript script(FakeScript(dir, 3, "no matplotlib").c_str());
  bool written = true;
  EXPECT_NO_THROW(written = WriteLinePlot(LogPlot(), (dir.path() / "x.png").string()));
  EXPECT_FALSE(written);
}

TEST(PlotTest, ScriptFailureThrowsWithItsMessage) {
  const test::TempDir dir;
  const ScopedPlotScript script(FakeScript(dir, 2, "pbvs_plot: bad spec here").c_str());
  const std::string path = (dir.path() / "x.png").string();
  try {
    WriteLinePlot(LogPlot(), path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("exited 2"), std::string::npos) << what;
    EXPECT_NE(what.find("pbvs_plot: bad spec here"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".plot.json"));
}

TEST(PlotTest, UnwritableDirectoryThrows) {
  const ScopedPlotScript script(nullptr);
  EXPECT_THROW(WriteLinePlot(LogPlot(), "/nonexistent/dir/x.png"), std::runtime_error);
  EXPECT_THROW(WriteHistogram({1.0}, 4, "h", "ms", "/nonexistent/dir/x.png"), std::runtime_error);
}

}  // namespace
}  // namespace pbvs
