#include "robot_driver/arm_driver.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <sys/socket.h>
#include <unistd.h>

#include "robot/a255_test_arm.h"
#include "sim/robot/arm_emulator.h"
#include "robot_driver/arm_transport.h"
#include "runtime/process.h"
#include "test_support/config_test_support.h"

namespace pbvs {
namespace {

using test::Contains;

RobotSimOptions SimOptions() {
  RobotSimOptions options;
  options.robot.arm = test::MakeA255ArmOptions();
  options.robot.home_position = test::A255HomePosition();
  options.robot.encoder_resolution = 1e-4;
  return options;
}

ArmDriverOptions DriverOptions() {
  ArmDriverOptions options;
  options.contract.joints = test::MakeA255ArmOptions().joints;
  options.contract.limit_margin = 0.01;
  options.contract.max_acceleration = Eigen::VectorXd::Constant(5, 5.0);
  options.reply_timeout_s = 0.2;  // a loaded machine's thread switch, not a timing figure
  return options;
}

// The arm emulator on one end of a socket pair, served by a thread in real time; the
// driver's transport on the other end: the template's real transport and protocol.
class EmulatedArm {
 public:
  explicit EmulatedArm(bool answer = true) : emulator_(SimOptions()), answer_(answer) {
    int fds[2];
    EXPECT_EQ(socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds), 0);
    driver_side_ = std::make_unique<FdLineTransport>(fds[0], "socketpair");
    arm_side_ = std::make_unique<FdLineTransport>(fds[1], "arm side");
    thread_ = std::thread([this] { Serve(); });
  }
  ~EmulatedArm() {
    stop_ = true;
    thread_.join();
  }
  ArmTransport* transport() { return driver_side_.get(); }
  Eigen::VectorXd position() {
    std::lock_guard<std::mutex> lock(mutex_);
    return emulator_.position();
  }
  void SetFault(const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex_);
    emulator_.SetFault(reason);
  }

 private:
  void Serve() {
    int64_t last = MonotonicUtime();
    while (!stop_) {
      std::optional<std::string> line;
      try {
        line = arm_side_->ReadLine(1);
      } catch (const std::runtime_error&) {
        return;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      const int64_t now = MonotonicUtime();
      emulator_.Advance(1e-6 * static_cast<double>(now - last));
      last = now;
      if (line && answer_) arm_side_->WriteLine(emulator_.Handle(*line, NowUtime()));
    }
  }

  ArmEmulator emulator_;
  bool answer_;
  std::unique_ptr<FdLineTransport> driver_side_, arm_side_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

RobotCommand Command(const Eigen::VectorXd& q, int64_t utime) {
  RobotCommand command;
  command.utime = command.source_utime = utime;
  command.position = q;
  command.velocity = Eigen::VectorXd::Zero(q.size());
  return command;
}

TEST(ArmDriverTest, ReadsStampsAndMovesTheArmThroughTheProtocol) {
  EmulatedArm arm;
  ArmDriver driver(DriverOptions(), arm.transport(), [] { return NowUtime(); });
  EXPECT_TRUE(driver.last_reading().position.isApprox(test::A255HomePosition(), 1e-4));
  EXPECT_EQ(driver.mode(), RobotMode::kIdle);
  Eigen::VectorXd target = test::A255HomePosition();
  target[0] += 0.2;
  int64_t previous = driver.last_reading().utime;
  for (int k = 0; k < 100; ++k) {  // 1 s of 100 Hz polls, commands at 50 Hz
    const int64_t before = NowUtime();
    if (k % 2 == 0) {
      EXPECT_NE(driver.HandleCommand(Command(target, NowUtime()), NowUtime()).outcome,
                CommandOutcome::kRejected);
    }
    const std::optional<RobotStatus> status = driver.Poll();
    ASSERT_TRUE(status.has_value());
    // The stamp lies within the request's round trip, and stamps increase.
    EXPECT_GE(status->joints.utime, before);
    EXPECT_LE(status->joints.utime, NowUtime());
    EXPECT_GT(status->joints.utime, previous);
    previous = status->joints.utime;
    usleep(10000);
  }
  EXPECT_EQ(driver.mode(), RobotMode::kTracking);
  EXPECT_NEAR(arm.position()[0], target[0], 1e-9);
  EXPECT_NEAR(driver.last_reading().position[0], target[0], 1e-4);
  EXPECT_LT(driver.RoundTrip(), 0.2);
  // Silence: the timeout stops the arm through STOP.
  usleep(150000);
  driver.CheckTimeout();
  EXPECT_EQ(driver.mode(), RobotMode::kHolding);
}

TEST(ArmDriverTest, AnArmFaultIsReportedAndRefusesCommandsUntilItClears) {
  EmulatedArm arm;
  ArmDriver driver(DriverOptions(), arm.transport(), [] { return NowUtime(); });
  arm.SetFault("emergency stop pressed");
  const std::optional<RobotStatus> status = driver.Poll();
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->mode, RobotMode::kFault);
  EXPECT_TRUE(Contains(status->last_refusal, "emergency stop pressed"));
  EXPECT_EQ(driver.HandleCommand(Command(test::A255HomePosition(), NowUtime()), NowUtime()).outcome,
            CommandOutcome::kRejected);
  arm.SetFault("");
  ASSERT_TRUE(driver.Poll().has_value());
  EXPECT_EQ(driver.mode(), RobotMode::kIdle);  // no command accepted yet
}

TEST(ArmDriverTest, AnArmThatNeverAnswersIsAClearError) {
  EmulatedArm arm(/*answer=*/false);
  ArmDriverOptions options = DriverOptions();
  options.reply_timeout_s = 0.01;
  options.max_missed_replies = 2;
  EXPECT_TRUE(Contains(test::ErrorOf<std::runtime_error>([&] {
                         ArmDriver driver(options, arm.transport(), [] { return NowUtime(); });
                       }),
                       "did not answer READ with 5 joint angles in 2 tries"));
}

TEST(ArmTransportTest, SpecsAreCheckedAndAClosedPortIsNamed) {
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([] { OpenArmTransport("udp:x"); }),
                       "expected tcp:HOST:PORT or serial:DEVICE[:BAUD], received 'udp:x'"));
  EXPECT_TRUE(Contains(test::ErrorOf<std::invalid_argument>([] { OpenArmTransport("tcp:nohost"); }),
                       "expected tcp:HOST:PORT"));
  EXPECT_TRUE(Contains(
      test::ErrorOf<std::invalid_argument>([] { OpenArmTransport("serial:/dev/null:12345"); }),
      "expected one of 9600"));
  EXPECT_TRUE(Contains(
      test::ErrorOf<std::runtime_error>([] { OpenArmTransport("serial:/nonexistent/tty"); }),
      "cannot open '/nonexistent/tty'"));
  EXPECT_TRUE(Contains(test::ErrorOf<std::runtime_error>([] { OpenArmTransport("tcp:127.0.0.1:1"); }),
                       "cannot connect"));
}

TEST(ArmTransportTest, ALineBeyondTheLimitIsRefusedNotBuffered) {
  int fds[2];
  ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds), 0);
  FdLineTransport reader(fds[0], "socketpair");
  FdLineTransport writer(fds[1], "other end");
  writer.WriteLine("OK 1\r");
  EXPECT_EQ(reader.ReadLine(100), std::optional<std::string>("OK 1"));  // \r dropped
  EXPECT_EQ(reader.ReadLine(10), std::nullopt);
  const std::string flood(4000, 'x');  // no newline
  ASSERT_EQ(write(fds[1], flood.data(), flood.size()), static_cast<ssize_t>(flood.size()));
  EXPECT_TRUE(Contains(test::ErrorOf<std::runtime_error>([&] {
                         while (true) reader.ReadLine(100);
                       }),
                       "a line longer than 1024 bytes"));
}

}  // namespace
}  // namespace pbvs
