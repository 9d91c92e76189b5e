// The whole hardware chain in one process without ROS or real time: EmulatedRobot (the core,
// encoders, motor) <- DeviceLogic (firmware) <- bytes -> DriverCore (host) <- the controller's
// law (walker_control's SelfExcitationLaw + GaitPhaseEstimator, eq. 10, as walker_control runs
// it). Checks what the rostests check in real time, fast and deterministically.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "walker_control/gait_estimator.h"
#include "walker_control/knee_stoppers.h"
#include "walker_control/self_excitation_law.h"
#include "walker_driver/driver_core.h"
#include "walker_emulator/device_logic.h"
#include "walker_emulator/emulated_robot.h"
#include "walker_sim/closed_loop.h"
#include "walker_sim/constants.h"
#include "walker_sim/urdf_loader.h"

namespace walker_emulator {
namespace {

using walker_driver::DriverConfig;
using walker_driver::DriverCore;
using walker_driver::DriverCounters;
using walker_driver::DriverState;
using walker_driver::JointSample;
using walker_driver::kHip;
using walker_driver::kInnerKnee;
using walker_driver::kOuterKnee;

struct ChainOptions {
  std::string urdf = "walker_uniform.urdf";
  double k = 5.0;  // the eq.-(10) gait of the uniform model is robust at 4.8 .. 5.0 (k = 6: its
                   // basin's edge)
  double duration_s = 30.0;
  double corrupt_byte_rate = 0.0;
  double controller_stops_at_s = -1.0;  // the controller goes silent then
  double slope_deg = 0.0;
  double heel_strike_factor = 1.0;
  double initial_step_length_m = 0.22;
  double initial_omega_ratio = 7.53;
  walker_sim::Leg initial_stance = walker_sim::Leg::kInner;
  bool estimate_gait = false;  // walker_control's GaitEstimator on the driver's samples
};

struct TrueHeelStrike {
  double t_s = 0.0, step_length_m = 0.0;
  walker_sim::Leg stance_before = walker_sim::Leg::kInner;
};

struct ChainResult {
  int heel_strikes = 0;
  bool fell = false;
  double zero_after_stop_s = -1.0;  // device current zero this long after the last command
  std::uint64_t host_rejected = 0;
  std::uint64_t device_rejected = 0;
  DriverState final_state = DriverState::kDisconnected;
  std::uint64_t command_timeouts = 0;
  std::uint64_t implausible_readings = 0;         // State frames the driver judged implausible
  std::vector<TrueHeelStrike> true_heel_strikes;  // the core's
  std::vector<walker_control::EstimatedGaitEvent> estimated;  // estimate_gait
  // estimate_gait: the hip's distance along the floor, the core's and the estimator's odometry,
  // at each sample the driver gives.
  std::vector<std::array<double, 3>> hip_paths;  // t, true, estimated
};

walker_sim::WalkerParameters chainWalker(const ChainOptions& o) {
  walker_sim::WalkerParameters p =
      walker_sim::loadWalkerFromUrdfFile(std::string(WALKER_URDF_DIR) + "/" + o.urdf);
  p.slope_rad = o.slope_deg * walker_sim::kRadPerDeg;
  p.heel_strike_velocity_factor = o.heel_strike_factor;
  return p;
}

EmulatedRobotOptions chainRobotOptions(const ChainOptions& o) {
  EmulatedRobotOptions ro;
  ro.initial_step_length_m = o.initial_step_length_m;
  ro.initial_omega_ratio = o.initial_omega_ratio;
  ro.initial_stance = o.initial_stance;
  return ro;
}

// The driver's plausibility limits: the URDF's joint limits, as the node reads them.
walker_control::JointPlausibility urdfPlausibility(const std::string& urdf_file) {
  std::ifstream in(std::string(WALKER_URDF_DIR) + "/" + urdf_file);
  std::stringstream text;
  text << in.rdbuf();
  walker_control::WalkerJointLimits limits;
  EXPECT_EQ(walker_control::jointLimitsFromUrdf(text.str(), &limits), "") << urdf_file;
  return walker_control::JointPlausibility(limits, walker_control::PlausibilityMargins{});
}

DriverConfig chainDriverConfig(const walker_sim::WalkerParameters& p, const ChainOptions& o) {
  DriverConfig dc;
  dc.auto_enable = true;
  dc.plausibility = urdfPlausibility(o.urdf);
  dc.calibration.pose_rad = {{0.0, -p.leg(walker_sim::Leg::kInner).knee_offset_rad,
                              -p.leg(walker_sim::Leg::kOuter).knee_offset_rad}};
  return dc;
}

walker_control::SelfExcitationConfig chainLawConfig(const ChainOptions& o) {
  walker_control::SelfExcitationConfig lc;
  lc.gain_nm_per_rad = o.k;
  lc.theta3_source = walker_control::Theta3Source::kEstimate;
  return lc;
}

std::string urdfText(const std::string& urdf_file) {
  std::ifstream in(std::string(WALKER_URDF_DIR) + "/" + urdf_file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The estimator as walker_gait_estimator runs it: the knees' locked readings the URDF's stoppers.
std::unique_ptr<walker_control::GaitEstimator> chainGaitEstimator(const ChainOptions& o) {
  if (!o.estimate_gait) return nullptr;
  const std::string urdf = urdfText(o.urdf);
  walker_control::GaitEstimatorOptions eo;
  EXPECT_EQ(walker_control::kneeStoppersFromUrdf(urdf, &eo.locked.inner_rad, &eo.locked.outer_rad),
            "");
  return std::make_unique<walker_control::GaitEstimator>(
      eo, walker_control::FootPositions::fromUrdf(urdf));
}

walker_control::PhaseEstimatorConfig chainPhaseConfig(const DriverConfig& dc) {
  walker_control::PhaseEstimatorConfig pc;
  pc.inner_stopper_rad = dc.calibration.pose_rad[kInnerKnee];
  pc.outer_stopper_rad = dc.calibration.pose_rad[kOuterKnee];
  return pc;
}

// The chain, stepped on a 1 ms tick: the robot and the device, the State frame to the driver, the
// controller's answer (0.3 ms later) and the driver's timer wake-ups every 0.25 ms.
class Chain {
 public:
  explicit Chain(const ChainOptions& o)
      : o_(o),
        p_(chainWalker(o)),
        robot_(p_, chainRobotOptions(o)),
        dc_(chainDriverConfig(p_, o)),
        driver_(dc_),
        law_(chainLawConfig(o)),
        phase_(chainPhaseConfig(dc_)),
        gait_(chainGaitEstimator(o)) {}

  ChainResult run() {
    robot_.simulator().onEvent([this](const walker_sim::GaitEventRecord& e) {
      if (e.type == walker_sim::EventType::kHeelStrike) {
        ++r_.heel_strikes;
        r_.true_heel_strikes.push_back({e.time_s, e.step_length_m, e.stance});
      }
    });
    driver_.onPortOpened(0.0);
    const double tick = 0.001;
    for (int i = 1; i * tick <= o_.duration_s; ++i) {
      if (!step(i * tick)) break;
    }
    r_.host_rejected = driver_.linkStats().rejected();
    r_.device_rejected = device_.rxStats().rejected();
    r_.final_state = driver_.state();
    r_.command_timeouts = driver_.counters().command_timeouts;
    const DriverCounters& c = driver_.counters();
    r_.implausible_readings = c.implausible_count_jumps + c.implausible_angles +
                              c.implausible_rates + c.implausible_currents;
    return r_;
  }

 private:
  // One tick at time t; false once the robot has fallen.
  bool step(double t) {
    robot_.advanceTo(t, device_.appliedCurrentMa());
    device_.tick(static_cast<std::uint32_t>(t * 1e6));
    if (controller_dead_ && r_.zero_after_stop_s < 0.0 && device_.appliedCurrentMa() == 0) {
      r_.zero_after_stop_s = t - last_command_s_;
    }
    JointSample js;
    const bool got = deviceToHost(t, &js);
    // The controller dies right after a non-zero command (a kill mid-swing).
    if (o_.controller_stops_at_s >= 0.0 && t >= o_.controller_stops_at_s && last_torque_ != 0.0) {
      controller_dead_ = true;
    }
    const bool controller_alive = !controller_dead_;
    if (got && controller_alive) {
      answer(js, t + 0.0003);  // the controller answers 0.3 ms later
    } else {
      hostToDevice(t);
    }
    for (int sub = 1; sub < 4; ++sub) hostToDevice(t + sub * 0.00025);  // timer wake-ups
    if (robot_.fallen()) {
      r_.fell = true;
      std::printf("fell at %.3f s after %d heel strikes: %s\n", t, r_.heel_strikes,
                  walker_sim::eventName(robot_.simulator().stopReason()));
      return false;
    }
    return true;
  }

  // The device's State frame of time t through the (corrupting) link into the driver; whether
  // it gave a joint sample (*js).
  bool deviceToHost(double t, JointSample* js) {
    const std::uint32_t us = static_cast<std::uint32_t>(t * 1e6);
    const std::size_t n =
        device_.makeState(us, robot_.sample(device_.appliedCurrentMa(), t), buf_, sizeof(buf_));
    corrupt(buf_, n);
    bool got = false;
    driver_.onBytes(buf_, n, t, [&](const JointSample& s) {
      got = true;
      *js = s;
    });
    if (got && gait_) {
      const auto& q = js->position_rad;
      const auto& v = js->velocity_radps;
      gait_->add(js->host_time_s, {q[kHip], q[kInnerKnee], q[kOuterKnee]},
                 {v[kHip], v[kInnerKnee], v[kOuterKnee]}, &r_.estimated);
      // The core's hip: the paper's floor x points backward, stance_foot_m forward.
      const walker_sim::HybridState& x = robot_.state();
      const double true_hip_m =
          x.stance_foot_m - robot_.model().hipPosition(x.stance, x.theta_rad).x();
      r_.hip_paths.push_back({js->host_time_s, true_hip_m, gait_->estimate().hip_x_m});
    }
    return got;
  }

  // The controller's law on the sample; its command reaches the driver at time t.
  void answer(const JointSample& js, double t) {
    walker_control::JointAngles q;
    q.hip_rad = js.position_rad[kHip];
    q.inner_knee_rad = js.position_rad[kInnerKnee];
    q.outer_knee_rad = js.position_rad[kOuterKnee];
    phase_.update(q);
    const double torque = law_.hipMotorTorque(q, phase_.swingLeg(), phase_.swingKneeFree(), 0.0);
    driver_.onCommand(torque, t);
    last_command_s_ = t;
    last_torque_ = torque;
    hostToDevice(t);
  }

  // The driver's output at time t to the device, the device's acks back.
  void hostToDevice(double t) {
    const std::size_t n = driver_.poll(t, buf_, sizeof(buf_));
    corrupt(buf_, n);
    device_.onBytes(buf_, n, static_cast<std::uint32_t>(t * 1e6));
    std::uint8_t acks[DeviceLogic::kAckQueue * protocol::kMaxWireFrameSize + 1];
    const std::size_t k = device_.takeAcks(acks, sizeof(acks));
    corrupt(acks, k);
    driver_.onBytes(acks, k, t, [](const JointSample&) {});
  }

  void corrupt(std::uint8_t* d, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (u_(rng_) < o_.corrupt_byte_rate) d[i] ^= static_cast<std::uint8_t>(1 + rng_() % 255);
    }
  }

  const ChainOptions& o_;
  walker_sim::WalkerParameters p_;
  EmulatedRobot robot_;
  DeviceLogic device_;
  DriverConfig dc_;
  DriverCore driver_;
  walker_control::SelfExcitationLaw law_;
  walker_control::GaitPhaseEstimator phase_;
  std::unique_ptr<walker_control::GaitEstimator> gait_;
  std::mt19937 rng_{3};
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  ChainResult r_;
  double last_command_s_ = -1.0;
  double last_torque_ = 0.0;
  bool controller_dead_ = false;
  std::uint8_t buf_[4 * protocol::kMaxWireFrameSize];
};

ChainResult runChain(const ChainOptions& o) { return Chain(o).run(); }

// The emulated model's drive train is the walker's: the rotor (at the motor) reflected through
// the gear (n^2 J_r at the hip), the gear, the friction's rate scale; the defaults add nothing.
// The motor's torque and its encoder turn through the same gear.
TEST(EmulatedRobot, TheModelGetsTheRotorThroughTheGear) {
  walker_sim::WalkerParameters p =
      walker_sim::loadWalkerFromUrdfFile(std::string(WALKER_URDF_DIR) + "/walker.urdf");
  const EmulatedRobot plain(p, EmulatedRobotOptions());
  EXPECT_EQ(plain.model().parameters().reflectedRotorInertia(), 0.0);
  EXPECT_EQ(plain.model().parameters().hip_friction_rate_scale_radps, 0.01);
  const double plain_torque_nm = plain.hipTorqueForCurrent(1000);
  p.rotor_inertia_kgm2 = 2e-5;
  p.hip_gear_ratio = 12.0;
  p.hip_friction_rate_scale_radps = 0.05;
  const EmulatedRobot robot(p, EmulatedRobotOptions());
  const walker_sim::WalkerParameters& m = robot.model().parameters();
  EXPECT_DOUBLE_EQ(m.hip_gear_ratio, 12.0);
  EXPECT_DOUBLE_EQ(m.reflectedRotorInertia(), 12.0 * 12.0 * 2e-5);
  EXPECT_DOUBLE_EQ(m.hip_friction_rate_scale_radps, 0.05);
  // A relative hip rate of 1 rad/s (theta2' - theta1') stores 1/2 n^2 J_r in the rotor.
  EXPECT_DOUBLE_EQ(robot.model().rotorKineticEnergy(walker_sim::Vector3(0.0, 1.0, 0.0)),
                   0.5 * 144.0 * 2e-5);
  // 1 A at the motor is 12/10 of the default gear's hip torque.
  EXPECT_DOUBLE_EQ(robot.hipTorqueForCurrent(1000), plain_torque_nm * 12.0 / 10.0);
}

// ~reset carries the walker back (reset_duration): its encoders move to the start's counts at
// rates the driver accepts, where a reset at once makes a count jump (a broken encoder's fault).
TEST(EmulatedRobot, AResetCarriesTheWalkerBackWithoutACountJump) {
  const walker_sim::WalkerParameters p =
      walker_sim::loadWalkerFromUrdfFile(std::string(WALKER_URDF_DIR) + "/walker_uniform.urdf");
  const walker_control::JointPlausibility check = urdfPlausibility("walker_uniform.urdf");
  EmulatedRobot robot(p, EmulatedRobotOptions());
  const DeviceSample start = robot.sample(0, 0.0);
  robot.advanceTo(2.0, 0);  // unpowered: it falls and lies there
  ASSERT_TRUE(robot.fallen());
  const double rad_per_count[3] = {2 * protocol::kPi / 1e5, 2 * protocol::kPi / 4000,
                                   2 * protocol::kPi / 4000};
  auto jump = [&](const DeviceSample& a, const DeviceSample& b, double dt_s) {
    const std::int32_t d[3] = {b.motor_counts - a.motor_counts,
                               b.inner_knee_counts - a.inner_knee_counts,
                               b.outer_knee_counts - a.outer_knee_counts};
    walker_control::PlausibilityFinding f;
    for (int j = 0; j < 3 && !f.found(); ++j) f = check.step(j, d[j] * rad_per_count[j], dt_s);
    return f;
  };
  DeviceSample previous = robot.sample(0, 2.0);
  EXPECT_TRUE(jump(previous, start, 0.001).found()) << "a reset at once is a count jump";
  robot.carryBack(2.0, 0.5);
  for (int i = 1; i <= 600; ++i) {
    const double t = 2.0 + i * 0.001;
    robot.advanceTo(t, 0);  // nothing integrates while carried
    const DeviceSample now = robot.sample(0, t);
    const walker_control::PlausibilityFinding f = jump(previous, now, 0.001);
    ASSERT_FALSE(f.found()) << "at " << t << " s: " << walker_control::describe(f);
    previous = now;
    if (i == 500) {  // the carry's end: the start's pose, from which it walks on
      EXPECT_FALSE(robot.carrying(t));
      EXPECT_EQ(now.motor_counts, start.motor_counts);
      EXPECT_EQ(now.inner_knee_counts, start.inner_knee_counts);
      EXPECT_EQ(now.outer_knee_counts, start.outer_knee_counts);
    }
  }
  EXPECT_NE(previous.motor_counts, start.motor_counts);
}

TEST(EmulationChain, TheDriverReadsTheEmulatedJointsToACount) {
  const walker_sim::WalkerParameters p =
      walker_sim::loadWalkerFromUrdfFile(std::string(WALKER_URDF_DIR) + "/walker.urdf");
  EmulatedRobot robot(p, EmulatedRobotOptions());
  DriverConfig dc;  // the default calibration: powered up in the pose, knees on their stoppers
  dc.calibration.pose_rad = {{0.0, -p.leg(walker_sim::Leg::kInner).knee_offset_rad,
                              -p.leg(walker_sim::Leg::kOuter).knee_offset_rad}};
  DriverCore driver(dc);
  const DeviceSample s = robot.sample(0, 0.0);
  const walker_control::JointAngles q =
      walker_sim::jointAngles(robot.model(), robot.state().stance, robot.state().theta_rad);
  EXPECT_NEAR(driver.jointAngle(kHip, s.motor_counts), q.hip_rad, 2 * 3.1416 / 1e5);
  EXPECT_NEAR(driver.jointAngle(kInnerKnee, s.inner_knee_counts), q.inner_knee_rad,
              2 * 3.1416 / 4000);
  EXPECT_NEAR(driver.jointAngle(kOuterKnee, s.outer_knee_counts), q.outer_knee_rad,
              2 * 3.1416 / 4000);
  EXPECT_NEAR(q.inner_knee_rad, -0.0349, 1e-3);  // the stance knee on its 2 deg stopper
}

TEST(EmulationChain, TheUniformModelWalksThroughTheDriver) {
  ChainOptions o;
  const ChainResult r = runChain(o);
  EXPECT_FALSE(r.fell);
  EXPECT_GE(r.heel_strikes, 20);
  EXPECT_EQ(r.host_rejected, 0u);
  EXPECT_EQ(r.final_state, DriverState::kEnabled);
  EXPECT_EQ(r.implausible_readings, 0u);  // the plausibility checks on a real walk
}

// walker_control's GaitEstimator on the driver's samples (encoder counts, 1 kHz) against the
// core's heel strikes: each found once (after the first, whose flexion starts with the walk),
// within 2 ms, the stance leg right, the step length (the feet's distance from the URDF's links
// at the located impact) within 1 cm; one knee strike per step. Its leg odometry against the
// core's hip (measured: drift 4.2 mm over 42 steps, at most 1.0 mm in one step).
TEST(EmulationChain, TheGaitEstimatorFindsTheCoresHeelStrikes) {
  ChainOptions o;
  o.estimate_gait = true;
  const ChainResult r = runChain(o);
  ASSERT_FALSE(r.fell);
  std::vector<walker_control::EstimatedGaitEvent> heel;
  std::size_t knee = 0;
  for (const auto& e : r.estimated) {
    if (e.kind == walker_control::GaitEventKind::kHeelStrike)
      heel.push_back(e);
    else
      ++knee;
  }
  ASSERT_GE(r.true_heel_strikes.size(), 20u);
  // The last true one may lie within the fit's window of the end.
  EXPECT_GE(heel.size() + 2, r.true_heel_strikes.size());
  EXPECT_LE(heel.size(), r.true_heel_strikes.size());
  double worst_dt = 0.0, worst_dl = 0.0;
  for (const auto& h : heel) {
    const auto nearest =
        std::min_element(r.true_heel_strikes.begin(), r.true_heel_strikes.end(),
                         [&](const TrueHeelStrike& a, const TrueHeelStrike& b) {
                           return std::abs(a.t_s - h.t_s) < std::abs(b.t_s - h.t_s);
                         });
    worst_dt = std::max(worst_dt, std::abs(nearest->t_s - h.t_s));
    worst_dl = std::max(worst_dl, std::abs(nearest->step_length_m - h.step_length_m));
    EXPECT_NEAR(h.t_s, nearest->t_s, 2e-3);
    EXPECT_NEAR(h.step_length_m, nearest->step_length_m, 0.01);
    EXPECT_EQ(h.stance_before == walker_control::SwingLeg::kInner,
              nearest->stance_before == walker_sim::Leg::kInner)
        << "at " << h.t_s;
  }
  EXPECT_GE(knee + 2, heel.size());

  // The leg odometry against the core's hip: its drift from the first true heel strike to each
  // later one, and no jump between two samples (the hip moves < 1 mm per ms).
  auto at = [&](double t) {
    return *std::lower_bound(r.hip_paths.begin(), r.hip_paths.end(), t,
                             [](const std::array<double, 3>& p, double x) { return p[0] < x; });
  };
  const auto& hs = r.true_heel_strikes;
  const std::array<double, 3> first = at(hs.front().t_s);
  double drift_m = 0.0, worst_step_m = 0.0, previous_m = 0.0;
  for (std::size_t k = 1; k + 1 < hs.size(); ++k) {
    const std::array<double, 3> p = at(hs[k].t_s);
    drift_m = (p[2] - first[2]) - (p[1] - first[1]);
    worst_step_m = std::max(worst_step_m, std::abs(drift_m - previous_m));
    previous_m = drift_m;
  }
  double largest_move_m = 0.0;
  for (std::size_t i = 1; i < r.hip_paths.size(); ++i)
    largest_move_m = std::max(largest_move_m, std::abs(r.hip_paths[i][2] - r.hip_paths[i - 1][2]));
  const double steps = static_cast<double>(hs.size() - 2);
  EXPECT_GT(at(hs[hs.size() - 2].t_s)[1] - first[1], 4.0);  // it walked
  EXPECT_LT(std::abs(drift_m) / steps, 1e-3);
  EXPECT_LT(worst_step_m, 3e-3);
  EXPECT_LT(largest_move_m, 2e-3);
  std::printf("odometry: drift %.2f mm over %.0f steps, worst step %.2f mm, largest move %.2f mm\n",
              drift_m * 1e3, steps, worst_step_m * 1e3, largest_move_m * 1e3);
  std::printf(
      "estimator: %zu of %zu heel strikes, worst %.3f ms, step length worst %.2f mm; %zu "
      "knee strikes\n",
      heel.size(), r.true_heel_strikes.size(), worst_dt * 1e3, worst_dl * 1e3, knee);
}

TEST(EmulationChain, OnePercentCorruptedBytesAreDroppedAndTheWalkGoesOn) {
  ChainOptions o;
  o.corrupt_byte_rate = 0.01;
  const ChainResult r = runChain(o);
  EXPECT_FALSE(r.fell);
  EXPECT_GE(r.heel_strikes, 20);
  EXPECT_GT(r.host_rejected, 100u);
  EXPECT_GT(r.device_rejected, 10u);
  EXPECT_EQ(r.implausible_readings, 0u);  // the plausibility checks on a real walk
}

TEST(EmulationChain, Section5RobotWalksAtK3) {
  ChainOptions o;
  o.urdf = "walker.urdf";
  o.k = 3.0;
  o.slope_deg = 0.8;
  o.heel_strike_factor = 0.94;
  o.initial_step_length_m = 0.18;
  o.initial_omega_ratio = 4.5;
  o.initial_stance = walker_sim::Leg::kOuter;
  o.duration_s = 40.0;
  const ChainResult r = runChain(o);
  EXPECT_FALSE(r.fell);
  EXPECT_GE(r.heel_strikes, 40);
  EXPECT_EQ(r.implausible_readings, 0u);  // the plausibility checks on a real walk
}

TEST(EmulationChain, Section5RobotFallsAtK7) {
  ChainOptions o;
  o.urdf = "walker.urdf";
  o.k = 7.0;
  o.slope_deg = 0.8;
  o.heel_strike_factor = 0.94;
  const ChainResult r = runChain(o);
  EXPECT_TRUE(r.fell);
  EXPECT_LT(r.heel_strikes, 20);
  EXPECT_EQ(r.implausible_readings, 0u);  // the plausibility checks on a real walk
}

TEST(EmulationChain, ASilentControllerMeansZeroCurrentWithin20Ms) {
  ChainOptions o;
  o.duration_s = 6.0;
  o.controller_stops_at_s = 3.0;
  const ChainResult r = runChain(o);
  ASSERT_GT(r.zero_after_stop_s, 0.0);
  EXPECT_LE(r.zero_after_stop_s, 0.020);
  EXPECT_EQ(r.command_timeouts, 1u);
}

}  // namespace
}  // namespace walker_emulator
