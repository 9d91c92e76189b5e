// rostest node: the suite walks in lockstep, and its gait is the core's limit cycle.
//
// Listens to walker/gait_event until ~steps heel strikes (or a fall), then compares the steady
// steps (after ~skip_steps) with the limit cycle that the core finds for the same robot
// (/robot_description) and gain (~k), with the law on the true phase and theta3 from
// ~theta3_source: period (two steps) and step length within ~tolerance (relative).
//   ~steps        heel strikes to collect (default 40)
//   ~skip_steps   transient steps left out (default 20)
//   ~tolerance    relative, default 0.005
//   ~k            N m/rad, default 6
//   ~theta3_source ground_truth | estimate (of the reference), default ground_truth
//   ~expect       walk (default: no fall, reference check) | scuff (print the gait; assert that
//                 the walk ends in a SCUFF GaitEvent in step ~fall_step, 0-based, after exactly
//                 that many heel strikes: for a mode whose outcome the test documents)
//   ~fall_step    with expect scuff: the step (GaitEvent.step_index) of the scuff
//   ~timeout      wall seconds for the whole walk (default 100)
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <walker_msgs/GaitEvent.h>

#include <cmath>
#include <mutex>
#include <numeric>
#include <vector>

#include "walker_sim/gait/gait.h"
#include "walker_sim/ros/gait_event.h"
#include "walker_sim/urdf_loader.h"

namespace {
struct Step {
  double duration_s;
  double length_m;
  int stance;
};

class WalkRecorder {
 public:
  void onEvent(const walker_msgs::GaitEvent::ConstPtr& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (e->type == walker_msgs::GaitEvent::HEEL_STRIKE)
      steps_.push_back(Step{e->step_duration_s, e->step_length_m, e->stance_leg});
    else if (walker_sim::isFailure(*e)) {
      if (!fell_) {
        fall_type_ = e->type;
        fall_step_ = static_cast<int>(e->step_index);
      }
      fell_ = true;
      fall_ = e->description;
    }
  }
  std::vector<Step> steps() {
    std::lock_guard<std::mutex> lock(mutex_);
    return steps_;
  }
  bool fell(std::string* why) {
    std::lock_guard<std::mutex> lock(mutex_);
    *why = fall_;
    return fell_;
  }
  int fallType() {
    std::lock_guard<std::mutex> lock(mutex_);
    return fall_type_;
  }
  int fallStep() {
    std::lock_guard<std::mutex> lock(mutex_);
    return fall_step_;
  }

 private:
  std::mutex mutex_;
  std::vector<Step> steps_;
  bool fell_ = false;
  std::string fall_;
  int fall_type_ = -1;
  int fall_step_ = -1;
};

struct LockstepOptions {
  int steps;
  int skip;
  double tolerance;
  double k;
  std::string source;
  std::string expect;
  double timeout;
};

LockstepOptions readOptions(const ros::NodeHandle& pnh) {
  LockstepOptions o;
  o.steps = pnh.param("steps", 40);
  o.skip = pnh.param("skip_steps", 20);
  o.tolerance = pnh.param("tolerance", 0.005);
  o.k = pnh.param("k", 6.0);
  o.source = pnh.param<std::string>("theta3_source", "ground_truth");
  o.expect = pnh.param<std::string>("expect", "walk");
  o.timeout = pnh.param("timeout", 100.0);
  return o;
}

// Until `steps` heel strikes, a fall or `timeout` wall seconds.
void waitForWalk(WalkRecorder& recorder, int steps, double timeout) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
  std::string why;
  while (ros::ok() && ros::WallTime::now() < deadline &&
         static_cast<int>(recorder.steps().size()) < steps && !recorder.fell(&why))
    ros::WallDuration(0.05).sleep();  // polling our own recorder, not waiting for a peer
}

// expect scuff: the gait, printed and in the test's result XML.
void reportScuff(const std::string& source, const std::vector<Step>& walked, bool fell,
                 const std::string& why) {
  std::printf("[ REPORT   ] theta3_source %s: %zu heel strikes, %s\n", source.c_str(),
              walked.size(), fell ? ("then a fall: " + why).c_str() : "no fall");
  for (std::size_t i = 0; i < walked.size(); ++i)
    std::printf("[ REPORT   ]   step %2zu: %.5f m in %.5f s (%s stance)\n", i, walked[i].length_m,
                walked[i].duration_s, walked[i].stance == 0 ? "inner" : "outer");
  testing::Test::RecordProperty("steps", static_cast<int>(walked.size()));
  testing::Test::RecordProperty("fall", fell ? why : std::string("none"));
}

// The core's limit cycle of the robot `urdf` under the law with gain k and theta3 from `source`.
walker_sim::analysis::LimitCycle coreLimitCycle(const std::string& urdf, double k,
                                                const std::string& source) {
  walker_control::SelfExcitationConfig law;
  law.gain_nm_per_rad = k;
  law.theta3_source = source == "estimate" ? walker_control::Theta3Source::kEstimate
                                           : walker_control::Theta3Source::kGroundTruth;
  walker_sim::analysis::GaitSystem system(walker_sim::loadWalkerFromUrdfString(urdf), law);
  return walker_sim::analysis::findLimitCycle(system, walker_sim::analysis::LimitCycleOptions());
}

// Whole periods (step pairs) of the walk after its first `skip` steps.
std::vector<Step> steadySteps(const std::vector<Step>& walked, int skip) {
  std::vector<Step> steady(walked.begin() + skip, walked.end());
  if (steady.size() % 2) steady.pop_back();
  return steady;
}

// The measured mean gait against the reference: printed and in the test's result XML.
void reportMeasured(const std::vector<Step>& steady, std::size_t walked, double period,
                    double step_length, const walker_sim::analysis::LimitCycle& reference) {
  std::printf(
      "[ MEASURED ] lockstep (%zu steady steps of %zu): period %.6f s, step length %.6f m; core "
      "limit "
      "cycle: period %.6f s, step length %.6f m (relative errors %.3g, %.3g)\n",
      steady.size(), walked, period, step_length, reference.period_s, reference.step_length_m,
      period / reference.period_s - 1.0, step_length / reference.step_length_m - 1.0);
  testing::Test::RecordProperty("period_s", std::to_string(period));
  testing::Test::RecordProperty("reference_period_s", std::to_string(reference.period_s));
  testing::Test::RecordProperty("step_length_m", std::to_string(step_length));
  testing::Test::RecordProperty("reference_step_length_m", std::to_string(reference.step_length_m));
}
}  // namespace

TEST(LockstepWalk, GaitIsTheCoresLimitCycle) {
  ros::NodeHandle nh, pnh("~");
  const LockstepOptions o = readOptions(pnh);
  const int steps = o.steps;
  const int skip = o.skip;
  const double tolerance = o.tolerance;
  const double timeout = o.timeout;

  WalkRecorder recorder;
  ros::Subscriber sub = nh.subscribe("walker/gait_event", 1000, &WalkRecorder::onEvent, &recorder);
  // Also a subscriber of /joint_states, which the lockstep simulator counts before its first state
  // (the .test files raise start_subscribers by one): no gait event goes out before this node
  // listens. Subscribed once gait_event is connected (subscribing first is not enough: the two
  // connections are made concurrently, and under load /joint_states's could come first, so that
  // the first heel strikes went out before this node listened).
  const ros::WallTime connect_until = ros::WallTime::now() + ros::WallDuration(timeout);
  while (sub.getNumPublishers() == 0 && ros::ok() && ros::WallTime::now() < connect_until)
    ros::WallDuration(0.01).sleep();
  ASSERT_GT(sub.getNumPublishers(), 0u)
      << "walker/gait_event has no connected publisher after " << timeout << " s";
  boost::function<void(const sensor_msgs::JointState::ConstPtr&)> ignore =
      [](const sensor_msgs::JointState::ConstPtr&) {};
  ros::Subscriber states = nh.subscribe<sensor_msgs::JointState>("joint_states", 10, ignore);
  ros::AsyncSpinner spinner(1);
  spinner.start();

  waitForWalk(recorder, steps, timeout);
  std::string why;
  const std::vector<Step> walked = recorder.steps();
  const bool fell = recorder.fell(&why);

  if (o.expect == "scuff") {
    reportScuff(o.source, walked, fell, why);
    const int fall_step = pnh.param("fall_step", 2);
    ASSERT_TRUE(fell) << "no fall within " << walked.size() << " steps";
    EXPECT_EQ(recorder.fallType(), walker_msgs::GaitEvent::SCUFF) << why;
    EXPECT_EQ(recorder.fallStep(), fall_step) << why;
    EXPECT_EQ(static_cast<int>(walked.size()), fall_step) << "heel strikes before the scuff";
    return;
  }

  ASSERT_FALSE(fell) << "the walker fell after " << walked.size() << " steps: " << why;
  ASSERT_GE(static_cast<int>(walked.size()), steps)
      << "only " << walked.size() << " heel strikes in " << timeout << " s";

  std::string urdf;
  ASSERT_TRUE(nh.getParam("robot_description", urdf));
  const walker_sim::analysis::LimitCycle reference = coreLimitCycle(urdf, o.k, o.source);
  ASSERT_TRUE(reference.found) << reference.failure;

  const std::vector<Step> steady = steadySteps(walked, skip);
  ASSERT_GE(steady.size(), 10u);
  double duration = 0.0, length = 0.0;
  for (const Step& s : steady) {
    duration += s.duration_s;
    length += s.length_m;
  }
  const double period = 2.0 * duration / steady.size();
  const double step_length = length / steady.size();
  reportMeasured(steady, walked.size(), period, step_length, reference);
  EXPECT_NEAR(period / reference.period_s, 1.0, tolerance);
  EXPECT_NEAR(step_length / reference.step_length_m, 1.0, tolerance);
  // And every steady period, not only the mean.
  for (std::size_t i = 0; i + 1 < steady.size(); i += 2)
    EXPECT_NEAR((steady[i].duration_s + steady[i + 1].duration_s) / reference.period_s, 1.0,
                tolerance)
        << "period of steps " << skip + i << " and " << skip + i + 1;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_lockstep_walk");
  return RUN_ALL_TESTS();
}
