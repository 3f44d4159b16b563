// pbvs_bus_key: creates a run's bus key file (32 random bytes as hex, mode 0600), the key
// every process of the run signs and checks its messages with (lib/bus/bus_key.h).
// sim/launch.sh runs it once per run; use it by hand to start processes outside the launcher:
//   pbvs_bus_key run/bus.key && export PBVS_BUS_KEY_FILE=run/bus.key

#include <iostream>

#include "bus/bus_key.h"
#include "runtime/process.h"

namespace {

constexpr const char* kUsage =
    R"(usage: pbvs_bus_key FILE

Writes a fresh random bus key to FILE (which must not exist), readable by its owner only.
Processes find it through $PBVS_BUS_KEY_FILE.
)";

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{"pbvs_bus_key", kUsage, {}, {}, "FILE"};
  return pbvs::RunProcess(spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string&) {
    if (cli.positional().size() != 1) {
      throw std::invalid_argument("expected one FILE, received " +
                                  std::to_string(cli.positional().size()) + " arguments");
    }
    pbvs::CreateBusKeyFile(cli.positional()[0]);
    std::cerr << "pbvs_bus_key: wrote " << cli.positional()[0] << " (mode 0600)\n";
    return 0;
  });
}
