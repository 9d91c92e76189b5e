// The hardware-in-the-loop tests of what the driver accepts: a second publisher of commands, the
// Section 5 runs, and the parameters each node refuses (the fixture: hil_fixture.h).
#include <walker_ros_utils/param_table_checks.h>

#include <sstream>

// The driver's table is walker_driver's (its source tree: the table is not installed API).
#include "../../../walker_driver/src/ros/driver_params.h"
#include "../../src/ros/emulator_params.h"
#include "hil_fixture.h"

namespace walker_driver_hil {
// A second publisher of walker/hip_torque beside the controller: `torque_nm` at 1 kHz from a
// thread of its own between start() and stop().
class ForeignPublisher {
 public:
  explicit ForeignPublisher(double torque_nm)
      : torque_nm_(torque_nm),
        pub_(nh_.advertise<walker_msgs::HipTorque>("walker/hip_torque", 100)) {}
  ~ForeignPublisher() { stop(); }
  ForeignPublisher(const ForeignPublisher&) = delete;
  ForeignPublisher& operator=(const ForeignPublisher&) = delete;

  std::uint32_t subscribers() const { return pub_.getNumSubscribers(); }
  double torqueNm() const { return torque_nm_; }
  bool running() const { return running_; }
  std::uint64_t published() const { return published_; }

  void start() {
    running_ = true;
    thread_ = std::thread([this] {
      walker_msgs::HipTorque m;
      m.torque_nm = torque_nm_;
      auto next = std::chrono::steady_clock::now();
      while (running_ && ros::ok()) {
        m.header.stamp = ros::Time::now();  // in the window: only the source gate rejects it
        pub_.publish(m);
        ++published_;
        next += std::chrono::milliseconds(1);  // 1 kHz pacing, not a synchronisation
        std::this_thread::sleep_until(next);
      }
    });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

 private:
  const double torque_nm_;
  ros::NodeHandle nh_;
  ros::Publisher pub_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> published_{0};
  std::thread thread_;
};

// The largest torques beside a ForeignPublisher, guarded by the observer's mutex: of the
// controller's commands, and of the device (the ground truth) while the foreign publisher runs.
struct TorqueMaxima {
  double controller_nm = 0.0;
  double applied_nm = 0.0;
  std::uint64_t truths = 0;  // ground-truth samples while the foreign publisher runs
};

// From now on, the observer's command and ground-truth callbacks update `maxima`.
void watchTorques(Observer& obs, const ForeignPublisher& foreign, TorqueMaxima* maxima) {
  std::lock_guard<std::mutex> lock(obs.m);
  obs.on_command = [&foreign, maxima](const walker_msgs::HipTorque& c, double) {
    if (c.torque_nm != foreign.torqueNm())
      maxima->controller_nm = std::max(maxima->controller_nm, std::fabs(c.torque_nm));
  };
  obs.on_truth = [&foreign, maxima](const walker_msgs::WalkerState& t) {
    if (!foreign.running()) return;
    maxima->applied_nm = std::max(maxima->applied_nm, std::fabs(t.hip_torque_nm));
    ++maxima->truths;
  };
}

void unwatchTorques(Observer& obs) {
  std::lock_guard<std::mutex> lock(obs.m);
  obs.on_command = nullptr;
  obs.on_truth = nullptr;
}

std::uint64_t commandsSoFar(Observer& obs) {
  std::lock_guard<std::mutex> lock(obs.m);
  return obs.commands;
}

// The figures of TEST_F(Hil, SecondPublisher): the log and the test's result XML. Call with obs.m
// held.
void reportSecondPublisher(Observer& obs, const ForeignPublisher& foreign,
                           const TorqueMaxima& maxima) {
  ROS_INFO(
      "hil: second publisher: %llu commands of %.0f N m; the device's torque at most %.3f N m, "
      "the controller's commands at most %.3f N m (%llu ground-truth samples); driver: %s",
      static_cast<unsigned long long>(foreign.published()), foreign.torqueNm(), maxima.applied_nm,
      maxima.controller_nm, static_cast<unsigned long long>(maxima.truths),
      obs.describe(kDriver, "safety").c_str());
  testing::Test::RecordProperty("max_applied_torque_mnm",
                                static_cast<int>(std::lround(maxima.applied_nm * 1e3)));
  testing::Test::RecordProperty("max_controller_torque_mnm",
                                static_cast<int>(std::lround(maxima.controller_nm * 1e3)));
}

// A second publisher of walker/hip_torque at 1 kHz with 40 N m beside the controller: the driver
// connects only to the controller (command_source), so the device's current never reflects it;
// the diagnostics name the second publisher as ignored (it is never connected, nothing of it is
// read: walker_ros_utils/guarded_subscriber.h).
TEST_F(Hil, SecondPublisher) {
  waitEnabled();
  walk(2, 30.0);
  constexpr double kForeignNm = 40.0;
  const std::string self = ros::this_node::getName();
  ForeignPublisher foreign(kForeignNm);
  // Subscribed by this node's own observer only: the driver does not connect to it.
  ASSERT_TRUE(obs_.waitFor(10.0, [&] { return foreign.subscribers() >= 1; }))
      << "the observer does not subscribe to this node's commands";
  TorqueMaxima maxima;  // from now on the controller's commands; the device's beside `foreign`
  const ScopeExit unwatch([this] { unwatchTorques(obs_); });
  watchTorques(obs_, foreign, &maxima);
  // The device's torque is compared with the controller's commands from 0.1 s before the second
  // publisher starts (the torque applied at its start answers commands sent just before).
  const std::uint64_t commands0 = commandsSoFar(obs_);
  ASSERT_TRUE(obs_.waitFor(5.0, [&] { return obs_.commands >= commands0 + 100; }))
      << "the controller does not publish";
  foreign.start();
  walk(3, 30.0);  // the walk goes on beside it
  const bool reported = obs_.waitFor(5.0, [&] {
    return obs_.value(kDriver, "safety", "ignored command publishers (not connected)") == self &&
           obs_.messageHas(kDriver, "safety", "ignoring " + self);
  });
  EXPECT_EQ(foreign.subscribers(), 1u) << "the driver connected to the second publisher";
  foreign.stop();
  std::lock_guard<std::mutex> lock(obs_.m);
  reportSecondPublisher(obs_, foreign, maxima);
  EXPECT_TRUE(reported) << obs_.describe(kDriver, "safety");
  ASSERT_GT(maxima.truths, 200u);
  ASSERT_LT(maxima.controller_nm, 8.0);  // below the driver's 9 N m clamp: the test can tell
  EXPECT_LE(maxima.applied_nm, maxima.controller_nm + 0.01)
      << "the device applied the second publisher's torque";
  EXPECT_GE(obs_.number(kDriver, "safety", "command publishers"), 2.0);
  EXPECT_EQ(obs_.number(kDriver, "safety", "commands rejected: foreign source"), 0.0);
  EXPECT_EQ(obs_.status(kDriver, "safety")->level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(obs_.value(kDriver, "safety", "state"), "enabled");
}

// The mean gait of the last `n` steps (n even: as many of each leg), recorded as test properties.
struct MeanGait {
  double period_s = 0.0;  // two steps
  double step_m = 0.0;
  double speed_mps = 0.0;
};

MeanGait meanOfLastSteps(const Observer& obs, std::size_t n, const char* what) {
  MeanGait g;
  double duration = 0.0;
  for (std::size_t i = obs.steps.size() - n; i < obs.steps.size(); ++i) {
    g.step_m += obs.steps[i].step_length_m / static_cast<double>(n);
    duration += obs.steps[i].step_duration_s / static_cast<double>(n);
  }
  g.period_s = 2.0 * duration;
  g.speed_mps = g.step_m / duration;
  ROS_INFO(
      "hil: %s: %d steps; period %.3f s, step %.3f m, speed %.3f m/s (paper: 1.9 s, 0.28 m, "
      "0.29 m/s)",
      what, obs.heel_strikes, g.period_s, g.step_m, g.speed_mps);
  ::testing::Test::RecordProperty("period_ms", static_cast<int>(std::lround(g.period_s * 1e3)));
  ::testing::Test::RecordProperty("step_length_mm", static_cast<int>(std::lround(g.step_m * 1e3)));
  ::testing::Test::RecordProperty("speed_mm_per_s",
                                  static_cast<int>(std::lround(g.speed_mps * 1e3)));
  return g;
}

// Section 5 in emulation (docs/reproduction.md): the robot of walker.urdf (knee offsets 2 deg),
// heel-strike factor 0.94, 0.8 deg slope, the eq.-(10) estimate. At k = 3 (Section 5.2's "near
// 3.0") it walks; the mean of the last 10 steps (5 of each leg) against the paper's 1.9 s,
// 0.28 m, 0.29 m/s.
TEST_F(Hil, Section5Walks) {
  waitEnabled();
  walk(30, 100.0);
  std::lock_guard<std::mutex> lock(obs_.m);
  const MeanGait g = meanOfLastSteps(obs_, 10, "Section 5 in emulation");
  // The two gaits seen (docs/reproduction.md): 1.75 s / 0.253 m and 1.72 s / 0.227 m.
  EXPECT_GT(g.period_s, 1.6);
  EXPECT_LT(g.period_s, 1.9);
  EXPECT_GT(g.step_m, 0.20);
  EXPECT_LT(g.step_m, 0.30);
}

// Section 5.3's experiment with the identified robot (walker_identified.urdf, its rotor 2e-5 kg
// m^2, the knee thresholds 0.006 / 0.003 rad; docs/reproduction.md, "Section 5.3's experiment,
// fitted"): at k = 7 on 0.8 deg with 0.94 it walks; the last 10 of 40 steps against the gait of
// walker_section5_core (period 1.710 s, step 0.253 m, 0.295 m/s) and of the analysis (1.703 s,
// 0.258 m, 0.303 m/s): within 3 % of the period, 0.015 m of the step and 0.02 m/s.
TEST_F(Hil, IdentifiedWalksAtK7) {
  waitEnabled();
  walk(40, 120.0);
  std::lock_guard<std::mutex> lock(obs_.m);
  const MeanGait g = meanOfLastSteps(obs_, 10, "identified robot at k = 7");
  EXPECT_NEAR(g.period_s, 1.71, 0.05);
  EXPECT_NEAR(g.step_m, 0.255, 0.015);
  EXPECT_NEAR(g.speed_mps, 0.30, 0.02);
}

// At Section 5.3's experimental gain k = 7 the emulated robot does not walk: it falls within a
// few steps (the reproduction's finding, docs/reproduction.md).
TEST_F(Hil, Section5AtK7Falls) {
  waitEnabled();
  ASSERT_TRUE(obs_.waitFor(40.0, [this] { return obs_.failures > 0 || obs_.heel_strikes >= 20; }));
  std::lock_guard<std::mutex> lock(obs_.m);
  ROS_INFO("hil: Section 5 at k = 7: %s after %d heel strikes", obs_.failure.c_str(),
           obs_.heel_strikes);
  EXPECT_EQ(obs_.failures, 1);
  EXPECT_LT(obs_.heel_strikes, 20);
}

// Runs `exe args...` with the test's master; returns the exit status and the output.
int runNode(const std::string& exe, const std::vector<std::string>& args, std::string* output) {
  return walker_ros_utils::runCapturing(exe, args, output, 20.0);
}

using walker_ros_utils::siblingExecutable;

// The driver node is walker_driver's: in its package's directory beside this one's
// (devel/lib/walker_driver/, this test in devel/lib/walker_emulator/).
constexpr const char* kDriverNode = "../walker_driver/walker_driver_node";

// Fail-fast parameters: every bad parameter is named with its resolved name and allowed range,
// and the node exits with 1 instead of limping on.
TEST(HilParameters, BadParametersStopTheNodesWithTheirNames) {
  std::string out;
  const int code =
      runNode(siblingExecutable(kDriverNode),
              {"__name:=bad_driver", "_max_torque:=-1.0", "_baud:=12345", "_heartbeat_period:=0.05",
               "_command_timeout:=.nan", "_command_source:=5", "_max_command_stamp_age:=0"},
              &out);
  EXPECT_EQ(code, 1) << out;
  for (const char* name : {"/bad_driver/max_torque", "/bad_driver/baud",
                           "/bad_driver/heartbeat_period", "/bad_driver/command_timeout"}) {
    EXPECT_NE(out.find(name), std::string::npos) << name << " not named in:\n" << out;
  }
  EXPECT_NE(out.find("/bad_driver/command_source must be a node name"), std::string::npos) << out;
  EXPECT_NE(out.find("/bad_driver/max_command_stamp_age = 0 is out of range"), std::string::npos)
      << out;
  EXPECT_NE(out.find("allowed (0, 0.01] s"), std::string::npos) << out;
  EXPECT_NE(out.find("921600"), std::string::npos) << out;  // the supported rates are listed

  out.clear();
  const int emulator_code = runNode(siblingExecutable("walker_emulator"),
                                    {"__name:=bad_emulator", "_corrupt_byte_rate:=0.9",
                                     "_state_rate:=50", "_initial_stance:=left"},
                                    &out);
  EXPECT_EQ(emulator_code, 1) << out;
  for (const char* name : {"/bad_emulator/corrupt_byte_rate", "/bad_emulator/state_rate",
                           "/bad_emulator/initial_stance"}) {
    EXPECT_NE(out.find(name), std::string::npos) << name << " not named in:\n" << out;
  }
}

// A robot_description with a hostile number: the node exits with 1 after one FATAL line that names
// the parameter, the link or joint and the value. The old emulator said only "state has non-finite
// entries" of the inertia and the thigh, and took the mass; the old driver took the stopper.
TEST(HilParameters, HostileUrdfNumbersStopTheNodesNamingTheLinkAndTheValue) {
  const struct {
    const char *exe, *description, *expected;
  } cases[] = {
      {"walker_emulator", "/hostile_inertia_description",
       "link 'inner_thigh': inertia ixx 1e+300 kg m^2 is out of range: allowed [-100000, 100000] "
       "kg m^2"},
      {"walker_emulator", "/hostile_thigh_description",
       "link 'inner_thigh': length 1e+200 m is out of range: allowed [0.0001, 10] m"},
      {"walker_emulator", "/hostile_mass_description",
       "link 'inner_thigh': mass 1e-300 kg is out of range: allowed [0.001, 1000] kg"},
      {"walker_emulator", "/hostile_stopper_description",
       "joint 'inner_knee': <limit lower> (the knee stopper, -phi_off) -0.49 rad is out of range"},
      {kDriverNode, "/hostile_stopper_description",
       "joint 'inner_knee' has lower limit -0.49 rad; the knee stopper must be in [-0.349066, 0] "
       "rad"},
  };
  for (const auto& c : cases) {
    std::string out;
    const int code = runNode(
        siblingExecutable(c.exe),
        {"__name:=hostile_urdf", std::string("_robot_description_param:=") + c.description}, &out);
    EXPECT_EQ(code, 1) << c.exe << " " << c.description << ":\n" << out;
    size_t fatal_lines = 0;
    std::string fatal;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);)
      if (line.find("FATAL") != std::string::npos) {
        ++fatal_lines;
        fatal = line;
      }
    EXPECT_EQ(fatal_lines, 1u) << c.exe << " " << c.description << ":\n" << out;
    EXPECT_NE(fatal.find(std::string("parameter ") + c.description +
                         " is not a usable walker URDF: " + c.expected),
              std::string::npos)
        << c.exe << " " << c.description << ":\n"
        << out;
  }
}

// Every entry of the two nodes' parameter tables is read through the checker with the table's
// range: a bad value for each at once, and the node names each one, with its full name and range.
void expectEveryBadValueRefused(const std::string& exe, const std::string& node,
                                const walker_ros_utils::ParamTable& table,
                                const std::set<std::string>& skip) {
  EXPECT_EQ(walker_ros_utils::whyBadValuesNotRefused(exe, node, table, skip, 20.0), "");
}

TEST(HilParameters, EveryTableEntryIsRefusedOutOfItsRange) {
  // command_source (a name or a list) has its own reading and message (the test above).
  expectEveryBadValueRefused(kDriverNode, "/table_driver", walker_driver::driverParams(),
                             {"command_source"});
  expectEveryBadValueRefused("walker_emulator", "/table_emulator",
                             walker_emulator::emulatorParams(), {});
}

}  // namespace walker_driver_hil
