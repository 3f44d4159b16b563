#include "experiment/study_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

ExperimentResults TwoEstimatorResults(double dekf_error) {
  ExperimentResults r;
  r.scenario = "s";
  r.trials = 2;
  r.primary = "dekf";
  r.coordinate_names = {"X1"};
  r.crlb_std_all_images = Eigen::VectorXd::Constant(1, 0.001);
  MethodTrials dekf("dekf");
  dekf.model_errors = {Eigen::VectorXd::Constant(1, dekf_error),
                       Eigen::VectorXd::Constant(1, dekf_error)};
  dekf.diverged = {false, true};
  dekf.converged = {true, false};
  dekf.crlb_std_consumed = Eigen::VectorXd::Constant(1, 0.002);
  dekf.history_times = {0.0, 0.5};
  dekf.history_rmse = {0.01, dekf_error};
  MethodTrials ideal("ideal_model");
  ideal.has_model = false;
  ideal.diverged = {false, false};
  r.methods = {dekf, ideal};
  return r;
}

TEST(StudyReportTest, SummaryHasARowPerVariantAndThePrimarysRatios) {
  Study study;
  study.name = "s";
  study.variants.resize(2);
  study.variants[0].name = "first";
  study.variants[1].name = "second";
  std::ostringstream out;
  WriteStudySummary(study, {TwoEstimatorResults(0.003), TwoEstimatorResults(0.004)}, out);
  const std::string text = out.str();
  // The given-model filter has no model column; dekf's RMSE, divergence, ratios, converged.
  EXPECT_FALSE(Contains(text, "ideal_model"));
  EXPECT_TRUE(Contains(text, "| first | 2 | 3.000 [50] | 1.50 | 3.00 | 50 |")) << text;
  EXPECT_TRUE(Contains(text, "| second | 2 | 4.000 [50] | 2.00 | 4.00 | 50 |")) << text;
}

TEST(StudyReportTest, PlotIsWritten) {
  const test::TempDir dir;
  const std::string path = (dir.path() / "rmse.png").string();
  WriteModelRmsePlot(TwoEstimatorResults(0.003), path);
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  EXPECT_THROW(WriteModelRmsePlot(TwoEstimatorResults(0.003), "/nonexistent/dir/x.png"),
               std::runtime_error);
}

}  // namespace
}  // namespace pbvs
