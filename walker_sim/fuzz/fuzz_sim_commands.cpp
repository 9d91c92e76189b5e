// libFuzzer target for the requests the simulator accepts from the ROS network, fed through the
// same ROS-free checks the node runs (walker_add_fuzz_test in CMakeLists.txt; walker_ros_utils'
// scripts/fuzz_target.sh builds and runs it). The first byte picks the message, the rest is its ROS
// serialization (a message that does not deserialize is dropped, as roscpp drops it):
//   even  walker_msgs/HipTorque      -> walker_sim::checkCommand (real time and lockstep rules)
//   odd   walker_msgs/Reset request  -> walker_sim::whyNotIntegrable; an accepted state is reset
//                                       into the simulator and integrated 5 ms: it stays finite
// Properties checked (abort on violation): no exception escapes, nothing non-finite comes out of
// anything the checks accepted. (The controller's inputs: walker_control's fuzz_controller_inputs.)
#include <walker_fuzz_support.h>
#include <walker_msgs/HipTorque.h>
#include <walker_msgs/Reset.h>
#include <walker_sim/ros/command_checks.h>
#include <walker_sim/simulator.h>
#include <walker_sim/state_checks.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {
using walker_fuzz::deserialize;
using walker_fuzz::require;
using walker_fuzz::writeSeed;

const walker_sim::WalkerModel& model() {
  static const walker_sim::WalkerModel m(walker_sim::WalkerParameters::paperUniform());
  return m;
}

void hipTorque(const std::uint8_t* data, std::size_t size) {
  walker_msgs::HipTorque m;
  if (!deserialize(data, size, &m)) return;
  walker_ros_utils::CommandSourceGate gate({"/walker_control"});
  walker_sim::CommandChecks checks;
  const ros::Time now(1.7e9);
  for (bool realtime : {true, false}) {
    checks.check_stamp = realtime;
    const walker_sim::CommandVerdict v =
        walker_sim::checkCommand(m, "/walker_control", realtime ? now : ros::Time(), checks, &gate);
    if (v == walker_sim::CommandVerdict::kAccepted) {
      require(std::isfinite(m.torque_nm) && std::abs(m.torque_nm) <= checks.reject_above_nm,
              "an accepted HipTorque has a finite torque within the limit");
      if (realtime && !m.header.stamp.isZero())
        require(std::isfinite(walker_ros_utils::secondsBetween(now, m.header.stamp)),
                "the latency of an accepted command is finite");
    }
  }
}

void resetRequest(const std::uint8_t* data, std::size_t size) {
  walker_msgs::Reset::Request r;
  if (!deserialize(data, size, &r)) return;
  if (r.mode != walker_msgs::Reset::Request::MODE_STATE || r.stance_leg > 1) return;
  walker_sim::HybridState s;
  s.stance = r.stance_leg == 1 ? walker_sim::Leg::kOuter : walker_sim::Leg::kInner;
  for (int i = 0; i < 3; ++i) {
    s.theta_rad[i] = r.theta_rad[i];
    s.omega_radps[i] = r.omega_radps[i];
  }
  if (!walker_sim::whyNotIntegrable(model(), s).empty()) return;
  walker_sim::SimulatorOptions so;
  so.integrator.kind = walker_sim::IntegratorKind::kFixedStep;
  so.integrator.fixed_step_s = 0.00025;
  walker_sim::Simulator sim(model(), so);
  try {
    sim.reset(s);
    sim.advanceTo(0.005);
  } catch (const std::exception&) {
    return;  // refused by the core (e.g. the knee past its stopper): the node refuses it too
  }
  require(walker_sim::isFinite(sim.state()), "an accepted reset state integrates to finite states");
}

// WALKER_FUZZ_SEEDS=DIR: write one valid example of each message to DIR and exit.
void writeSeeds(const std::string& dir) {
  walker_msgs::HipTorque t;
  t.header.stamp = ros::Time(1.7e9 - 0.001);
  t.torque_nm = 2.5;
  writeSeed(dir, "hip_torque", 0, t);
  walker_msgs::Reset::Request r;
  r.mode = walker_msgs::Reset::Request::MODE_STATE;
  const walker_sim::HybridState s = walker_sim::paperInitialState(model(), 0.22);
  for (int i = 0; i < 3; ++i) {
    r.theta_rad[i] = s.theta_rad[i];
    r.omega_radps[i] = s.omega_radps[i];
  }
  writeSeed(dir, "reset_state", 1, r);
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  walker_fuzz::writeSeedsIfAsked(writeSeeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  if (data[0] % 2 == 0)
    hipTorque(body, n);
  else
    resetRequest(body, n);
  return 0;
}
