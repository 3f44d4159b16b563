#include "robot_driver/arm_protocol.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace pbvs {
namespace {

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// Words from `from` on, parsed as count finite numbers; false if any is not one.
bool Numbers(const std::vector<std::string>& words, std::size_t from, int count,
             Eigen::VectorXd* out) {
  out->resize(count);
  for (int i = 0; i < count; ++i) {
    const std::string& w = words[from + static_cast<std::size_t>(i)];
    char* end = nullptr;
    const double value = std::strtod(w.c_str(), &end);
    if (w.empty() || *end != '\0' || !std::isfinite(value)) return false;
    (*out)[i] = value;
  }
  return true;
}

std::string Joined(const Eigen::VectorXd& values) {
  std::string out;
  char number[32];
  for (int i = 0; i < values.size(); ++i) {
    std::snprintf(number, sizeof(number), " %.17g", values[i]);
    out += number;
  }
  return out;
}

// A line quoted for an error message, cut short.
std::string Quoted(const std::string& line) {
  return "'" + (line.size() > 120 ? line.substr(0, 120) + "..." : line) + "'";
}

std::string Rest(const std::string& line, std::size_t words_skipped) {
  std::istringstream in(line);
  std::string w;
  for (std::size_t k = 0; k < words_skipped; ++k) in >> w;
  std::string rest;
  std::getline(in >> std::ws, rest);
  return rest;
}

// A request or reply id: a whole number >= 0.
bool Id(const std::string& word, int64_t* id) {
  char* end = nullptr;
  const long long value = std::strtoll(word.c_str(), &end, 10);
  if (word.empty() || *end != '\0' || value < 0) return false;
  *id = value;
  return true;
}

}  // namespace

std::string FormatReadRequest(int64_t id) { return "READ " + std::to_string(id); }
std::string FormatStopRequest(int64_t id) { return "STOP " + std::to_string(id); }

std::string FormatMoveRequest(int64_t id, const Eigen::VectorXd& position,
                              const Eigen::VectorXd& velocity) {
  return "MOVE " + std::to_string(id) + Joined(position) + Joined(velocity);
}

int64_t ReplyId(const std::string& line) {
  const std::vector<std::string> w = Words(line);
  int64_t id = -1;
  if (w.size() < 2 || !Id(w[1], &id)) return -1;
  return id;
}

ArmState ParseStateReply(const std::string& line, int num_joints) {
  const std::vector<std::string> w = Words(line);
  ArmState state;
  if (w.size() >= 3 && w[0] == "STATE" && Id(w[1], &state.id) && w[2] == "FAULT") {
    state.fault = true;
    state.fault_reason = Rest(line, 3);
    if (state.fault_reason.empty()) state.fault_reason = "(the arm gave no reason)";
    return state;
  }
  if (w.size() == static_cast<std::size_t>(3 + num_joints) && w[0] == "STATE" &&
      Id(w[1], &state.id) && w[2] == "OK" && Numbers(w, 3, num_joints, &state.position)) {
    return state;
  }
  throw std::runtime_error("arm reply to READ: expected 'STATE <id> OK' and " +
                           std::to_string(num_joints) +
                           " finite angles (rad) or 'STATE <id> FAULT <reason>', received " +
                           Quoted(line));
}

void ParseAck(const std::string& line) {
  const std::vector<std::string> w = Words(line);
  int64_t id = 0;
  if (w.size() == 2 && w[0] == "OK" && Id(w[1], &id)) return;
  if (w.size() >= 2 && w[0] == "ERR" && Id(w[1], &id)) {
    throw std::runtime_error("the arm refused: " + Rest(line, 2));
  }
  throw std::runtime_error("arm reply: expected 'OK <id>' or 'ERR <id> <reason>', received " +
                           Quoted(line));
}

ArmRequest ParseRequest(const std::string& line, int num_joints) {
  const std::vector<std::string> w = Words(line);
  ArmRequest request;
  if (w.size() < 2 || !Id(w[1], &request.id)) {
    throw std::invalid_argument("expected READ, MOVE or STOP and a request id, received " +
                                Quoted(line));
  }
  if (w.size() == 2 && w[0] == "READ") return request;
  if (w.size() == 2 && w[0] == "STOP") {
    request.kind = ArmRequestKind::kStop;
    return request;
  }
  if (w[0] == "MOVE") {
    request.kind = ArmRequestKind::kMove;
    if (w.size() == static_cast<std::size_t>(2 + 2 * num_joints) &&
        Numbers(w, 2, num_joints, &request.position) &&
        Numbers(w, 2 + static_cast<std::size_t>(num_joints), num_joints, &request.velocity)) {
      return request;
    }
    throw std::invalid_argument("MOVE: expected an id, " + std::to_string(num_joints) +
                                " angles and " + std::to_string(num_joints) +
                                " speeds, all finite, received " + Quoted(line));
  }
  throw std::invalid_argument("expected READ, MOVE or STOP, received " + Quoted(line));
}

std::string FormatStateReply(const ArmState& state) {
  const std::string id = std::to_string(state.id);
  if (state.fault) return "STATE " + id + " FAULT " + state.fault_reason;
  return "STATE " + id + " OK" + Joined(state.position);
}

std::string FormatAck(int64_t id, const std::string& error) {
  return error.empty() ? "OK " + std::to_string(id) : "ERR " + std::to_string(id) + " " + error;
}

}  // namespace pbvs
