// pbvs_send_image: publishes test CAMERA_IMAGE messages: a flat grey image, or with
// --bad-size one whose byte count does not match width x height (for the tracker's
// bad-input test). Sends --count messages at --rate Hz.

#include <chrono>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <thread>

#include <unistd.h>

#include "bus/bus_key.h"
#include "bus/message_auth.h"
#include "pbvs/image_t.hpp"
#include "runtime/process.h"
#include "lcm_bridge/channels.h"

namespace {

constexpr const char* kUsage =
    R"(usage: pbvs_send_image [--lcm-url URL] [--count N] [--rate HZ] [--bad-size]

Publishes N (default 3) 640x480 GRAY8 CAMERA_IMAGE messages at HZ (default 10); with
--bad-size each carries 100 bytes fewer than width x height. Signed with the run's bus key
from $PBVS_BUS_KEY_FILE if it is set.
)";

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{"pbvs_send_image", kUsage, {"count", "rate"}, {"bad-size"}, ""};
  return pbvs::RunProcess(spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string&) {
    const int count = cli.GetInt("count", 3, 1);
    const int rate = cli.GetInt("rate", 10, 1);
    lcm::LCM lcm(pbvs::ResolveLcmUrl(cli));
    if (!lcm.good()) throw std::runtime_error("cannot open LCM");
    std::string why;
    pbvs::MessageSigner signer(pbvs::LoadBusKeyFromEnvironment(&why),
                               "pbvs_send_image pid " + std::to_string(getpid()),
                               pbvs::RandomStreamId());
    pbvs::image_t image{};
    image.width = 640;
    image.height = 480;
    image.row_stride = 640;
    image.pixel_format = pbvs::image_t::PIXEL_FORMAT_GRAY8;
    image.size = 640 * 480 - (cli.Has("bad-size") ? 100 : 0);
    image.data.assign(static_cast<size_t>(image.size), 200);
    for (int i = 0; i < count && !pbvs::ShutdownRequested(); ++i) {
      image.utime = pbvs::NowUtime();
      image.seq = i;
      const std::vector<uint8_t> bytes = signer.Encode(pbvs::kCameraImageChannel, image);
      lcm.publish(pbvs::kCameraImageChannel, bytes.data(), static_cast<unsigned>(bytes.size()));
      std::this_thread::sleep_for(std::chrono::milliseconds(1000 / rate));
    }
    std::cerr << "pbvs_send_image: sent " << count << (cli.Has("bad-size") ? " malformed" : "")
              << " images\n";
    return 0;
  });
}
