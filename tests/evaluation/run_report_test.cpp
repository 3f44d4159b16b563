#include "evaluation/run_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "test_support/json_parser.h"

namespace pbvs {
namespace {

// A run with two model messages, one pose, two servo samples and three latencies.
RunEvaluation SmallRun() {
  RunEvaluation r;
  r.coordinate_names = {"x1", "y1"};
  r.model_t = {1.0, 2.0};
  r.model_errors = {Eigen::Vector2d(0.004, 0.003), Eigen::Vector2d(0.0004, 0.0003)};
  r.model_rms = {0.0035355, 0.00035355};
  r.time_to_converge = 2.0;
  r.pose_t = {1.5};
  r.pose_errors = {(PoseVector() << 0.001, 0.002, 0.003, M_PI / 180.0, 0.0, 0.0).finished()};
  r.servo_t = {1.0, 2.0};
  r.servo_translation_error = {0.01, 0.0005};
  r.servo_rotation_error = {0.01, 0.001};
  r.servo_mode = {2, 3};
  r.servo_converged = r.controller_converged = true;
  r.servo_final_translation_error = 0.0005;
  r.servo_final_rotation_error = 0.001;
  r.time_to_controller_converged = 1.8;
  r.final_servo_mode = "CONVERGED";
  r.final_servo_reason = "NONE";
  r.final_servo_message = "within \"tolerance\"";
  r.latency_ms = {3.0, 1.0, 2.0};
  r.channels["CAMERA_IMAGE"] = {60, 0, 30.0, 1};
  r.target_models_seen = true;
  r.timeline.spans = {{"EXCITE", "MODEL", "model std 2 mm", 0.2, 1.0, 20},
                      {"HOLD", "POSE", "stale TARGET_POSE", 1.0, 1.25, 3},
                      {"CONVERGED", "NONE", "", 1.8, 2.0, 5}};
  r.timeline.holds = {r.timeline.spans[1]};
  r.timeline.hold_total_s = 0.25;
  r.timeline.time_to_converged_s = 1.8;
  r.timeline.model.updates = 12;
  r.timeline.model.skips_low_parallax = 2;
  r.timeline.model.last_skip_reason = "views too close";
  return r;
}

test::JsonValue ParseJson(const RunEvaluation& run) {
  std::ostringstream out;
  WriteRunJson(run, out);
  test::JsonValue value;
  std::string error;
  EXPECT_TRUE(test::JsonParser(out.str()).Parse(&value, &error)) << error << "\n" << out.str();
  return value;
}

TEST(RunReportTest, NearestRankPercentileFollowsTheRule) {
  EXPECT_TRUE(std::isnan(NearestRankPercentile({}, 0.5)));
  EXPECT_EQ(NearestRankPercentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_EQ(NearestRankPercentile({3.0, 1.0, 2.0}, 1.0), 3.0);
  EXPECT_EQ(NearestRankPercentile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.0);
  EXPECT_EQ(NearestRankPercentile({5.0}, 0.01), 5.0);
}

TEST(RunReportTest, JsonCarriesTheFiguresInMmAndDeg) {
  const test::JsonValue j = ParseJson(SmallRun());
  EXPECT_NEAR(j["model_rmse_mm"].number, 0.35355, 1e-9);
  EXPECT_NEAR(j["model_max_error_mm"].number, 0.4, 1e-9);
  EXPECT_NEAR(j["model_error_mm"]["y1"].number, 0.3, 1e-9);
  EXPECT_EQ(j["time_to_1mm_s"].number, 2.0);
  EXPECT_TRUE(j["servo_converged"].boolean);
  EXPECT_EQ(j["time_to_converged_s"].number, 1.8);
  EXPECT_EQ(j["final_message"].text, "within \"tolerance\"");
  EXPECT_NEAR(j["servo_final_error_mm"].number, 0.5, 1e-9);
  EXPECT_NEAR(j["servo_final_error_deg"].number, 0.001 * 180.0 / M_PI, 1e-9);
  EXPECT_EQ(j["latency_p50_ms"].number, 2.0);
  EXPECT_EQ(j["latency_max_ms"].number, 3.0);
  EXPECT_EQ(j["rate_hz"]["CAMERA_IMAGE"].number, 30.0);
  EXPECT_EQ(j["dropped"]["CAMERA_IMAGE"].number, 1.0);
}

TEST(RunReportTest, AFigureTheRunLacksIsNullNeverNaNOrZero) {
  RunEvaluation r;
  r.coordinate_names = {"x1"};  // names, but no model message
  const test::JsonValue j = ParseJson(r);
  for (const char* key : {"model_rmse_mm", "time_to_1mm_s", "time_to_converged_s",
                          "servo_final_error_mm", "latency_p50_ms", "exposure_latency_p99_ms"}) {
    EXPECT_TRUE(j.Has(key)) << key;
    EXPECT_TRUE(j[key].is_null()) << key;
  }
  EXPECT_TRUE(j["model_error_mm"].is_object());
  EXPECT_TRUE(j["model_error_mm"].keys.empty());
  EXPECT_FALSE(j["servo_converged"].boolean);
}

TEST(RunReportTest, SummaryHasTheTableAndTheConvergence) {
  std::ostringstream out;
  WriteRunSummary(SmallRun(), "run.lcmlog", {"out/model_error.png"}, out);
  const std::string text = out.str();
  for (const char* expected :
       {"## Run evaluation: run.lcmlog", "| x1 | y1 | RMS | max |", "| 0.400 | 0.300 | 0.354 | 0.400 |",
        "time to model RMS < 1 mm (and staying): 2.000000 s", "controller: CONVERGED at 1.800 s",
        "true final error 0.500 mm", "p50 2.000 ms", "| CAMERA_IMAGE | 60 | 0 | 30.0 | 1 |",
        "  out/model_error.png"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected << "\n" << text;
  }
}

std::string ReadFile(const std::filesystem::path& path);

TEST(RunReportTest, SummaryTellsTheStoryOfTheStatesHoldsAndModel) {
  std::ostringstream out;
  WriteRunSummary(SmallRun(), "run.lcmlog", {}, out);
  const std::string text = out.str();
  for (const char* expected :
       {"### Controller states (3 spans)", "| EXCITE | 0.200 | 1.000 | 0.800 | MODEL | model std 2 mm |",
        "time from start to CONVERGED: 1.800 s", "HOLDs: 1, 0.250 s in all",
        "| 1.000 | 0.250 | POSE | stale TARGET_POSE |",
        "model EKF: 12 updates, 0 model versions, 2 skips (0 feature missing, 2 low parallax, 0 "
        "degenerate); last skip: views too close"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected << "\n" << text;
  }
  const test::JsonValue j = ParseJson(SmallRun());
  EXPECT_DOUBLE_EQ(j["model_updates"].number, 12);
  EXPECT_DOUBLE_EQ(j["model_skips"]["low_parallax"].number, 2);
  EXPECT_DOUBLE_EQ(j["holds"].number, 1);
  ASSERT_EQ(j["states"].items.size(), 3u);
  EXPECT_EQ(j["states"].items[1].members.at("mode").text, "HOLD");
  EXPECT_DOUBLE_EQ(j["states"].items[1].members.at("duration_s").number, 0.25);
}

TEST(RunReportTest, ReportFilesHoldTheSummaryAndThePlots) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pbvs_run_report_files_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string png = (dir / "servo_error.png").string();
  std::ofstream(png, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << "data";
  const std::vector<std::string> files = WriteRunReportFiles(SmallRun(), "run.lcmlog", {png}, dir);
  ASSERT_EQ(files.size(), 2u);
  const std::string md = ReadFile(files[0]);
  const std::string html = ReadFile(files[1]);
  EXPECT_NE(md.find("![servo_error](servo_error.png)"), std::string::npos) << md;
  EXPECT_NE(md.find("time from start to CONVERGED: 1.800 s"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("<td>EXCITE</td>"), std::string::npos);
  std::filesystem::remove_all(dir);
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RunReportTest, SeriesGoToCsvWithTheirColumns) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pbvs_run_report_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  WriteRunSeries(SmallRun(), dir);
  EXPECT_EQ(ReadFile(dir / "model_error.csv"), "t_s,rms_mm,x1_mm,y1_mm\n1,3.5355,4,3\n2,0.35355,0.4,0.3\n");
  EXPECT_EQ(ReadFile(dir / "servo_error.csv"),
            "t_s,translation_mm,rotation_deg,mode\n1,10,0.572958,2\n2,0.5,0.0572958,3\n");
  EXPECT_EQ(ReadFile(dir / "latency.csv"), "latency_ms\n3\n1\n2\n");
  const std::string pose = ReadFile(dir / "pose_error.csv");
  EXPECT_EQ(pose, "t_s,x_mm,y_mm,z_mm,phi_deg,theta_deg,psi_deg\n1.5,1,2,3,1,0,0\n");
  std::filesystem::remove_all(dir);
}

TEST(RunReportTest, AnUnwritableDirectoryIsAnErrorNamingThePath) {
  try {
    WriteRunSeries(SmallRun(), "/proc/no_such_dir");
    ADD_FAILURE() << "wrote into /proc";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '/proc/no_such_dir/model_error.csv'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pbvs
