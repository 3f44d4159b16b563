#include "evaluation/run_evaluation.h"

#include <gtest/gtest.h>

#include <vector>

namespace pbvs {
namespace {

// A recording of images `recorded` and of the tracker's frames for images `tracked`.
BusLog Recording(const std::vector<int64_t>& recorded, const std::vector<int64_t>& tracked) {
  BusLog log;
  for (const int64_t seq : recorded) {
    ImageHeader image;
    image.seq = seq;
    image.utime = 1000000 + 33333 * seq;
    log.images.push_back(image);
  }
  for (const int64_t seq : tracked) {
    FeatureFrame frame;
    frame.image_seq = seq;
    frame.utime = 1000000 + 33333 * seq;
    log.features.push_back(frame);
  }
  log.channels["CAMERA_IMAGE"].count = static_cast<int64_t>(recorded.size());
  log.channels["IMAGE_FEATURES"].count = static_cast<int64_t>(tracked.size());
  return log;
}

TEST(RunEvaluationTest, ImagesMissingFromTheRecordingAreNotImagesTheLoopLost) {
  // The recorder missed images 2 and 5; the tracker saw every one.
  const RunEvaluation r = EvaluateRun(Recording({0, 1, 3, 4, 6, 7}, {0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(r.channels.at("CAMERA_IMAGE").dropped, 2);
  EXPECT_EQ(r.images_not_tracked, 0);
  EXPECT_EQ(r.channels.at("IMAGE_FEATURES").dropped, 0);
}

TEST(RunEvaluationTest, ImagesTheTrackerNeverProcessedAreLostByTheLoop) {
  // Image 3 recorded but never tracked, 5 neither recorded nor tracked; a repeated frame is
  // one image.
  const RunEvaluation r = EvaluateRun(Recording({0, 1, 2, 3, 4, 6, 7}, {0, 1, 2, 2, 4, 6, 7}));
  EXPECT_EQ(r.images_not_tracked, 2);
  EXPECT_EQ(r.channels.at("CAMERA_IMAGE").dropped, 1);
  EXPECT_EQ(r.channels.at("IMAGE_FEATURES").dropped, 1);
}

}  // namespace
}  // namespace pbvs
