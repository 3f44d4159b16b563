// Writes one message of every project LCM type into an LCM log (channel = type name,
// utime = 1000 + index), for the Java types-jar test (decode_log_test.sh).

#include <iostream>

#include <lcm/lcm-cpp.hpp>

#include "lcm_bridge/lcm_codec.h"
#include "pbvs/image_features_t.hpp"
#include "pbvs/image_t.hpp"
#include "pbvs/process_health_t.hpp"
#include "pbvs/robot_command_t.hpp"
#include "pbvs/robot_status_t.hpp"
#include "pbvs/servo_status_t.hpp"
#include "pbvs/sim_robot_truth_t.hpp"
#include "pbvs/sim_truth_t.hpp"
#include "pbvs/target_model_t.hpp"
#include "pbvs/target_pose_t.hpp"

namespace {

int64_t g_index = 0;

template <typename Message>
void Write(lcm::LogFile* log, Message message) {
  message.utime = 1000 + g_index++;
  const std::vector<uint8_t> bytes = pbvs::EncodeLcm(message);
  lcm::LogEvent event;
  event.eventnum = g_index;
  event.timestamp = message.utime;
  event.channel = Message::getTypeName();
  event.datalen = static_cast<int32_t>(bytes.size());
  event.data = const_cast<uint8_t*>(bytes.data());
  log->writeEvent(&event);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: pbvs_write_sample_log OUT.lcmlog\n";
    return 2;
  }
  lcm::LogFile log(argv[1], "w");
  if (!log.good()) {
    std::cerr << "cannot write " << argv[1] << "\n";
    return 1;
  }
  pbvs::robot_status_t status{};
  status.num_joints = 2;
  status.position = status.velocity = status.commanded_position = {0.1, 0.2};
  Write(&log, status);
  pbvs::robot_command_t command{};
  command.num_joints = 2;
  command.position = command.velocity = {0.3, 0.4};
  Write(&log, command);
  pbvs::image_t image{};
  image.width = 2, image.height = 2, image.row_stride = 2, image.size = 4;
  image.data = {1, 2, 3, 4};
  Write(&log, image);
  pbvs::image_features_t features{};
  features.num_features = 1;
  features.features.resize(1);
  features.features[0].label = 7;
  Write(&log, features);
  Write(&log, pbvs::target_pose_t{});
  pbvs::process_health_t health{};
  health.num_inputs = 1;
  health.inputs.resize(1);
  health.inputs[0].channel = "ROBOT_STATUS";
  Write(&log, health);
  pbvs::target_model_t model{};
  model.num_features = 1;
  model.labels = {1};
  model.points_O = model.std_O = {{0.0, 0.0, 0.0}};
  Write(&log, model);
  Write(&log, pbvs::servo_status_t{});
  pbvs::sim_robot_truth_t truth{};
  truth.num_joints = 1;
  truth.position = {0.5};
  Write(&log, truth);
  pbvs::sim_truth_t sim_truth{};
  sim_truth.num_features = 1;
  sim_truth.labels = {1};
  sim_truth.points_O = {{0.0, 0.0, 0.0}};
  sim_truth.u = sim_truth.v = {1.0};
  sim_truth.visible = {true};
  Write(&log, sim_truth);
  std::cout << "wrote " << g_index << " messages\n";
  return 0;
}
