#include "estimator_node/feature_mapping.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

TargetLayout Layout() { return TargetLayout({1, 2, 3, 4, 5}, 5, 1, 4); }

ImageFeature Feature(int label, double u, double v, bool found = true) {
  ImageFeature feature;
  feature.label = label;
  feature.uv = Vector2(u, v);
  feature.found = found;
  return feature;
}

TEST(FeatureLabelMapTest, MapsLabelsToTheLayoutOrder) {
  const FeatureLabelMap map(Layout());
  EXPECT_EQ(map.num_points(), 5);
  const MappedFeatures mapped = map.Map(
      {Feature(5, 50, 55), Feature(2, 20, 22), Feature(4, 40, 44, false), Feature(1, 10, 11)});
  ASSERT_EQ(mapped.uv_px.cols(), 5);
  EXPECT_EQ(mapped.found, (std::vector<bool>{true, true, false, false, true}));
  EXPECT_EQ(mapped.uv_px.col(0), Vector2(10, 11));
  EXPECT_EQ(mapped.uv_px.col(1), Vector2(20, 22));
  EXPECT_EQ(mapped.uv_px.col(3), Vector2(0, 0));  // not found: zero
  EXPECT_EQ(mapped.uv_px.col(4), Vector2(50, 55));
  EXPECT_EQ(mapped.num_found, 3);
  EXPECT_EQ(mapped.num_unknown, 0);
}

TEST(FeatureLabelMapTest, UnknownRepeatedAndNonFiniteFeatures) {
  const FeatureLabelMap map(Layout());
  const MappedFeatures mapped = map.Map({Feature(7, 1, 1), Feature(3, 30, 33), Feature(3, 99, 99),
                                         Feature(-1, 0, 0), Feature(2, std::nan(""), 1.0)});
  EXPECT_EQ(mapped.num_unknown, 2);
  EXPECT_EQ(mapped.num_duplicate, 1);
  EXPECT_EQ(mapped.num_found, 1);
  EXPECT_TRUE(mapped.found[2]);
  EXPECT_EQ(mapped.uv_px.col(2), Vector2(30, 33));  // the first of the repeats
  EXPECT_FALSE(mapped.found[1]);                    // NaN: not found
  EXPECT_TRUE(mapped.uv_px.allFinite());
  const MappedFeatures empty = map.Map({});
  EXPECT_EQ(empty.num_found, 0);
  EXPECT_EQ(empty.found.size(), 5u);
}

}  // namespace
}  // namespace pbvs
