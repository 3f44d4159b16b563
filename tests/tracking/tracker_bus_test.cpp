#include "tracking/tracker_bus.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "lcm_bridge/channels.h"
#include "lcm_bridge/image_translators.h"
#include "test_support/bus_test_support.h"
#include "tracking/dot_tracker.h"
#include "tracking/tracking_test_images.h"

namespace pbvs {
namespace {

// The real dot front-end behind the bus adapter, images of the paper's dots signed as the
// camera sim signs them, delivered at their exposure time.
class TrackerBusTest : public ::testing::Test {
 protected:
  TrackerBusTest()
      : tracker_(test::kLabels, test::kDiametersM, DotTrackerOptions()),
        endpoint_(test::TestEndpoint("pbvs_tracker")),
        log_(&log_text_, "pbvs_tracker: ", 0),
        bus_(&tracker_, &endpoint_, &log_, /*prediction_max_age_s=*/0.1) {}

  // The features published for image `seq` (none if it was refused).
  std::vector<BusEvent> Deliver(int64_t seq) {
    const GrayImage image = test::DotImage(test::PaperDots(), 0.0, 1, seq);
    const std::vector<uint8_t> bytes = camera_.Bytes(kCameraImageChannel, ToLcm(image));
    return test::OnChannel(bus_.OnMessage(kCameraImageChannel, bytes.data(), bytes.size(), image.utime),
                           kImageFeaturesChannel);
  }

  DotTracker tracker_;
  BusEndpoint endpoint_;
  std::ostringstream log_text_;
  RateLimitedLog log_;
  TrackerBus bus_;
  test::TestPublisher camera_{"pbvs_camera_sim", 5};
};

TEST_F(TrackerBusTest, ConsecutiveImagesMissNothing) {
  for (int64_t seq = 0; seq < 4; ++seq) EXPECT_EQ(Deliver(seq).size(), 1u) << "image " << seq;
  EXPECT_EQ(bus_.counters().missed_images, 0);
  EXPECT_EQ(log_text_.str().find("never received"), std::string::npos) << log_text_.str();
}

TEST_F(TrackerBusTest, CountsAndNamesTheImagesNeverReceived) {
  EXPECT_EQ(Deliver(0).size(), 1u);
  EXPECT_EQ(Deliver(1).size(), 1u);
  EXPECT_EQ(Deliver(4).size(), 1u);  // 2 and 3 lost on the way
  EXPECT_EQ(bus_.counters().missed_images, 2);
  EXPECT_NE(log_text_.str().find("never received 2 image(s) (seq 2..3)"), std::string::npos)
      << log_text_.str();
  EXPECT_EQ(Deliver(6).size(), 1u);
  EXPECT_EQ(bus_.counters().missed_images, 3);
}

}  // namespace
}  // namespace pbvs
