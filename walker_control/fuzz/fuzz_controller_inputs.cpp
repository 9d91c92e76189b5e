// libFuzzer target for the inputs the controller accepts from the ROS network, fed through the
// same ROS-free checks the node runs (walker_add_fuzz_test in CMakeLists.txt; walker_ros_utils'
// scripts/fuzz_target.sh builds and runs it). The first byte picks the input, the rest is its
// bytes (a message that does not deserialize is dropped, as roscpp drops it):
//   even  sensor_msgs/JointState     -> walker_control::ControllerLogic::onJointState (stamp
//                                       window, names, sizes, finiteness; an accepted one gives a
//                                       finite torque, at k = 6 and at k = 0)
//   odd   two float64 reconfigure values (k, max_torque) -> walker_control::checkTunables;
//                                       accepted ones give a finite law torque
// Properties checked (abort on violation): no exception escapes, nothing non-finite comes out of
// anything the checks accepted. (The simulator's requests: walker_sim's fuzz_sim_commands.)
#include <sensor_msgs/JointState.h>
#include <walker_control/ros/controller_logic.h>
#include <walker_fuzz_support.h>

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

// roscpp resizes a vector to its length prefix before it checks the bytes are there (a
// JointState claiming 2^29 positions allocates 4 GB in any subscriber: roscpp's own limit, noted
// in the README). The fuzzer walks the prefixes first, so that it explores our checks, not that.
bool jointStateLengthsFit(const std::uint8_t* data, std::size_t size) {
  std::size_t at = 12;  // header: seq, stamp
  auto u32 = [&](std::uint32_t* v) {
    if (at + 4 > size) return false;
    std::memcpy(v, data + at, 4);
    at += 4;
    return true;
  };
  std::uint32_t n = 0;
  if (!u32(&n) || n > size - at) return false;  // frame_id
  at += n;
  if (!u32(&n) || n > (size - at) / 4) return false;  // names: each at least its prefix
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t len = 0;
    if (!u32(&len) || len > size - at) return false;
    at += len;
  }
  for (int array = 0; array < 3; ++array) {  // position, velocity, effort
    if (!u32(&n) || n > (size - at) / 8) return false;
    at += 8 * static_cast<std::size_t>(n);
  }
  return true;
}

void jointState(const std::uint8_t* data, std::size_t size) {
  sensor_msgs::JointState m;
  if (!jointStateLengthsFit(data, size) || !deserialize(data, size, &m)) return;
  for (double k : {0.0, 6.0}) {  // k = 0 times an overflowed eq. (10) was NaN
    walker_control::ControllerOptions o;
    o.law.gain_nm_per_rad = k;
    o.law.max_torque_nm = 20.0;
    walker_control::ControllerLogic logic(o);
    walker_control::HipCommand c;
    std::string why;
    if (logic.onJointState(m, ros::Time(1.7e9), &c, &why))
      require(std::isfinite(c.torque_nm) && std::abs(c.torque_nm) <= 20.0,
              "an answered JointState gives a finite, saturated torque");
  }
}

void reconfigure(const std::uint8_t* data, std::size_t size) {
  if (size < 2 * sizeof(double)) return;
  double k, max_torque;
  std::memcpy(&k, data, sizeof k);
  std::memcpy(&max_torque, data + sizeof k, sizeof max_torque);
  if (!walker_control::checkTunables(k, max_torque).empty()) return;
  walker_control::SelfExcitationConfig c;
  c.gain_nm_per_rad = k;
  c.max_torque_nm = max_torque;
  require(walker_control::SelfExcitationLaw::validate(c).empty(),
          "accepted tunables are a valid law");
  walker_control::SelfExcitationLaw law(c);
  for (double theta3 : {-1.0, 0.0, 0.3, 1.0})
    require(std::isfinite(law.swingThighTorque(theta3)), "accepted tunables give finite torques");
}

// WALKER_FUZZ_SEEDS=DIR: write one valid example of each message to DIR and exit.
void writeSeeds(const std::string& dir) {
  sensor_msgs::JointState j;
  j.header.stamp = ros::Time(1.7e9 - 0.001);
  j.name = {"hip", "inner_knee", "outer_knee"};
  j.position = {0.3, 0.0, 0.5};
  j.velocity = {0.1, 0.0, -0.2};
  j.effort = {1.0, 0.0, 0.0};
  writeSeed(dir, "joint_state", 0, j);
  const double tunables[2] = {6.0, 20.0};
  std::vector<std::uint8_t> b(1 + sizeof tunables, 1);
  std::memcpy(b.data() + 1, tunables, sizeof tunables);
  walker_fuzz::writeSeedBytes(dir, "reconfigure", b);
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
    jointState(body, n);
  else
    reconfigure(body, n);
  return 0;
}
