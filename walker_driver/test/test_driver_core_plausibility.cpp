// DriverCore's plausibility checks, one TEST per behaviour, on the harness of
// driver_core_harness.h: a State frame whose counts jump further than a joint can move, whose
// angle lies outside the URDF's range + margin, whose rate is beyond the URDF's velocity limit x
// factor, or whose motor current is beyond max_motor_current is a fault: zero torque in that same
// sample (before the next State frame), state fault, counted per kind, one line naming the joint
// (or the current), the value and the bound; only an ~enable with plausible readings clears it.
// Before, counts of +-2^31 gave /joint_states of 1e5..3e6 rad and the amplifier's full current.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "driver_core_harness.h"
#include "walker_driver/driver_core.h"
#include "walker_driver/driver_diagnostics.h"

namespace walker_driver {
namespace {

using protocol::Frame;
using protocol::FrameType;
using protocol::StateFrame;
using protocol::TorqueCommand;
namespace status = protocol::status;
using test::Harness;
using test::kTick;

constexpr std::int32_t kMinCount = std::numeric_limits<std::int32_t>::min();  // -2^31
constexpr std::int32_t kMaxCount = std::numeric_limits<std::int32_t>::max();  // 2^31 - 1

// walker.urdf's limits (hip [-1.5, 1.5] rad, 10 rad/s; the knees [-0.0349, 1.6] rad, 20 rad/s)
// with the default margins (0.1 rad, x 1.5): angles in [-1.6, 1.6] and [-0.1349, 1.7] rad, rates
// up to 15 and 30 rad/s; between two frames 1 ms apart at most 0.115 rad at the hip (1830 counts)
// and 0.13 rad at a knee (82 counts).
DriverConfig urdfLimitedConfig() {
  DriverConfig c;
  const walker_control::WalkerJointLimits limits{
      {{-1.5, 1.5, 10.0}, {-0.0349, 1.6, 20.0}, {-0.0349, 1.6, 20.0}}};
  c.plausibility = walker_control::JointPlausibility(limits, walker_control::PlausibilityMargins{});
  return c;
}

// The next State frame, 1 ms after the previous, with `change` applied to the frame streamed.
void nextFrame(Harness& h, const std::function<void(StateFrame&)>& change) {
  h.t += kTick;
  h.device_us += 1000;
  change(h.next_state);
  h.state(h.next_state);
}

// Enabled with 3 N m (1000 mA) applied.
void enabledWithTorque(Harness& h) {
  h.enable();
  h.command(3.0, 10);
  ASSERT_EQ(h.lastCurrent(), 1000);
}

// What the host sent at the time of the last State frame (after it, before the next one).
std::vector<Frame> sentNow(const Harness& h) {
  std::vector<Frame> frames;
  for (const auto& s : h.sent) {
    if (s.first == h.t) frames.push_back(s.second);
  }
  return frames;
}

// Zero torque went out in the sample of the implausible frame: a TorqueCommand of 0 mA and a
// Disable, and the state is fault.
::testing::AssertionResult zeroInTheSameSample(const Harness& h) {
  bool zero = false;
  bool disable = false;
  for (const Frame& f : sentNow(h)) {
    if (f.type() == FrameType::kTorqueCommand) {
      if (std::get<TorqueCommand>(f.payload).current_ma != 0) {
        return ::testing::AssertionFailure() << "a non-zero TorqueCommand after the frame";
      }
      zero = true;
    }
    disable = disable || f.type() == FrameType::kDisable;
  }
  if (!zero || !disable) {
    return ::testing::AssertionFailure()
           << "TorqueCommand 0 sent: " << zero << ", Disable sent: " << disable;
  }
  if (h.core.state() != DriverState::kFault) {
    return ::testing::AssertionFailure() << "state " << stateName(h.core.state());
  }
  return ::testing::AssertionSuccess();
}

TEST(DriverCorePlausibility, CountsOfMinus2To31AreACountJumpWithZeroTorqueInTheSameSample) {
  Harness h(urdfLimitedConfig());
  enabledWithTorque(h);
  nextFrame(h, [](StateFrame& s) { s.motor_counts = kMinCount; });
  EXPECT_TRUE(zeroInTheSameSample(h));
  const DriverCounters& c = h.core.counters();
  EXPECT_EQ(c.implausible_count_jumps, 1u);
  EXPECT_EQ(c.reading_faults, 1u);
  const DriverSnapshot snap = h.core.snapshot(h.t);
  EXPECT_TRUE(snap.reading_fault);
  EXPECT_FALSE(snap.readings_plausible);
  EXPECT_EQ(snap.latched_reading.kind, ReadingFault::kCountJump);
  EXPECT_EQ(snap.latched_reading.count_change, kMinCount);
  EXPECT_EQ(describeReading(snap.latched_reading),
            "hip encoder jumped -2147483648 counts: hip moved -134930 rad in 1 ms, beyond "
            "+-0.115 rad (its velocity limit x joint_velocity_factor over the interval, + "
            "joint_angle_margin)");
  EXPECT_EQ(diagnostics::safetySummary(snap, {}).message,
            "fault: implausible reading: " + describeReading(snap.latched_reading) +
                "; torque zero; ~enable clears it once the readings are plausible");
}

TEST(DriverCorePlausibility, CountsOfPlus2To31AtTheFirstFrameAreAnAngleOutOfRange) {
  Harness h(urdfLimitedConfig());
  h.next_state.inner_knee_counts = kMaxCount;  // no frame before: no jump to judge
  h.run(0.001);
  EXPECT_EQ(h.core.state(), DriverState::kFault);
  EXPECT_EQ(h.core.counters().implausible_angles, 1u);
  EXPECT_EQ(h.core.counters().implausible_count_jumps, 0u);
  const DriverSnapshot snap = h.core.snapshot(h.t);
  EXPECT_EQ(describeReading(snap.latched_reading),
            "inner_knee angle 3.37326e+06 rad is outside [-0.1349, 1.7] rad (the URDF's range "
            "widened by joint_angle_margin)");
  // A torque command changes nothing: no Enable, no current.
  h.command(3.0, 20);
  EXPECT_EQ(h.countSent(FrameType::kEnable), 0);
  EXPECT_EQ(h.countSent(FrameType::kTorqueCommand), 0);
  EXPECT_EQ(h.core.counters().implausible_angles, 21u);  // every frame judged, counted
  EXPECT_EQ(h.core.counters().reading_faults, 1u);       // one fault
}

TEST(DriverCorePlausibility, ACountJumpWithinTheRangeIsAFault) {
  Harness h(urdfLimitedConfig());
  enabledWithTorque(h);
  // The inner knee at 20 rad/s x 1.5 moves 0.03 rad in 1 ms; 40 counts (0.063 rad) pass with
  // the 0.1 rad margin ...
  nextFrame(h, [](StateFrame& s) { s.inner_knee_counts += 40; });
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  EXPECT_TRUE(h.core.snapshot(h.t).readings_plausible);
  // ... 100 counts (0.157 rad, still inside the range) do not.
  nextFrame(h, [](StateFrame& s) { s.inner_knee_counts += 100; });
  EXPECT_TRUE(zeroInTheSameSample(h));
  const ReadingFinding& f = h.core.snapshot(h.t).latched_reading;
  EXPECT_EQ(f.kind, ReadingFault::kCountJump);
  EXPECT_EQ(f.joint.joint, kInnerKnee);
  EXPECT_EQ(f.count_change, 100);
  EXPECT_NEAR(f.joint.value, 100 * 2 * protocol::kPi / 4000, 1e-12);
  EXPECT_NEAR(f.joint.upper, 0.13, 1e-12);
  EXPECT_EQ(h.core.counters().implausible_count_jumps, 1u);
}

TEST(DriverCorePlausibility, AnAngleOutsideTheUrdfRangePlusTheMarginIsAFault) {
  Harness h(urdfLimitedConfig());
  enabledWithTorque(h);
  // The hip turns at 5 rad/s (80 counts per ms): within 1.6 rad it is plausible ...
  const double counts_per_rad = 1e5 / (2 * protocol::kPi);
  int frames = 0;
  while (h.core.state() == DriverState::kEnabled && frames < 400) {
    h.core.onCommand(3.0, h.t);
    nextFrame(h, [](StateFrame& s) { s.motor_counts += 80; });
    ++frames;
  }
  // ... the frame beyond 1.6 rad is the fault, in its own sample.
  EXPECT_EQ(frames, static_cast<int>(1.6 * counts_per_rad / 80) + 1);
  EXPECT_TRUE(zeroInTheSameSample(h));
  const ReadingFinding& f = h.core.snapshot(h.t).latched_reading;
  EXPECT_EQ(f.kind, ReadingFault::kAngle);
  EXPECT_EQ(f.joint.joint, kHip);
  EXPECT_GT(f.joint.value, 1.6);
  EXPECT_LT(f.joint.value, 1.6 + 80 / counts_per_rad);
  EXPECT_DOUBLE_EQ(f.joint.upper, 1.6);
  EXPECT_EQ(h.core.counters().implausible_angles, 1u);
  EXPECT_EQ(h.core.counters().implausible_count_jumps, 0u);
}

TEST(DriverCorePlausibility, ARateBeyondTheVelocityLimitTimesTheFactorIsAFault) {
  Harness h(urdfLimitedConfig());
  enabledWithTorque(h);
  // The outer knee at 34.6 rad/s (22 counts per ms: no jump), beyond 20 rad/s x 1.5: the
  // filtered rate crosses 30 rad/s after 8 frames, the knee still inside its range.
  int frames = 0;
  while (h.core.state() == DriverState::kEnabled && frames < 100) {
    h.core.onCommand(3.0, h.t);
    nextFrame(h, [](StateFrame& s) { s.outer_knee_counts += 22; });
    ++frames;
  }
  EXPECT_EQ(frames, 8);
  EXPECT_TRUE(zeroInTheSameSample(h));
  const ReadingFinding& f = h.core.snapshot(h.t).latched_reading;
  EXPECT_EQ(f.kind, ReadingFault::kRate);
  EXPECT_EQ(f.joint.joint, kOuterKnee);
  EXPECT_GT(f.joint.value, 30.0);
  EXPECT_DOUBLE_EQ(f.joint.upper, 30.0);
  EXPECT_EQ(h.samples.back().velocity_radps[kOuterKnee], f.joint.value);  // what it published
  EXPECT_NE(describeReading(f).find("outer_knee rate 30."), std::string::npos)
      << describeReading(f);
  EXPECT_EQ(h.core.counters().implausible_rates, 1u);
}

TEST(DriverCorePlausibility, MotorCurrentsOfPlusMinus32767AreAFault) {
  for (const bool measured : {true, false}) {
    Harness h(urdfLimitedConfig());
    enabledWithTorque(h);
    nextFrame(h, [measured](StateFrame& s) {
      (measured ? s.motor_current_ma : s.applied_current_ma) = measured ? 32767 : -32767;
    });
    EXPECT_TRUE(zeroInTheSameSample(h)) << (measured ? "measured" : "applied");
    EXPECT_EQ(h.core.counters().implausible_currents, 1u);
    EXPECT_EQ(describeReading(h.core.snapshot(h.t).latched_reading),
              measured
                  ? "motor current 32767 mA (measured) is beyond +-3300 mA (max_motor_current)"
                  : "motor current -32767 mA (applied) is beyond +-3300 mA (max_motor_current)");
  }
  // The currents are judged without URDF limits too; 3300 mA itself is plausible.
  Harness h;
  h.enable();
  nextFrame(h, [](StateFrame& s) { s.motor_current_ma = 3300; });
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  nextFrame(h, [](StateFrame& s) { s.motor_current_ma = 3301; });
  EXPECT_EQ(h.core.state(), DriverState::kFault);
}

TEST(DriverCorePlausibility, TheFaultClearsOnlyByAnEnableOnceTheReadingsArePlausible) {
  DriverConfig c = urdfLimitedConfig();
  c.auto_enable = true;
  Harness h(c);
  h.autoEnable();
  h.command(3.0, 10);
  ASSERT_EQ(h.lastCurrent(), 1000);
  nextFrame(h, [](StateFrame& s) { s.motor_counts = kMinCount; });
  ASSERT_TRUE(zeroInTheSameSample(h));
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);  // the Disable took effect
  // The broken encoder stays at -2^31: the controller commands, auto_enable is on, ~disable is
  // called: the fault stays, no Enable, no current.
  const double faulted_at = h.t;
  h.command(3.0, 100);
  EXPECT_EQ(h.core.requestDisable(h.t) > 0, true);
  h.command(3.0, 100);
  EXPECT_EQ(h.core.state(), DriverState::kFault);
  EXPECT_EQ(h.countSent(FrameType::kEnable, faulted_at), 0);
  for (const auto& s : h.sent) {
    if (s.first >= faulted_at && s.second.type() == FrameType::kTorqueCommand) {
      EXPECT_EQ(std::get<TorqueCommand>(s.second.payload).current_ma, 0);
    }
  }
  std::string why;
  EXPECT_EQ(h.core.requestEnable(h.t, &why), 0u);
  EXPECT_EQ(why,
            "the readings are still implausible (hip angle -134930 rad is outside [-1.6, 1.6] rad "
            "(the URDF's range widened by joint_angle_margin)): the fault clears by an enable "
            "once they are plausible");
  // The encoder reads again: its jump back, then the filtered rate decaying, are implausible a
  // while longer; then the operator's enable clears the fault and torque comes back.
  nextFrame(h, [](StateFrame& s) { s.motor_counts = 0; });
  EXPECT_FALSE(h.core.snapshot(h.t).readings_plausible);
  EXPECT_EQ(h.core.counters().implausible_count_jumps, 2u);
  h.command(3.0, 200);
  ASSERT_TRUE(h.core.snapshot(h.t).readings_plausible);
  EXPECT_EQ(h.core.state(), DriverState::kFault);  // not by itself
  EXPECT_EQ(h.core.counters().reading_faults, 1u);
  h.enable();
  h.command(3.0, 10);
  EXPECT_EQ(h.lastCurrent(), 1000);
  EXPECT_FALSE(h.core.snapshot(h.t).reading_fault);
}

TEST(DriverCorePlausibility, ConfigValidationOfTheLimits) {
  DriverConfig c = urdfLimitedConfig();
  EXPECT_EQ(c.validate(), "");
  c.max_motor_current_ma = 0;
  EXPECT_EQ(c.validate(), "max_motor_current = 0 is out of range: allowed [1, 32767] mA");
  c.max_motor_current_ma = 2000;  // below max_torque's 3000 mA
  EXPECT_EQ(c.validate(),
            "max_torque = 9 N m needs 3000 mA, more than max_motor_current = 2000 mA (a current "
            "beyond it is a fault): lower max_torque or raise max_motor_current");
  c.max_motor_current_ma = 3000;
  EXPECT_EQ(c.validate(), "");
  walker_control::PlausibilityMargins m;
  m.velocity_factor = 0.5;
  c.plausibility = walker_control::JointPlausibility(c.plausibility.limits(), m);
  EXPECT_EQ(c.validate(), "joint plausibility: velocity factor = 0.5: allowed [1, inf)");
}

}  // namespace
}  // namespace walker_driver
