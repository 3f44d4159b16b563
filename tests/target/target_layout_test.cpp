#include "target/target_layout.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support/paper_target.h"
#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;
using test::PaperLayout;
using test::PaperModelVector;
using test::PaperPointsO;

TEST(TargetLayoutTest, PaperLayoutHasNineFreeCoordinatesInEquation15Order) {
  const TargetLayout layout = PaperLayout();
  EXPECT_EQ(layout.num_points(), 5);
  EXPECT_EQ(layout.num_free(), 9);
  EXPECT_EQ(layout.origin_label(), 5);
  EXPECT_EQ(layout.axis_label(), 1);
  EXPECT_EQ(layout.plane_label(), 4);
  EXPECT_EQ(layout.origin_index(), 4);
  EXPECT_EQ(layout.axis_index(), 0);
  EXPECT_EQ(layout.plane_index(), 3);
  // Rows of [X1 Y1 Z1 X2 ... Z5]: X1; X2 Y2 Z2; X3 Y3 Z3; X4 Y4.
  EXPECT_EQ(layout.free_rows(), (std::vector<int>{0, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(layout.CoordinateNames(), (std::vector<std::string>{"X1", "X2", "Y2", "Z2", "X3",
                                                                "Y3", "Z3", "X4", "Y4"}));
}

TEST(TargetLayoutTest, ModelVectorRoundTripsThePapersPoints) {
  const TargetLayout layout = PaperLayout();
  const Eigen::VectorXd beta = layout.ModelVectorFromPoints(PaperPointsO());
  EXPECT_EQ(beta, PaperModelVector());
  EXPECT_EQ(layout.PointsFromModelVector(beta), PaperPointsO());
}

TEST(TargetLayoutTest, PointsFromModelVectorZeroesTheFixedCoordinates) {
  const TargetLayout layout = PaperLayout();
  const Eigen::Matrix3Xd points = layout.PointsFromModelVector(Eigen::VectorXd::Ones(9));
  Eigen::Matrix3Xd expected(3, 5);
  expected << 1, 1, 1, 1, 0,  //
      0, 1, 1, 1, 0,          //
      0, 1, 1, 0, 0;
  EXPECT_EQ(points, expected);
}

TEST(TargetLayoutTest, LabelsNeedNotBeSortedOrContiguous) {
  const TargetLayout layout({12, 7, 30, 4}, 30, 4, 12);
  EXPECT_EQ(layout.IndexOfLabel(30), 2);
  EXPECT_EQ(layout.IndexOfLabel(5), -1);
  EXPECT_EQ(layout.origin_index(), 2);
  EXPECT_EQ(layout.axis_index(), 3);
  EXPECT_EQ(layout.plane_index(), 0);
  // 12 (plane): X Y; 7: X Y Z; 30 (origin): none; 4 (axis): X.
  EXPECT_EQ(layout.CoordinateNames(),
            (std::vector<std::string>{"X12", "Y12", "X7", "Y7", "Z7", "X4"}));
}

TEST(TargetLayoutTest, ThreePointLayoutHasThreeFreeCoordinates) {
  const TargetLayout layout({1, 2, 3}, 1, 2, 3);
  EXPECT_EQ(layout.num_free(), 3);
  EXPECT_EQ(layout.CoordinateNames(), (std::vector<std::string>{"X2", "X3", "Y3"}));
  Eigen::VectorXd beta(3);
  beta << 0.1, 0.04, 0.07;
  Eigen::Matrix3Xd expected(3, 3);
  expected << 0, 0.1, 0.04,  //
      0, 0, 0.07,            //
      0, 0, 0;
  EXPECT_EQ(layout.PointsFromModelVector(beta), expected);
  EXPECT_EQ(layout.ModelVectorFromPoints(expected), beta);
}

TEST(TargetLayoutTest, SixPointLayoutHasTwelveFreeCoordinates) {
  const TargetLayout layout({1, 2, 3, 4, 5, 6}, 6, 1, 4);
  EXPECT_EQ(layout.num_free(), 12);
  EXPECT_EQ(layout.CoordinateNames(),
            (std::vector<std::string>{"X1", "X2", "Y2", "Z2", "X3", "Y3", "Z3", "X4", "Y4",
                                      "X5", "Y5", "Z5"}));
  Eigen::VectorXd beta = Eigen::VectorXd::LinSpaced(12, 1.0, 12.0);
  EXPECT_EQ(layout.ModelVectorFromPoints(layout.PointsFromModelVector(beta)), beta);
}

TEST(TargetLayoutTest, FewerThanThreeFeaturesThrow) {
  ExpectThrowWithMessage<std::invalid_argument>(
      [] { TargetLayout({1, 2}, 1, 2, 2); }, {"expected at least 3 features", "received 2"});
}

TEST(TargetLayoutTest, DuplicateLabelsThrow) {
  ExpectThrowWithMessage<std::invalid_argument>([] { TargetLayout({1, 2, 2, 4}, 1, 2, 4); },
                                                {"distinct feature labels", "duplicate"});
}

TEST(TargetLayoutTest, UnknownFrameLabelThrows) {
  ExpectThrowWithMessage<std::invalid_argument>([] { TargetLayout({1, 2, 3}, 1, 2, 9); },
                                                {"plane", "expected one of", "received 9"});
  ExpectThrowWithMessage<std::invalid_argument>([] { TargetLayout({1, 2, 3}, 0, 2, 3); },
                                                {"origin", "received 0"});
}

TEST(TargetLayoutTest, RepeatedFrameFeatureThrows) {
  ExpectThrowWithMessage<std::invalid_argument>([] { TargetLayout({1, 2, 3}, 1, 2, 1); },
                                                {"three distinct frame features"});
}

TEST(TargetLayoutTest, WrongSizesThrow) {
  const TargetLayout layout = PaperLayout();
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { layout.PointsFromModelVector(Eigen::VectorXd::Zero(8)); },
      {"expected 9", "received 8"});
  ExpectThrowWithMessage<std::invalid_argument>(
      [&] { layout.ModelVectorFromPoints(Eigen::Matrix3Xd::Zero(3, 4)); },
      {"expected 5", "received 4"});
}

}  // namespace
}  // namespace pbvs
