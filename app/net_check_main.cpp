// pbvs_net_check: the start-up checks of the network LCM multicast needs on this host (the
// multicast route, ttl and interface for several hosts, a receive buffer for the images),
// printed as warnings that name the fix. Logic in lib/runtime/network_check.h; this reads
// /proc. sim/launch.sh runs it at start.

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "config/camera_config.h"
#include "runtime/network_check.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_net_check";
constexpr const char* kUsage = R"(usage: pbvs_net_check [options]

Checks what LCM multicast needs on this host and prints a warning, with its fix, for each
problem: no route for the multicast group; for several hosts, ttl=0 or a route by lo; a
receive buffer that holds fewer than 4 camera images. Prints "network: ok" when all is well.

options:
  --lcm-url URL      the URL to check (default: $LCM_DEFAULT_URL, else LCM's default)
  --images           this host receives CAMERA_IMAGE (the tracker, the viewer, a logger)
  --camera FILE      camera.yaml, for the image size (default: config/camera.yaml)
  --several-hosts    the run is spread over several hosts
  --strict           exit 1 if there is a warning
  --help             this text
)";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int64_t ReadNumber(const std::string& path) {
  std::ifstream in(path);
  int64_t value = 0;
  in >> value;
  return value;
}

int Run(const pbvs::CommandLine& cli, const std::string&) {
  const pbvs::LcmUrlParts url = pbvs::ParseLcmUrl(pbvs::ResolveLcmUrl(cli));
  pbvs::NetworkFacts facts;
  facts.routes = pbvs::ParseProcNetRoute(ReadFile("/proc/net/route"));
  facts.rmem_max = ReadNumber("/proc/sys/net/core/rmem_max");
  facts.rmem_default = ReadNumber("/proc/sys/net/core/rmem_default");
  pbvs::NetworkNeeds needs;
  needs.images = cli.Has("images");
  needs.several_hosts = cli.Has("several-hosts");
  if (needs.images) {
    const std::string camera = cli.Get("camera", pbvs::DefaultConfigPath("camera.yaml"));
    const pbvs::CameraIntrinsics intrinsics = pbvs::LoadCameraConfig(camera).intrinsics;
    needs.image_bytes = static_cast<int64_t>(intrinsics.width) * intrinsics.height;
  }
  const std::vector<std::string> warnings = pbvs::NetworkWarnings(url, facts, needs);
  for (const std::string& w : warnings) std::cerr << "network: WARNING: " << w << "\n";
  if (warnings.empty()) std::cerr << "network: ok (multicast " << url.group << ":" << url.port
                                  << " ttl=" << url.ttl << ")\n";
  return warnings.empty() || !cli.Has("strict") ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return pbvs::RunProcess(
      {kName, kUsage, {"camera"}, {"images", "several-hosts", "strict"}}, argc, argv, Run);
}
