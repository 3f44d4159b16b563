#include "camera_driver/source_spec.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "test_support/test_checks.h"

namespace pbvs {
namespace {

using test::ExpectThrowWithMessage;

TEST(SourceSpecTest, EveryKindParsesAndSaysWhetherItIsLive) {
  EXPECT_EQ(ParseSourceSpec("v4l2:/dev/video0").kind, SourceKind::kV4l2);
  EXPECT_EQ(ParseSourceSpec("v4l2:/dev/video0").where, "/dev/video0");
  EXPECT_EQ(ParseSourceSpec("dc1394:0x00b09d01009b329c").kind, SourceKind::kDc1394);
  // The pipeline keeps its own colons and spaces.
  const SourceSpec gst = ParseSourceSpec("gstreamer:videotestsrc ! video/x-raw,format=GRAY8 ! appsink");
  EXPECT_EQ(gst.kind, SourceKind::kGStreamer);
  EXPECT_EQ(gst.where, "videotestsrc ! video/x-raw,format=GRAY8 ! appsink");
  EXPECT_EQ(ParseSourceSpec("file:run.avi").kind, SourceKind::kFile);
  EXPECT_EQ(ParseSourceSpec("folder:frames/").kind, SourceKind::kFolder);
  EXPECT_TRUE(ParseSourceSpec("v4l2:/dev/video0").live());
  EXPECT_TRUE(gst.live());
  EXPECT_FALSE(ParseSourceSpec("file:run.avi").live());
  EXPECT_FALSE(ParseSourceSpec("folder:frames").live());
  EXPECT_STREQ(ToString(SourceKind::kFolder), "folder");
}

TEST(SourceSpecTest, BadSpecsSayWhatWasExpected) {
  ExpectThrowWithMessage<std::invalid_argument>([] { ParseSourceSpec("/dev/video0"); },
                                                {"expected KIND:WHERE", "received '/dev/video0'"});
  ExpectThrowWithMessage<std::invalid_argument>([] { ParseSourceSpec("usb:0"); },
                                                {"v4l2, dc1394, gstreamer, file, folder",
                                                 "received the kind 'usb'"});
  ExpectThrowWithMessage<std::invalid_argument>([] { ParseSourceSpec("folder:"); },
                                                {"received nothing after 'folder:'"});
  ExpectThrowWithMessage<std::invalid_argument>([] { ParseSourceSpec(":x"); },
                                                {"received ':x'"});
}

}  // namespace
}  // namespace pbvs
