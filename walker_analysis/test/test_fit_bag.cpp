// walker_analysis fit --bag: heel strikes from the encoder angles against the simulator's, a
// hidden model recovered from a bag of its /joint_states, the refusals of bad bags, the relative
// bounds of --free.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <sys/resource.h>
#include <topic_tools/shape_shifter.h>
#include <walker_ros_utils/temp_dir.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "main_run.h"
#include "walker_analysis/bag_walk.h"
#include "walker_analysis/cli.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/recorded_walk.h"
#include "walker_sim/constants.h"

using namespace walker_sim;
using namespace walker_sim::analysis;

namespace {
// The robot's encoders (walker_emulator's): 100000 counts per hip turn, 4000 per knee.
constexpr double kHipCount = 2.0 * kPi / 100000.0, kKneeCount = 2.0 * kPi / 4000.0;

double quantized(double x, double count) { return std::round(x / count) * count; }

struct SimulatedWalk {
  std::vector<JointSample> samples;  // at 1 kHz, as the driver reports them
  std::vector<HeelStrike> heel_strikes;
};

// `model` walking for `duration_s` from its limit cycle, its /joint_states at 1 kHz as the driver
// reports them: quantized, the knees zeroed on their stoppers and reported as the URDF's
// stoppers (`urdf_knee_offset_rad`), whatever the model's own stoppers are.
SimulatedWalk walkOf(const GaitModel& model, double duration_s, double urdf_knee_offset_rad) {
  GaitSystem system(model.parameters, model.control);
  LimitCycleOptions lo;
  lo.multipliers = false;
  const LimitCycle cycle = findLimitCycle(system, lo);
  EXPECT_TRUE(cycle.found) << cycle.failure;
  SimulatedWalk walk;
  Simulator& sim = system.simulator();
  const WalkerParameters& p = model.parameters;
  sim.reset(cycle.start);
  sim.onSample(1e-3, [&](const HybridState& x, const SampleExtras&) {
    const walker_control::JointAngles j = jointAngles(system.model(), x.stance, x.theta_rad);
    auto knee = [&](double angle, Leg leg) {
      return -urdf_knee_offset_rad + quantized(angle + p.leg(leg).knee_offset_rad, kKneeCount);
    };
    walk.samples.push_back({x.time_s, quantized(j.hip_rad, kHipCount),
                            knee(j.inner_knee_rad, Leg::kInner),
                            knee(j.outer_knee_rad, Leg::kOuter)});
  });
  sim.onEvent([&](const GaitEventRecord& e) {
    if (e.type == EventType::kHeelStrike)
      walk.heel_strikes.push_back({e.time_s, otherLeg(e.stance)});
  });
  sim.advanceTo(duration_s);
  EXPECT_FALSE(sim.stopped());
  return walk;
}

// The robot (walker.urdf) with its knee stoppers at `knee_offset_deg` and its hip damped.
GaitModel robotModel(double knee_offset_deg, double hip_damping_nms) {
  ModelSpec spec;
  spec.model = "robot";
  spec.set("knee_offset_deg", knee_offset_deg);
  spec.set("hip_damping", hip_damping_nms);
  return buildModel(spec);
}

// Each true heel strike after the first knee flexion found once, within `tolerance_s`, with
// the right leg standing after it.
void expectHeelStrikesFound(const SimulatedWalk& walk, double tolerance_s, const char* what) {
  const std::vector<HeelStrike> found = detectHeelStrikes(walk.samples);
  ASSERT_GE(found.size(), 10u) << what;
  ASSERT_GE(walk.heel_strikes.size(), found.size()) << what;
  double worst = 0.0;
  for (const HeelStrike& f : found) {
    const auto nearest =
        std::min_element(walk.heel_strikes.begin(), walk.heel_strikes.end(),
                         [&](const HeelStrike& a, const HeelStrike& b) {
                           return std::abs(a.t_s - f.t_s) < std::abs(b.t_s - f.t_s);
                         });
    worst = std::max(worst, std::abs(nearest->t_s - f.t_s));
    EXPECT_NEAR(f.t_s, nearest->t_s, tolerance_s) << what;
    EXPECT_EQ(f.stance, nearest->stance) << what << " at " << f.t_s;
  }
  // Only the last (its window runs past the end) and any before the first flexion are missed.
  EXPECT_LE(walk.heel_strikes.size() - found.size(), 2u) << what;
  std::cout << what << ": " << found.size() << " heel strikes, worst error " << worst * 1e3
            << " ms\n";
}
}  // namespace

// Measured (worst over 12 s): the uniform model at k = 6 0.6 ms (its new swing knee leaves the
// stopper at ~0.65 rad/s and the hip rate jumps); the robot at k = 3 without knee offset
// 1.4 ms and with a 0.5 deg offset and hip damping 0.05 5.5 ms, on the heel strikes after which
// the inner leg stands (0.1 ms on the others): there the hip rate does not jump (~0.04 rad/s
// before and after) and the outer knee leaves its stopper at ~0.01 rad/s with ~6 rad/s^2, so
// it reads its first count (1.6 mrad) only ~16 ms later. The hip's extremum is no heel strike:
// it comes 5-6 ms before it in the uniform model.
TEST(RecordedWalk, HeelStrikesFromEncoderAnglesMatchTheSimulators) {
  expectHeelStrikesFound(walkOf(buildModel(ModelSpec()), 12.0, 0.0), 1e-3, "uniform k = 6");
  expectHeelStrikesFound(walkOf(robotModel(0.0, 0.0), 12.0, 0.0), 2e-3, "robot, offset 0");
  expectHeelStrikesFound(walkOf(robotModel(0.5, 0.05), 12.0, 0.0), 6e-3,
                         "robot, offset 0.5 deg, hip damping 0.05");
}

namespace {
// Each message names `names` and has as many positions (the walker's three, then zeros), or
// `positions` when it is set.
void writeBag(const std::string& path, const std::vector<JointSample>& samples,
              const std::string& topic = "/joint_states",
              const std::vector<std::string>& names = walkerJointNames(), size_t positions = 0) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (const JointSample& s : samples) {
    sensor_msgs::JointState m;
    m.header.stamp = ros::Time(1000.0 + s.t_s);
    m.name = names;
    m.position = {s.hip_rad, s.inner_knee_rad, s.outer_knee_rad};
    m.position.resize(positions > 0 ? positions : names.size(), 0.0);
    bag.write(topic, m.header.stamp, m);
  }
}

using test::MainRun;
using test::runMain;

GaitModel hiddenUniformModel() {
  ModelSpec spec;
  spec.set("hip_damping", 0.2);
  spec.set("knee_damping", 0.05);
  spec.set("rotor_inertia", 1e-4);
  return buildModel(spec);
}

// The fitted values against the truth, each within `ses` of its standard error; all determined.
void expectRecovered(const Value& v, const std::vector<std::pair<std::string, double>>& truth,
                     double ses) {
  EXPECT_EQ(v["undetermined_combinations"].size(), 0u);
  ASSERT_EQ(v["parameters"].size(), truth.size());
  for (size_t j = 0; j < truth.size(); ++j) {
    const Value& p = v["parameters"][j];
    EXPECT_EQ(p["name"].asString(), truth[j].first);
    EXPECT_TRUE(p["determined"].asBool()) << truth[j].first;
    const double se = p["standard_error"].asNumber();
    EXPECT_GT(se, 0.0) << truth[j].first;
    EXPECT_NEAR(p["value"].asNumber(), truth[j].second, ses * se)
        << truth[j].first << " (standard error " << se << ")";
  }
}

Value fitBag(const std::string& bag, std::vector<std::string> args) {
  args.insert(args.begin(), {"fit", "--bag", bag});
  args.insert(args.end(), {"--refine", "1", "--threads", "2", "--no-progress", "--json"});
  const MainRun r = runMain(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? parseJson(r.out) : Value::object();
}
}  // namespace

// A hidden model walks 30 s from its limit cycle; its quantized /joint_states go into a bag; the
// fit starts from the nominal model and sees the bag alone. The data's only noise is the
// encoders' quantization, averaged over ~20 steps a leg, and the heel strikes' location error
// (< 0.5 ms uniform, < 1.7 ms robot, against time_sigma 5 ms): far below the 0.5 deg / 5 ms
// sigmas the standard errors assume (measured: the fitted values are within 0.03-0.2 standard
// errors of the truth). So each must be within one standard error; a bias of the comparison
// (a knee compared absolutely, a phase shift, a wrong leg) moves them by many.
TEST(RecordedWalk, RecoversAHiddenModelFromItsBag) {
  walker_ros_utils::TempDir dir("walker_fit_bag");
  // The uniform model with its hip damped (0.2 N m s/rad), softer knee dampers (0.05 instead
  // of 0.15) and a rotor (1e-4 kg m^2, seen as 0.01 at the hip).
  writeBag(dir.file("uniform.bag"), walkOf(hiddenUniformModel(), 30.0, 0.0).samples);
  Value v =
      fitBag(dir.file("uniform.bag"),
             {"--free", "hip-damping=0:0.4,gamma=0.02:0.3,rotor-inertia=0:4e-4", "--samples", "8"});
  EXPECT_EQ(v["steps_inner_stance"].asNumber(), v["steps_outer_stance"].asNumber());
  EXPECT_GE(v["steps_inner_stance"].asNumber(), 19);
  expectRecovered(v, {{"hip-damping", 0.2}, {"gamma", 0.05}, {"rotor-inertia", 1e-4}}, 1.0);
  std::cout << toJson(v["parameters"]) << "\n";
  EXPECT_LT(v["residual_groups"][0]["rms_error"].asNumber(), 0.05);  // deg

  // The robot with knee stoppers at 0.5 deg where its URDF says 2 deg, and hip damping 0.05:
  // the driver reports its locked knees at the URDF's -2 deg, so the offset shows only in the
  // dynamics. (The robot as described, offset 2 deg, has no gait on the level floor: the fit
  // starts from offset 1 deg.)
  writeBag(dir.file("robot.bag"), walkOf(robotModel(0.5, 0.05), 30.0, 2.0 * kPi / 180.0).samples);
  v = fitBag(dir.file("robot.bag"), {"--model", "robot", "--knee-offset-deg", "1", "--free",
                                     "knee-offset-deg=0:1.5,hip-damping=0:0.2", "--samples", "8"});
  expectRecovered(v, {{"knee-offset-deg", 0.5}, {"hip-damping", 0.05}}, 1.0);
  std::cout << toJson(v["parameters"]) << "\n";
}

// The bag's refusals: exit 2, one line naming --bag and the file or the topic, nothing on
// stdout; with --json one error object.
TEST(RecordedWalk, BadBagsAreRefusedNamingTheOptionOrTopic) {
  walker_ros_utils::TempDir dir("walker_fit_bag");
  const SimulatedWalk walk = walkOf(buildModel(ModelSpec()), 6.0, 0.0);
  writeBag(dir.file("other_topic.bag"), walk.samples, "/walker/joints");
  writeBag(dir.file("names.bag"), walk.samples, "/joint_states",
           {"hip", "left_knee", "right_knee"});
  const std::vector<std::string> four{"hip", "inner_knee", "outer_knee", "extra"};
  writeBag(dir.file("extra.bag"), walk.samples, "/joint_states", four);
  writeBag(dir.file("positions.bag"), walk.samples, "/joint_states", four, 3);
  writeBag(dir.file("short.bag"),
           std::vector<JointSample>(walk.samples.begin(), walk.samples.begin() + 2500));
  std::ofstream(dir.file("text.bag")) << "not a bag\n";
  // Non-finite angles: the first one is named (message #1001, then -inf in #2001; +inf in #3).
  std::vector<JointSample> nan_samples = walk.samples, inf_samples = walk.samples;
  nan_samples[1000].inner_knee_rad = std::numeric_limits<double>::quiet_NaN();
  nan_samples[2000].hip_rad = -std::numeric_limits<double>::infinity();
  inf_samples[2].outer_knee_rad = std::numeric_limits<double>::infinity();
  writeBag(dir.file("nan.bag"), nan_samples);
  writeBag(dir.file("inf.bag"), inf_samples);
  auto stamp = [&](size_t i) {
    char t[64];
    std::snprintf(t, sizeof t, "%.6f", ros::Time(1000.0 + walk.samples[i].t_s).toSec());
    return std::string(t);
  };
  const std::string free = "--free=hip-damping=0:0.2";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--bag", dir.file("none.bag")}, "--bag " + dir.file("none.bag") + ": no such file"},
      {{"--bag", dir.file("text.bag")}, "--bag " + dir.file("text.bag") + ": not a readable bag"},
      {{"--bag", dir.file("other_topic.bag")},
       "--bag " + dir.file("other_topic.bag") +
           ": no messages on /joint_states (the bag has: /walker/joints; --joint-states-topic "
           "names another)"},
      {{"--bag", dir.file("names.bag")},
       "--bag " + dir.file("names.bag") +
           ": /joint_states: joint 'inner_knee' missing: the message has hip, left_knee, "
           "right_knee; the model's URDF has hip, inner_knee, outer_knee"},
      {{"--bag", dir.file("short.bag")},
       "--bag " + dir.file("short.bag") +
           ": /joint_states: found 3 heel strikes in 2.499 s of "
           "joint states; need at least 2 steps with each leg standing after --skip-steps 4 (got 0 "
           "inner, 0 outer)"},
      {{"--bag", dir.file("positions.bag")},
       "--bag " + dir.file("positions.bag") +
           ": /joint_states: a message has 4 joint names but 3 positions"},
      {{"--bag", dir.file("nan.bag")},
       "--bag " + dir.file("nan.bag") + ": /joint_states message #1001 (t = " + stamp(1000) +
           " s): the position of inner_knee is nan, not a finite angle"},
      {{"--bag", dir.file("inf.bag")},
       "--bag " + dir.file("inf.bag") + ": /joint_states message #3 (t = " + stamp(2) +
           " s): the position of outer_knee is inf, not a finite angle"},
      {{"--bag", dir.file("short.bag"), "--target", "period=1.3"},
       "give either --bag or --target, not both"},
      {{}, "--target or --bag is required"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> a{"fit", free};
    a.insert(a.end(), args.begin(), args.end());
    const MainRun r = runMain(a);
    EXPECT_EQ(r.exit_code, 2) << message << ": " << r.err;
    EXPECT_EQ(r.out, "") << message;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("walker_analysis fit: " + message, 0), 0u) << r.err;
  }
  // A joint beyond the walker's is ignored.
  MainRun r = runMain({"fit", free, "--bag", dir.file("extra.bag"), "--skip-steps", "1",
                       "--samples", "1", "--refine", "1", "--max-iterations", "1"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = runMain({"fit", free, "--bag", dir.file("text.bag"), "--json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(parseJson(r.out)["command"].asString(), "fit");
}

// A recorded JointState whose counts exceed its bytes is refused before it is built, naming the
// message: roscpp's deserialiser would allocate 1 GB for the 59-byte one (125,000,000 positions),
// and a 4.3 GB vector for the 75-byte one whose 8 x n wraps in 32 bits. Peak memory stays flat.
TEST(RecordedWalk, AJointStateWhoseCountsExceedItsBytesIsRefusedUnbuilt) {
  walker_ros_utils::TempDir dir("walker_fit_bag");
  auto le32 = [](std::vector<std::uint8_t>* b, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  std::vector<std::vector<std::uint8_t>> hostile(3);
  for (auto& m : hostile) {  // header: seq, stamp 1 s, frame_id ""
    le32(&m, 1);
    le32(&m, 1);
    le32(&m, 0);
    le32(&m, 0);
  }
  le32(&hostile[0], 1);  // one name, "hip", 125,000,000 positions
  le32(&hostile[0], 3);
  hostile[0].insert(hostile[0].end(), {'h', 'i', 'p'});
  le32(&hostile[0], 125000000);
  hostile[0].resize(59, 0);
  le32(&hostile[1], 1u << 25);  // 2^25 names in 20 bytes
  le32(&hostile[2], 0);         // no names, 536,870,913 positions
  le32(&hostile[2], 536870913);
  hostile[2].resize(75, 0);
  const std::string names[3] = {"59", "20", "75"};
  const std::string expected[3] = {
      "position: 125000000 float64 elements declared, more than the 4096 allowed",
      "name: 33554432 string elements declared, more than the 4096 allowed",
      "position: 536870913 float64 elements declared, more than the 4096 allowed"};
  struct rusage before;
  getrusage(RUSAGE_SELF, &before);
  for (int i = 0; i < 3; ++i) {
    const std::string path = dir.file("hostile_" + names[i] + ".bag");
    {
      rosbag::Bag bag(path, rosbag::bagmode::Write);
      topic_tools::ShapeShifter raw;
      raw.morph(ros::message_traits::md5sum<sensor_msgs::JointState>(),
                ros::message_traits::datatype<sensor_msgs::JointState>(),
                ros::message_traits::definition<sensor_msgs::JointState>(), "0");
      ros::serialization::IStream in(hostile[i].data(),
                                     static_cast<std::uint32_t>(hostile[i].size()));
      raw.read(in);
      bag.write("/joint_states", ros::Time(1.0), raw);
    }
    const MainRun r = runMain({"fit", "--free=hip-damping=0:0.2", "--bag", path});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err, "walker_analysis fit: --bag " + path +
                         ": /joint_states: message 1 (bag time 1.000000 s) is not a whole "
                         "JointState: " +
                         expected[i] + "\n");
  }
  struct rusage after;
  getrusage(RUSAGE_SELF, &after);
  EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 64 * 1024) << "kB more peak memory";
}

// --free NAME=P% and NAME=-A%:+B%: bounds around the start model's value, shown as absolute
// bounds; a relative bound of a parameter that is 0 in the start model is refused.
TEST(RecordedWalk, RelativeBoundsAroundTheStartModel) {
  const CommandOutput out =
      runCommand("fit", {"--free", "k=10%,gamma=-20%:+50%", "--target", "period=1.3", "--samples",
                         "1", "--refine", "1", "--max-iterations", "1", "--no-progress"});
  const Table& t = out.report.tables.front();
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_NEAR(t.rows[0][2].asNumber(), 5.4, 1e-12);  // k = 6
  EXPECT_NEAR(t.rows[0][3].asNumber(), 6.6, 1e-12);
  EXPECT_NEAR(t.rows[1][2].asNumber(), 0.12, 1e-12);  // gamma = 0.15
  EXPECT_NEAR(t.rows[1][3].asNumber(), 0.225, 1e-12);
  try {
    runCommand("fit", {"--free", "hip-damping=10%", "--target", "period=1.3"});
    ADD_FAILURE() << "a relative bound around 0 was accepted";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--free: hip-damping=10%: a relative bound needs a nonzero start value, and "
              "hip-damping is 0 in the start model (give MIN:MAX)");
  }
  EXPECT_THROW(runCommand("fit", {"--free", "k=10%:7", "--target", "period=1.3"}), UsageError);
  EXPECT_THROW(runCommand("fit", {"--free", "k=x%", "--target", "period=1.3"}), UsageError);
}

// A driver publishes a state twice now and then: the repeat (its stamp again) is dropped, the
// first kept, and samples out of stamp order are sorted; the mean steps are those of the clean
// samples.
TEST(RecordedWalk, RepeatedStampsKeepTheFirstSample) {
  const std::vector<JointSample> clean = walkOf(buildModel(ModelSpec()), 12.0, 0.0).samples;
  std::vector<JointSample> noisy = clean;
  for (size_t i = 1000; i < noisy.size(); i += 997) {
    JointSample repeat = noisy[i];
    repeat.hip_rad += 0.5;
    noisy.insert(noisy.begin() + static_cast<std::ptrdiff_t>(i) + 1, repeat);
  }
  std::swap(noisy[500], noisy[501]);
  RecordedWalkOptions o;
  o.skip_steps = 1;
  const RecordedWalk a = analyseRecordedWalk(clean, o), b = analyseRecordedWalk(noisy, o);
  EXPECT_EQ(a.repeated_stamps, 0u);
  EXPECT_EQ(b.repeated_stamps, noisy.size() - clean.size());
  EXPECT_GT(b.repeated_stamps, 5u);
  ASSERT_EQ(a.legs.size(), 2u);
  ASSERT_EQ(b.legs.size(), 2u);
  for (size_t l = 0; l < 2; ++l) {
    EXPECT_EQ(a.legs[l].hip_rad, b.legs[l].hip_rad);
    EXPECT_EQ(a.legs[l].duration_s, b.legs[l].duration_s);
  }
}
