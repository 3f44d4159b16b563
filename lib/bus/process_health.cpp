#include "bus/process_health.h"

#include "lcm_bridge/field_checks.h"

#include <algorithm>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

std::string Bounded(const std::string& text, int max_bytes) {
  return LcmText(text, static_cast<std::size_t>(std::max(0, max_bytes)));
}

void NonNegative(const std::string& where, int64_t value) {
  if (value < 0) {
    throw std::invalid_argument("process_health_t." + where + ": expected >= 0, received " +
                                std::to_string(value));
  }
}

}  // namespace

process_health_t ToLcm(const ProcessHealth& health, int max_string_bytes) {
  process_health_t message{};
  message.utime = health.utime;
  message.process = Bounded(health.process, max_string_bytes);
  message.pid = health.pid;
  message.uptime = std::isfinite(health.uptime_s) ? health.uptime_s : 0.0;
  message.note = Bounded(health.note, max_string_bytes);
  // At most the receivers' limit of inputs, so the message always passes CheckWire.
  const std::size_t inputs =
      std::min(health.inputs.size(), static_cast<std::size_t>(WireLimits().max_health_inputs));
  message.num_inputs = static_cast<int32_t>(inputs);
  for (std::size_t i = 0; i < inputs; ++i) {
    const auto& [channel, c] = health.inputs[i];
    bus_input_t input{};
    input.channel = Bounded(channel, max_string_bytes);
    input.accepted = c.accepted;
    input.malformed = c.malformed;
    input.unauthenticated = c.unauthenticated;
    input.replayed = c.replayed;
    input.foreign = c.foreign;
    input.out_of_window = c.out_of_window;
    input.invalid = c.invalid;
    input.last_accepted_utime = c.last_accepted_utime;
    input.stream_source = Bounded(c.stream_source, max_string_bytes);
    input.last_refusal = Bounded(c.last_refusal, max_string_bytes);
    message.inputs.push_back(input);
  }
  return message;
}

ProcessHealth FromLcm(const process_health_t& message) {
  NonNegative("utime", message.utime);
  NonNegative("num_inputs", message.num_inputs);
  if (static_cast<std::size_t>(message.num_inputs) != message.inputs.size()) {
    throw std::invalid_argument("process_health_t.inputs: expected num_inputs entries");
  }
  if (!std::isfinite(message.uptime) || message.uptime < 0.0) {
    throw std::invalid_argument("process_health_t.uptime: expected a finite time >= 0 s");
  }
  ProcessHealth health;
  health.utime = message.utime;
  health.process = message.process;
  health.pid = message.pid;
  health.uptime_s = message.uptime;
  health.note = message.note;
  for (const bus_input_t& input : message.inputs) {
    BusInputCounters c;
    c.accepted = input.accepted;
    c.malformed = input.malformed;
    c.unauthenticated = input.unauthenticated;
    c.replayed = input.replayed;
    c.foreign = input.foreign;
    c.out_of_window = input.out_of_window;
    c.invalid = input.invalid;
    c.last_accepted_utime = input.last_accepted_utime;
    for (const int64_t count : {c.accepted, c.malformed, c.unauthenticated, c.replayed,
                                c.foreign, c.out_of_window, c.invalid, c.last_accepted_utime}) {
      NonNegative("inputs." + input.channel, count);
    }
    c.stream_source = input.stream_source;
    c.last_refusal = input.last_refusal;
    health.inputs.emplace_back(input.channel, c);
  }
  return health;
}

HealthReporter::HealthReporter(std::string process, int pid, double period_s,
                               int64_t start_utime)
    : process_(std::move(process)),
      pid_(pid),
      period_utime_(static_cast<int64_t>(std::llround(period_s * 1e6))),
      start_utime_(start_utime),
      next_utime_(start_utime) {
  if (!(period_s > 0.0)) {
    throw std::invalid_argument("HealthReporter: period_s: expected > 0, received " +
                                std::to_string(period_s));
  }
}

ProcessHealth HealthReporter::Report(const BusGate& gate, const std::string& note,
                                     int64_t now_utime) {
  ProcessHealth health;
  health.utime = now_utime;
  health.process = process_;
  health.pid = pid_;
  health.uptime_s = std::max(0.0, static_cast<double>(now_utime - start_utime_) * 1e-6);
  health.note = note;
  for (const auto& [channel, counters] : gate.inputs()) health.inputs.emplace_back(channel, counters);
  // Catch up without a burst after a stall: the next report one period from now.
  next_utime_ = std::max(next_utime_ + period_utime_, now_utime + period_utime_ / 2);
  return health;
}

std::string DescribeRefusals(const ProcessHealth& health) {
  std::ostringstream out;
  for (const auto& [channel, c] : health.inputs) {
    if (c.refused() == 0) continue;
    if (out.tellp() > 0) out << "; ";
    out << channel << " " << c.accepted << " accepted, " << c.refused() << " refused (";
    bool first = true;
    auto part = [&](int64_t n, const char* what) {
      if (n == 0) return;
      out << (first ? "" : ", ") << n << " " << what;
      first = false;
    };
    part(c.malformed, "malformed");
    part(c.unauthenticated, "unauthenticated");
    part(c.replayed, "replayed");
    part(c.foreign, "foreign");
    part(c.out_of_window, "out of window");
    part(c.invalid, "invalid");
    out << "): " << c.last_refusal;
  }
  return out.str();
}

namespace {
constexpr const char* kMissedImagesPhrase = " images published and never received";
}  // namespace

std::string MissedImagesNote(int64_t missed) {
  return std::to_string(missed) + kMissedImagesPhrase;
}

int64_t MissedImagesFromNote(const std::string& note) {
  const size_t phrase = note.find(kMissedImagesPhrase);
  if (phrase == std::string::npos) return 0;
  size_t begin = phrase;
  while (begin > 0 && note[begin - 1] >= '0' && note[begin - 1] <= '9') --begin;
  // At most 18 digits: the count fits int64_t whatever the note says.
  if (begin == phrase || phrase - begin > 18) return 0;
  return std::stoll(note.substr(begin, phrase - begin));
}

}  // namespace pbvs
