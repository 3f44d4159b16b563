#include "experiment/report.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "test_support/config_test_support.h"
#include "test_support/json_parser.h"

namespace pbvs {
namespace {

using test::Contains;
using test::JsonValue;

constexpr double kDeg = M_PI / 180.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

PoseVector PoseErrors(double mm, double deg) {
  PoseVector errors;
  errors << 1e-3 * mm, 2e-3 * mm, 3e-3 * mm, deg * kDeg, 2 * deg * kDeg, 3 * deg * kDeg;
  return errors;
}

// Two trials of a made-up three-coordinate model: a two-view method with one failure, a
// method with no estimate at all, a decoupled EKF that converged in one trial of two, and the
// ideal-model filter.
ExperimentResults MadeUpResults(bool with_history) {
  ExperimentResults r;
  r.scenario = "demo \"quoted\"\tname";
  r.description = "A made-up run.";
  r.trials = 2;
  r.seed = 5;
  r.coordinate_names = {"X1", "X2", "Y2"};
  MethodTrials midpoint("midpoint");
  midpoint.model_errors = {Eigen::Vector3d(0.001, 0.002, 0.003),
                           Eigen::Vector3d(0.003, 0.002, 0.001)};
  midpoint.pose_errors = {PoseErrors(1.0, 1.0), PoseErrors(3.0, 3.0)};
  midpoint.failures = 1;
  MethodTrials rough("rough");
  rough.failures = 2;
  MethodTrials dekf("dekf");
  dekf.model_errors = {Eigen::Vector3d(0.0001, 0.0002, 0.0002),
                       Eigen::Vector3d(0.0003, 0.0001, 0.0002)};
  dekf.pose_errors = {PoseErrors(0.1, 0.1), PoseErrors(0.3, 0.3)};
  dekf.time_to_converge = {1.5, kNaN};
  dekf.converged = {true, false};
  MethodTrials ideal("ideal_model");
  ideal.has_model = false;
  ideal.model_errors = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  ideal.pose_errors = {PoseErrors(0.05, 0.05), PoseErrors(0.05, 0.05)};
  r.methods = {midpoint, rough, dekf, ideal};
  if (with_history) {
    r.history.times = {0.0, 2.0};
    r.history.mean_errors = {Eigen::Vector3d(0.01, 0.02, 0.03),
                             Eigen::Vector3d(0.001, 0.002, 0.003)};
    r.history.mean_rms = {0.02, 0.002};
    r.history.p95_rms = {0.03, 0.003};
    r.converge_rms = 0.001;
    r.converge_within = 20.0;
    r.final_rms = 0.0005;
    r.pose_error_after = 20.0;
  }
  r.simulated_seconds = 120.0;
  r.wall_seconds = 0.5;
  return r;
}

JsonValue ParseJsonReport(const ExperimentResults& results, std::string* text) {
  std::ostringstream out;
  WriteJsonReport(results, out);
  *text = out.str();
  JsonValue root;
  std::string error;
  EXPECT_TRUE(test::JsonParser(*text).Parse(&root, &error)) << error << "\n" << *text;
  return root;
}

TEST(JsonParserTest, RejectsWhatIsNotJson) {
  // The checks below rely on the parser: make sure it can say no.
  JsonValue value;
  for (const char* bad : {"{\"a\": nan}", "{\"a\": 1,}", "{\"a\": 1", "[1 2]", "{\"a\": inf}",
                          "{a: 1}", "\"tab\there\"", "{\"a\": 1} x", "{\"a\": -}",
                          "{\"a\": 1, \"a\": 2}", "01", "1."}) {
    EXPECT_FALSE(test::JsonParser(bad).Parse(&value, nullptr)) << bad;
  }
  ASSERT_TRUE(test::JsonParser("{\"a\": [1, -2.5e-3, null, true], \"b\": {\"c\": \"\\\"\"}}")
                  .Parse(&value, nullptr));
  EXPECT_EQ(value["a"].items.size(), 4u);
  EXPECT_EQ(value["a"].items[1].number, -2.5e-3);
  EXPECT_TRUE(value["a"].items[2].is_null());
  EXPECT_EQ(value["b"]["c"].text, "\"");
}

TEST(JsonReportTest, DocumentedKeysAndValues) {
  std::string text;
  const JsonValue root = ParseJsonReport(MadeUpResults(true), &text);
  EXPECT_EQ(root["scenario"].text, "demo \"quoted\"\tname");
  EXPECT_EQ(root["trials"].number, 2.0);
  EXPECT_EQ(root["seed"].number, 5.0);
  ASSERT_TRUE(root["methods"].is_object());
  EXPECT_EQ(root["methods"].keys,
            (std::vector<std::string>{"midpoint", "rough", "dekf", "ideal_model"}));

  for (const std::string& name : root["methods"].keys) {
    SCOPED_TRACE(name);
    const JsonValue& m = root["methods"][name];
    EXPECT_EQ(m["model_error_mm"].keys, (std::vector<std::string>{"X1", "X2", "Y2"}));
    EXPECT_TRUE(m.Has("model_rmse_mm"));
    EXPECT_TRUE(m.Has("model_max_error_mm"));
    EXPECT_EQ(m["pose_error"].keys, (std::vector<std::string>{"x_mm", "y_mm", "z_mm", "phi_deg",
                                                              "theta_deg", "psi_deg"}));
    for (const char* stats : {"model_rmse_mm_stats", "model_max_error_mm_stats"}) {
      EXPECT_EQ(m[stats].keys,
                (std::vector<std::string>{"mean", "std", "p95", "max", "count"}));
    }
    EXPECT_TRUE(m["failures"].is_number());
    // Only the decoupled EKF has convergence figures.
    EXPECT_EQ(m.Has("time_to_1mm_s"), name == "dekf");
    EXPECT_EQ(m.Has("time_to_1mm_s_stats"), name == "dekf");
    EXPECT_EQ(m.Has("converged_fraction"), name == "dekf");
  }

  // Means over trials, in mm and degrees.
  const JsonValue& midpoint = root["methods"]["midpoint"];
  EXPECT_DOUBLE_EQ(midpoint["model_error_mm"]["X1"].number, 2.0);
  EXPECT_DOUBLE_EQ(midpoint["model_error_mm"]["Y2"].number, 2.0);
  EXPECT_NEAR(midpoint["model_rmse_mm"].number, std::sqrt(14.0 / 3.0), 1e-8);
  EXPECT_DOUBLE_EQ(midpoint["model_max_error_mm"].number, 3.0);
  EXPECT_NEAR(midpoint["pose_error"]["x_mm"].number, 2.0, 1e-8);
  EXPECT_NEAR(midpoint["pose_error"]["y_mm"].number, 4.0, 1e-8);
  EXPECT_NEAR(midpoint["pose_error"]["phi_deg"].number, 2.0, 1e-8);
  EXPECT_NEAR(midpoint["pose_error"]["psi_deg"].number, 6.0, 1e-8);
  EXPECT_EQ(midpoint["model_max_error_mm_stats"]["count"].number, 2.0);
  EXPECT_EQ(midpoint["failures"].number, 1.0);

  const JsonValue& dekf = root["methods"]["dekf"];
  // The trial that never converged is left out of the mean.
  EXPECT_DOUBLE_EQ(dekf["time_to_1mm_s"].number, 1.5);
  EXPECT_EQ(dekf["time_to_1mm_s_stats"]["count"].number, 1.0);
  EXPECT_DOUBLE_EQ(dekf["converged_fraction"].number, 0.5);
  EXPECT_DOUBLE_EQ(root["methods"]["ideal_model"]["model_rmse_mm"].number, 0.0);

  const JsonValue& history = root["model_rmse_mm_history"];
  ASSERT_EQ(history["t_s"].items.size(), 2u);
  EXPECT_EQ(history["t_s"].items[1].number, 2.0);
  EXPECT_DOUBLE_EQ(history["mean"].items[1].number, 2.0);
  EXPECT_DOUBLE_EQ(root["wall_seconds"].number, 0.5);
}

TEST(JsonReportTest, MissingFiguresAreNull) {
  std::string text;
  const JsonValue root = ParseJsonReport(MadeUpResults(true), &text);
  // No trial of "rough" gave an estimate.
  const JsonValue& rough = root["methods"]["rough"];
  ASSERT_TRUE(rough.is_object());
  EXPECT_TRUE(rough["model_error_mm"]["X1"].is_null());
  EXPECT_TRUE(rough["model_rmse_mm"].is_null());
  EXPECT_TRUE(rough["pose_error"]["theta_deg"].is_null());
  EXPECT_TRUE(rough["model_rmse_mm_stats"]["mean"].is_null());
  EXPECT_EQ(rough["model_rmse_mm_stats"]["count"].number, 0.0);
  EXPECT_EQ(rough["failures"].number, 2.0);
  EXPECT_TRUE(Contains(text, "null"));
  EXPECT_FALSE(Contains(text, "nan"));
  EXPECT_FALSE(Contains(text, "inf"));
}

TEST(JsonReportTest, TwoViewRunsHaveNoHistory) {
  std::string text;
  const JsonValue root = ParseJsonReport(MadeUpResults(false), &text);
  EXPECT_FALSE(root.Has("model_rmse_mm_history"));
  EXPECT_TRUE(root.Has("wall_seconds"));
}

TEST(JsonReportTest, EscapesControlCharactersInNames) {
  ExperimentResults results = MadeUpResults(false);
  results.scenario = std::string("a\\b\nc\x01" "d");
  std::string text;
  const JsonValue root = ParseJsonReport(results, &text);
  EXPECT_EQ(root["scenario"].text, results.scenario);
}

std::string Markdown(const ExperimentResults& results) {
  std::ostringstream out;
  WriteMarkdownReport(results, out);
  return out.str();
}

TEST(MarkdownReportTest, TablesAndHeaders) {
  const std::string md = Markdown(MadeUpResults(true));
  EXPECT_TRUE(Contains(md, "## demo \"quoted\"\tname\n"));
  EXPECT_TRUE(Contains(md, "A made-up run."));
  EXPECT_TRUE(Contains(md, "2 trials, seeds 5..6."));
  EXPECT_TRUE(Contains(md, "### Model errors (mm)\n\n| Method | X1 | X2 | Y2 | RMS | max |\n"
                           "|---|---|---|---|---|---|\n"));
  // mean ± std (p95): X1 of midpoint is 1 and 3 mm.
  EXPECT_TRUE(Contains(md, "| midpoint | 2.00 ± 1.41 (3.00) | 2.00 ± 0.00 (2.00) |"));
  EXPECT_TRUE(Contains(md, "| rough | n/a | n/a | n/a | n/a | n/a |"));
  EXPECT_TRUE(Contains(md, "### Pose errors (mean over t >= 20 s)\n\n| Method | X (mm) | Y (mm) | "
                           "Z (mm) | phi (deg) | theta (deg) | psi (deg) |\n"));
  EXPECT_TRUE(Contains(md, "| ideal_model | 0.05 ± 0.00 (0.05) |"));
  EXPECT_TRUE(Contains(md, "midpoint: no estimate in 1 trials."));
  EXPECT_TRUE(Contains(md, "### Model error against time (mean over trials, mm)\n\n"
                           "| t (s) | RMS | RMS p95 | X1 | X2 | Y2 |\n"));
  EXPECT_TRUE(Contains(md, "| 2.0 | 2.000 | 3.000 | 1.000 | 2.000 | 3.000 |"));
  EXPECT_TRUE(Contains(md, "### Convergence of dekf"));
  EXPECT_TRUE(Contains(md, "50.0 % of 2 trials"));
  EXPECT_TRUE(Contains(md, "pose error ratio dekf / ideal_model"));
  EXPECT_TRUE(Contains(md, "Simulated 120 s in 0.50 s wall time (240x real time)."));
}

TEST(MarkdownReportTest, IdealModelHasNoModelRow) {
  const std::string md = Markdown(MadeUpResults(false));
  const size_t model_table = md.find("### Model errors");
  const size_t pose_table = md.find("### Pose errors");
  ASSERT_NE(model_table, std::string::npos);
  ASSERT_NE(pose_table, std::string::npos);
  const std::string model_part = md.substr(model_table, pose_table - model_table);
  EXPECT_FALSE(Contains(model_part, "ideal_model"));
  EXPECT_TRUE(Contains(model_part, "| dekf |"));
  EXPECT_TRUE(Contains(md.substr(pose_table), "| ideal_model |"));
  // A two-view run: no time table, and the pose table says nothing about a window.
  EXPECT_TRUE(Contains(md, "### Pose errors\n"));
  EXPECT_FALSE(Contains(md, "Model error against time"));
}

TEST(MarkdownReportTest, SingleTrialCellsAreJustTheMean) {
  ExperimentResults results = MadeUpResults(false);
  results.trials = 1;
  results.methods.erase(results.methods.begin() + 1, results.methods.end());
  results.methods[0].model_errors.resize(1);
  results.methods[0].pose_errors.resize(1);
  const std::string md = Markdown(results);
  EXPECT_TRUE(Contains(md, "1 trial, seeds 5..5."));
  EXPECT_TRUE(Contains(md, "| midpoint | 1.00 | 2.00 | 3.00 |"));
  EXPECT_FALSE(Contains(md, "±"));
}

TEST(HistoryCsvTest, HeaderAndRows) {
  std::ostringstream out;
  WriteHistoryCsv(MadeUpResults(true), out);
  EXPECT_EQ(out.str(),
            "t_s,mean_rms_mm,p95_rms_mm,X1_mm,X2_mm,Y2_mm\n"
            "0,20,30,10,20,30\n"
            "2,2,3,1,2,3\n");
}

}  // namespace
}  // namespace pbvs
