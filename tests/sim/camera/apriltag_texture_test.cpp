#include "sim/camera/apriltag_texture.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

TEST(AprilTagTextureTest, Tag36h11HasAWhiteBorderAroundABlackSquare) {
  EXPECT_EQ(AprilTagBlackCells(), 8);
  EXPECT_EQ(AprilTagTotalCells(), 10);
  EXPECT_EQ(AprilTagFamilySize(), 587);
  EXPECT_DOUBLE_EQ(AprilTagQuadSize(0.008), 0.010);
  const GrayTexture texture = AprilTagTexture(3, 20, 230);
  ASSERT_EQ(texture.width, 10);
  ASSERT_EQ(texture.height, 10);
  EXPECT_TRUE(texture.nearest);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(texture.pixels[i], 230);             // top white border
    EXPECT_EQ(texture.pixels[90 + i], 230);        // bottom
    EXPECT_EQ(texture.pixels[10 * i], 230);        // left
    EXPECT_EQ(texture.pixels[10 * i + 9], 230);    // right
  }
  for (int i = 1; i < 9; ++i) {
    EXPECT_EQ(texture.pixels[10 + i], 20);         // black square's top row
    EXPECT_EQ(texture.pixels[10 * i + 1], 20);     // its left column
  }
  EXPECT_NE(AprilTagTexture(4, 20, 230).pixels, texture.pixels);
}

TEST(AprilTagTextureTest, RejectsIdsOutsideTheFamily) {
  EXPECT_THROW(AprilTagTexture(-1, 0, 255), std::invalid_argument);
  EXPECT_THROW(AprilTagTexture(587, 0, 255), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
