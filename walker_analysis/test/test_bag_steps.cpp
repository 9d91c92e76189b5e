// bag-steps: a walk's steps from its gait events or from its /joint_states alone (the heel-strike
// detector of walker_control), against the simulator's own steps.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_ros_utils/temp_dir.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "main_run.h"
#include "walker_analysis/bag_steps.h"
#include "walker_analysis/bag_walk.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/gait_statistics.h"
#include "walker_sim/closed_loop.h"
#include "walker_sim/constants.h"

using namespace walker_sim;
using namespace walker_sim::analysis;

namespace {
// walker_emulator's encoders: 100000 counts per hip turn, 4000 per knee.
constexpr double kHipCount = 2.0 * kPi / 100000.0, kKneeCount = 2.0 * kPi / 4000.0;
double quantized(double x, double count) { return std::round(x / count) * count; }

struct Walk {
  std::vector<JointSample> samples;  // 1 kHz, quantized, knees as the URDF reports them
  std::vector<StepRecord> steps;
  std::vector<GaitEventRecord> heel_strikes;
};

Walk walkOf(const GaitModel& model, double duration_s) {
  GaitSystem system(model.parameters, model.control);
  LimitCycleOptions lo;
  lo.multipliers = false;
  const LimitCycle cycle = findLimitCycle(system, lo);
  EXPECT_TRUE(cycle.found) << cycle.failure;
  Walk w;
  Simulator& sim = system.simulator();
  sim.reset(cycle.start);
  sim.onSample(1e-3, [&](const HybridState& x, const SampleExtras&) {
    const walker_control::JointAngles j = jointAngles(system.model(), x.stance, x.theta_rad);
    w.samples.push_back({x.time_s, quantized(j.hip_rad, kHipCount),
                         quantized(j.inner_knee_rad, kKneeCount),
                         quantized(j.outer_knee_rad, kKneeCount)});
  });
  sim.onEvent([&](const GaitEventRecord& e) {
    if (e.type == EventType::kHeelStrike) w.heel_strikes.push_back(e);
  });
  sim.onStep([&](const StepRecord& r) { w.steps.push_back(r); });
  sim.advanceTo(duration_s);
  EXPECT_FALSE(sim.stopped());
  return w;
}

void writeBag(const std::string& path, const Walk& w, bool events) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (const JointSample& s : w.samples) {
    sensor_msgs::JointState m;
    m.header.stamp = ros::Time(1000.0 + s.t_s);
    m.name = walkerJointNames();
    m.position = {s.hip_rad, s.inner_knee_rad, s.outer_knee_rad};
    bag.write("/joint_states", m.header.stamp, m);
  }
  if (!events) return;
  for (const GaitEventRecord& e : w.heel_strikes) {
    walker_msgs::GaitEvent m;
    m.header.stamp = ros::Time(1000.0 + e.time_s);
    m.type = walker_msgs::GaitEvent::HEEL_STRIKE;
    m.stance_leg = e.stance == Leg::kInner ? 0 : 1;
    m.step_length_m = e.step_length_m;
    m.step_duration_s = e.step_duration_s;
    bag.write("/walker/gait_event", m.header.stamp, m);
  }
}

using test::MainRun;
using test::runMain;

GaitModel robotModel() {
  ModelSpec spec;
  spec.model = "robot";
  spec.set("knee_offset_deg", 0.5);  // walks on the level (test_fit_bag.cpp's robot)
  spec.set("hip_damping", 0.05);
  return buildModel(spec);
}
}  // namespace

// The step length from the hip angle alone is the simulator's at every heel strike (both knees on
// their stoppers), for the uniform model and the robot (its knee offsets).
TEST(BagSteps, FootDistanceIsTheSimulatorsStepLength) {
  for (const GaitModel& model : {buildModel(ModelSpec()), robotModel()}) {
    const Walk w = walkOf(model, 8.0);
    const WalkerModel walker(model.parameters);
    ASSERT_GE(w.heel_strikes.size(), 8u) << model.name;
    for (const GaitEventRecord& e : w.heel_strikes) {
      const double hip = jointAngles(walker, e.stance, e.theta_rad).hip_rad;
      EXPECT_NEAR(footDistance(walker, e.stance, hip), e.step_length_m, 1e-9) << model.name;
    }
  }
}

// A bag of /joint_states alone gives the simulator's period and step length (source
// joint_states); with the gait events the steps are theirs (source gait_event). Measured (uniform
// model, 20 s, 1 kHz, quantized): period within 0.01 %, step length within 0.1 mm.
TEST(BagSteps, StepsFromJointStatesAloneMatchTheSimulators) {
  walker_ros_utils::TempDir dir("walker_bag_steps");
  const GaitModel model = buildModel(ModelSpec());
  const Walk w = walkOf(model, 20.0);
  writeBag(dir.file("joints.bag"), w, false);
  writeBag(dir.file("events.bag"), w, true);
  const std::vector<StepRecord> truth = steadySteps(w.steps, 4);
  const StepStatistics s = stepStatistics(truth);
  for (const std::string bag : {"joints.bag", "events.bag"}) {
    const MainRun r = runMain({"bag-steps", "--bag", dir.file(bag), "--skip-steps", "4", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Value v = parseJson(r.out);
    const bool events = bag == "events.bag";
    EXPECT_EQ(v["source"].asString(), events ? "gait_event" : "joint_states");
    // The detector finds the heel strikes after the first knee flexion: one step fewer.
    EXPECT_NEAR(v["steps"].asNumber(), static_cast<double>(w.steps.size()), events ? 0 : 2) << bag;
    EXPECT_GE(v["steady_steps"].asNumber(), 20.0) << bag;
    EXPECT_NEAR(v["period_s"].asNumber(), s.period_mean_s, 1e-4 * s.period_mean_s) << bag;
    EXPECT_NEAR(v["step_length_m"].asNumber(), s.length_mean_m, 1e-4) << bag;
    EXPECT_NEAR(v["velocity_mps"].asNumber(), s.velocity_mps, 1e-3 * s.velocity_mps) << bag;
    EXPECT_TRUE(v["clearance_m"].isNull());
    for (const char* leg : {"inner", "outer"})
      EXPECT_GE(v["by_stance_leg"][leg]["steps"].asNumber(), 10.0) << bag << " " << leg;
    std::cout << bag << ": period " << v["period_s"].asNumber() << " s (simulator "
              << s.period_mean_s << "), step " << v["step_length_m"].asNumber() << " m ("
              << s.length_mean_m << ")\n";
  }
  // --steps-from joint_states on the bag with events: the detector's steps.
  const MainRun r = runMain(
      {"bag-steps", "--bag", dir.file("events.bag"), "--steps-from", "joint_states", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(parseJson(r.out)["source"].asString(), "joint_states");
}

// A bag it cannot read: one line on stderr, exit status 2 (with --json the error object).
TEST(BagSteps, ABagItCannotReadIsOneLineAndExitStatusTwo) {
  walker_ros_utils::TempDir dir("walker_bag_steps");
  std::ofstream(dir.file("text.bag")) << "not a bag\n";
  {
    rosbag::Bag bag(dir.file("wrong_type.bag"), rosbag::bagmode::Write);
    sensor_msgs::JointState m;
    m.header.stamp = ros::Time(1.0);
    m.name = walkerJointNames();
    m.position = {0.0, 0.0, 0.0};
    bag.write("/joint_states", m.header.stamp, m);
    bag.write("/walker/gait_event", m.header.stamp, m);
  }
  for (const std::string bag : {"none.bag", "text.bag", "wrong_type.bag"}) {
    MainRun r = runMain({"bag-steps", "--bag", dir.file(bag)});
    EXPECT_EQ(r.exit_code, 2) << bag;
    EXPECT_EQ(r.out, "") << bag;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("walker_analysis bag-steps: --bag " + dir.file(bag), 0), 0u) << r.err;
    r = runMain({"bag-steps", "--bag", dir.file(bag), "--json"});
    EXPECT_EQ(r.exit_code, 2) << bag;
    EXPECT_EQ(parseJson(r.out)["command"].asString(), "bag-steps");
  }
  const MainRun r = runMain({"bag-steps"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--bag FILE is required"), std::string::npos) << r.err;
}

// Hostile option values: one line naming the option, exit 2, before any bag is read.
TEST(BagSteps, RefusesHostileOptionValues) {
  walker_ros_utils::TempDir dir("walker_bag_steps_options_");
  const std::string bag = dir.file("absent.bag");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--steps-from", "sideways"}, {"--steps-from", ""},      {"--skip-steps", "-1"},
      {"--skip-steps", "nan"},      {"--skip-steps", "1e300"}, {"--skip-steps", "2.5"},
      {"--skip-steps", "0x10"}};
  for (const auto& [option, value] : bad) {
    const MainRun r = runMain({"bag-steps", "--bag", bag, option, value});
    EXPECT_EQ(r.exit_code, 2) << option << " " << value;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << r.err;
  }
}
