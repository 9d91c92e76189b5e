// libFuzzer target for the messages the walker's nodes accept from the ROS network, fed through
// the same ROS-free checks the nodes run (scripts/fuzz_decoder.sh --target messages builds and
// runs it). The first byte picks the message, the rest is its ROS serialization (a message that
// does not deserialize is dropped, as roscpp drops it):
//   0  walker_msgs/HipTorque   -> walker_sim::checkCommand (real time and lockstep rules)
//   1  sensor_msgs/JointState  -> walker_control::ControllerLogic::onJointState (stamp window,
//                                 names, sizes, finiteness; an accepted one gives a finite torque,
//                                 at k = 6 and at k = 0)
//   2  walker_msgs/Reset request -> walker_sim::whyNotIntegrable; an accepted state is reset into
//                                 the simulator and integrated 5 ms: the state stays finite
//   3  two float64 reconfigure values (k, max_torque) -> walker_control::checkTunables; accepted
//                                 ones give a finite law torque
// Properties checked (abort on violation): no exception escapes, nothing non-finite comes out of
// anything the checks accepted.
#include <ros/serialization.h>
#include <sensor_msgs/JointState.h>
#include <walker_control/ros/controller_logic.h>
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
template <typename M>
bool deserialize(const std::uint8_t* data, std::size_t size, M* msg) {
  try {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(data),
                                       static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(stream, *msg);
    return true;
  } catch (const ros::serialization::StreamOverrunException&) {
    return false;
  }
}

void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_messages: property violated: %s\n", what);
    std::abort();
  }
}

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

template <typename M>
void writeSeed(const std::string& dir, const char* name, std::uint8_t kind, const M& msg) {
  const std::uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<std::uint8_t> buffer(n + 1);
  buffer[0] = kind;
  ros::serialization::OStream stream(buffer.data() + 1, n);
  ros::serialization::serialize(stream, msg);
  FILE* f = std::fopen((dir + "/" + name).c_str(), "wb");
  if (!f) return;
  std::fwrite(buffer.data(), 1, buffer.size(), f);
  std::fclose(f);
}

// WALKER_FUZZ_SEEDS=DIR: write one valid example of each message to DIR and exit.
void writeSeeds(const std::string& dir) {
  walker_msgs::HipTorque t;
  t.header.stamp = ros::Time(1.7e9 - 0.001);
  t.torque_nm = 2.5;
  writeSeed(dir, "hip_torque", 0, t);
  sensor_msgs::JointState j;
  j.header.stamp = ros::Time(1.7e9 - 0.001);
  j.name = {"hip", "inner_knee", "outer_knee"};
  j.position = {0.3, 0.0, 0.5};
  j.velocity = {0.1, 0.0, -0.2};
  j.effort = {1.0, 0.0, 0.0};
  writeSeed(dir, "joint_state", 1, j);
  walker_msgs::Reset::Request r;
  r.mode = walker_msgs::Reset::Request::MODE_STATE;
  const walker_sim::HybridState s = walker_sim::paperInitialState(model(), 0.22);
  for (int i = 0; i < 3; ++i) {
    r.theta_rad[i] = s.theta_rad[i];
    r.omega_radps[i] = s.omega_radps[i];
  }
  writeSeed(dir, "reset_state", 2, r);
  const double tunables[2] = {6.0, 20.0};
  std::vector<std::uint8_t> b(1 + sizeof tunables, 3);
  std::memcpy(b.data() + 1, tunables, sizeof tunables);
  FILE* f = std::fopen((dir + "/reconfigure").c_str(), "wb");
  if (f) {
    std::fwrite(b.data(), 1, b.size(), f);
    std::fclose(f);
  }
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("WALKER_FUZZ_SEEDS")) {
    writeSeeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 4) {
    case 0:
      hipTorque(body, n);
      break;
    case 1:
      jointState(body, n);
      break;
    case 2:
      resetRequest(body, n);
      break;
    default:
      reconfigure(body, n);
  }
  return 0;
}
