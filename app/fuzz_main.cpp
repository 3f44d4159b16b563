// pbvs_fuzz: hostile messages for the fault suite (lib/bus/message_fuzzer.h). Live, it
// publishes --count mutations per channel at --rate Hz per channel on the bus; with --into
// it copies a recorded log, inserting --count mutations per channel spread over it, for the
// offline tools. --one-packet sends each kind of mutation once per channel instead (the
// one-packet crash cases). Mutations that keep the layout (NaN, infinities, absurd stamps)
// are sealed with the run's key from $PBVS_BUS_KEY_FILE if it is set (--no-seal: never).

#include <chrono>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "lcm_bridge/channels.h"
#include "bus/log_reader.h"
#include "bus/message_fuzzer.h"
#include "runtime/process.h"

namespace {

constexpr const char* kName = "pbvs_fuzz";
constexpr const char* kUsage =
    R"(usage: pbvs_fuzz [--channels LIST] [--count N] [--rate HZ] [--seed S] [--one-packet]
                 [--no-seal] [--lcm-url URL]
       pbvs_fuzz --into IN.lcmlog --out OUT.lcmlog [--channels LIST] [--count N] [--seed S]

  --channels LIST  comma-separated channels, or 'all' (default: every channel a pbvs process
                   subscribes to: ROBOT_COMMAND, ROBOT_STATUS, SIM_ROBOT_TRUTH, CAMERA_IMAGE,
                   IMAGE_FEATURES, FEATURE_PREDICTION, TARGET_POSE, TARGET_MODEL)
  --count N        mutations per channel (default 10000)
  --rate HZ        per channel, live (default 200)
  --seed S         of the mutations (default 1)
  --one-packet     each kind of mutation once per channel, 20 ms apart, then exit
  --no-seal        never give a mutation a valid MAC, even with $PBVS_BUS_KEY_FILE set
  --into, --out    copy a log with the mutations inserted (offline; stamps follow the log)
)";

std::vector<std::string> DefaultChannels() {
  return {pbvs::kRobotCommandChannel,  pbvs::kRobotStatusChannel,   pbvs::kSimRobotTruthChannel,
          pbvs::kCameraImageChannel,   pbvs::kImageFeaturesChannel, pbvs::kFeaturePredictionChannel,
          pbvs::kTargetPoseChannel,    pbvs::kTargetModelChannel};
}

std::vector<std::string> ParseChannels(const std::string& text) {
  if (text.empty()) return DefaultChannels();
  if (text == "all") return pbvs::FuzzableChannels();
  std::vector<std::string> channels;
  std::stringstream in(text);
  std::string channel;
  pbvs::MessageSigner probe(std::nullopt, kName, 1);
  while (std::getline(in, channel, ',')) {
    pbvs::MakeWireTemplate(channel, 0, &probe);  // throws naming a channel it does not know
    channels.push_back(channel);
  }
  if (channels.empty()) {
    throw pbvs::CommandLineError("--channels: expected a comma-separated list, received ''");
  }
  return channels;
}

// Counts by kind, for the summary line.
class Tally {
 public:
  void Add(const pbvs::FuzzedMessage& m) {
    ++by_kind_[pbvs::ToString(m.kind)];
    if (m.sealed) ++sealed_;
    ++total_;
  }
  std::string Describe() const {
    std::ostringstream out;
    out << total_ << " messages (" << sealed_ << " sealed):";
    for (const auto& [kind, n] : by_kind_) out << " " << kind << " " << n;
    return out.str();
  }
  int64_t total() const { return total_; }

 private:
  std::map<std::string, int64_t> by_kind_;
  int64_t total_ = 0;
  int64_t sealed_ = 0;
};

int IntoLog(const pbvs::CommandLine& cli, const std::vector<std::string>& channels, int count,
            pbvs::MessageFuzzer* fuzzer) {
  if (!cli.Has("out")) throw pbvs::CommandLineError("--into needs --out OUT.lcmlog");
  const std::string in_path = cli.Get("into", "");
  // First pass: the log's time span, so the mutations spread over all of it.
  int64_t first = 0, last = 0, events = 0;
  {
    pbvs::LogReader reader(in_path);
    pbvs::LogRecord record;
    while (reader.Next(&record)) {
      if (events++ == 0) first = record.timestamp;
      last = record.timestamp;
    }
  }
  if (events == 0) throw std::runtime_error(in_path + ": expected a log with events, received none");
  pbvs::LogReader reader(in_path);
  pbvs::LogWriter writer(cli.Get("out", ""));
  pbvs::MessageSigner signer(std::nullopt, std::string(kName) + " pid " + std::to_string(getpid()),
                             pbvs::RandomStreamId());
  const int64_t step = std::max<int64_t>(1, (last - first) / std::max(1, count));
  int64_t next = first;
  int inserted_rounds = 0;
  Tally tally;
  pbvs::LogRecord record;
  while (reader.Next(&record)) {
    while (inserted_rounds < count && next <= record.timestamp) {
      for (const std::string& channel : channels) {
        const pbvs::WireTemplate valid = pbvs::MakeWireTemplate(channel, next, &signer);
        const pbvs::FuzzedMessage m = fuzzer->Next(valid);
        writer.Write(channel, m.bytes.data(), m.bytes.size(), next);
        tally.Add(m);
      }
      ++inserted_rounds;
      next += step;
    }
    writer.Write(record.channel, record.data.data(), record.data.size(), record.timestamp);
  }
  std::cerr << kName << ": copied " << events << " events of " << in_path << ", inserted "
            << tally.Describe() << "\n";
  if (!reader.Problems().empty()) std::cerr << kName << ": input: " << reader.Problems() << "\n";
  return 0;
}

int Live(const pbvs::CommandLine& cli, const std::vector<std::string>& channels, int count,
         pbvs::MessageFuzzer* fuzzer) {
  const int rate = cli.GetInt("rate", 200, 1);
  lcm::LCM lcm(pbvs::ResolveLcmUrl(cli));
  if (!lcm.good()) throw std::runtime_error("cannot open LCM");
  pbvs::MessageSigner signer(std::nullopt, std::string(kName) + " pid " + std::to_string(getpid()),
                             pbvs::RandomStreamId());
  const bool one_packet = cli.Has("one-packet");
  const int rounds = one_packet ? pbvs::kNumFuzzKinds : count;
  const int64_t period_us = one_packet ? 20000 : 1000000 / rate;
  std::cerr << kName << ": " << rounds << " mutations on each of " << channels.size()
            << " channels, one round every " << period_us / 1000.0 << " ms\n";
  Tally tally;
  int64_t next = pbvs::MonotonicUtime();
  int64_t last_report = next;
  for (int round = 0; round < rounds && !pbvs::ShutdownRequested(); ++round) {
    for (const std::string& channel : channels) {
      const pbvs::WireTemplate valid = pbvs::MakeWireTemplate(channel, pbvs::NowUtime(), &signer);
      const pbvs::FuzzedMessage m = one_packet
                                        ? fuzzer->Make(static_cast<pbvs::FuzzKind>(round), valid)
                                        : fuzzer->Next(valid);
      lcm.publish(channel, m.bytes.data(), static_cast<unsigned>(m.bytes.size()));
      tally.Add(m);
      if (one_packet) std::cerr << kName << ": " << channel << ": " << m.what << "\n";
    }
    next += period_us;
    const int64_t now = pbvs::MonotonicUtime();
    if (now - last_report > 5000000) {
      std::cerr << kName << ": round " << round + 1 << " of " << rounds << "\n";
      last_report = now;
    }
    if (next > now) std::this_thread::sleep_for(std::chrono::microseconds(next - now));
  }
  std::cerr << kName << ": sent " << tally.Describe() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const pbvs::ProcessSpec spec{
      kName, kUsage, {"channels", "count", "rate", "seed", "into", "out"}, {"one-packet", "no-seal"}, ""};
  return pbvs::RunProcess(spec, argc, argv, [](const pbvs::CommandLine& cli, const std::string&) {
    const std::vector<std::string> channels = ParseChannels(cli.Get("channels", ""));
    const int count = cli.GetInt("count", 10000, 1);
    const int seed = cli.GetInt("seed", 1, 0);
    std::string why;
    std::optional<pbvs::BusKey> key =
        cli.Has("no-seal") ? std::nullopt : pbvs::LoadBusKeyFromEnvironment(&why);
    std::cerr << kName << ": "
              << (key ? "sealing the non-finite and absurd-stamp mutations with the run's key"
                      : "no mutation sealed (" + (why.empty() ? std::string("--no-seal") : why) + ")")
              << "\n";
    pbvs::MessageFuzzer fuzzer(static_cast<uint64_t>(seed), key);
    if (cli.Has("into")) return IntoLog(cli, channels, count, &fuzzer);
    return Live(cli, channels, count, &fuzzer);
  });
}
