// libFuzzer target for walker_ros_utils' message bounds (message_bounds.h): the check that every
// guarded subscription (the controller, the simulator, the driver, walker_state_publisher, the
// recorder) and fit --bag's bag reader run on a message's bytes before roscpp builds it
// (walker_add_fuzz_test in CMakeLists.txt; scripts/fuzz_target.sh builds and runs it). The first
// byte picks the type, the rest is the serialised message:
//   0 sensor_msgs/JointState  1 walker_msgs/HipTorque  2 walker_msgs/WalkerState
//   3 walker_msgs/GaitEvent   4 visualization_msgs/MarkerArray
// Properties checked (abort on violation): the check never crashes or throws; a message it accepts
// deserialises without a stream overrun (the bytes hold what they declare) and allocates no block
// larger than 16 x its size + 4 KiB while it is built (the largest ratio seen is printed at exit);
// a message it refuses is never built. Run with -malloc_limit_mb so that any allocation of the
// deserialiser that the check should have prevented also fails loudly.
#include <sensor_msgs/JointState.h>
#include <visualization_msgs/MarkerArray.h>
#include <walker_fuzz_support.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_msgs/HipTorque.h>
#include <walker_msgs/WalkerState.h>
#include <walker_ros_utils/message_bounds.h>

#include <sanitizer/allocator_interface.h>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {
using walker_fuzz::require;
using walker_fuzz::writeSeed;

thread_local bool g_tracking = false;
thread_local std::size_t g_largest = 0;
double g_worst_ratio = 0.0;
std::size_t g_worst_size = 0, g_worst_block = 0;
}  // namespace

namespace {
// The sanitizer's allocation hook: the largest block allocated while a message is built.
void onMalloc(const volatile void*, std::size_t n) {
  if (g_tracking && n > g_largest) g_largest = n;
}
void onFree(const volatile void*) {}

walker_ros_utils::MessageLimits limitsFor(int type) {
  walker_ros_utils::MessageLimits limits;  // the nodes' 4096 bytes
  if (type == 4) {                         // the recorder's larger topics
    limits.max_message_bytes = 1 << 20;
    limits.max_array_elements = 1 << 20;
    limits.max_string_bytes = 1 << 20;
  }
  return limits;
}

template <class M>
void fuzzType(int type, const std::uint8_t* data, std::size_t size) {
  static const walker_ros_utils::MessageSchema schema = walker_ros_utils::MessageSchema::parse(
      ros::message_traits::datatype<M>(), ros::message_traits::definition<M>());
  std::string why;
  try {
    why = schema.check(data, size, limitsFor(type));
  } catch (...) {
    require(false, "the check threw");
  }
  if (!why.empty()) return;  // refused: never built
  M msg;
  g_largest = 0;
  g_tracking = true;
  bool overrun = false;
  try {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(data),
                                       static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(stream, msg);
    overrun = stream.getLength() != 0;  // the check demands the message end where the bytes end
  } catch (const ros::serialization::StreamOverrunException&) {
    overrun = true;
  }
  g_tracking = false;
  require(!overrun, "an accepted message did not deserialise to exactly its bytes");
  require(g_largest <= 16 * size + 4096, "an accepted message allocated more than 16 x its size");
  const double ratio = static_cast<double>(g_largest) / static_cast<double>(size > 0 ? size : 1);
  if (ratio > g_worst_ratio) {
    g_worst_ratio = ratio;
    g_worst_size = size;
    g_worst_block = g_largest;
  }
}

void report() {
  std::fprintf(
      stderr,
      "fuzz_bounds: largest block built from an accepted message: %zu bytes for a %zu-byte "
      "message (%.2f x its size)\n",
      g_worst_block, g_worst_size, g_worst_ratio);
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  walker_fuzz::writeSeedsIfAsked([](const std::string& dir) {
    sensor_msgs::JointState js;
    js.name = {"hip", "inner_knee", "outer_knee"};
    js.position = {0.1, 0.0, 0.2};
    js.velocity = {1.0, 0.0, -1.0};
    js.effort = {2.0};
    writeSeed(dir, "joint_state", 0, js);
    walker_msgs::HipTorque t;
    t.torque_nm = 1.5;
    t.header.frame_id = "world";
    writeSeed(dir, "hip_torque", 1, t);
    writeSeed(dir, "walker_state", 2, walker_msgs::WalkerState());
    walker_msgs::GaitEvent e;
    e.description = "heel strike";
    writeSeed(dir, "gait_event", 3, e);
    visualization_msgs::MarkerArray a;
    a.markers.resize(2);
    a.markers[0].points.resize(3);
    a.markers[1].text = "phase 1";
    writeSeed(dir, "markers", 4, a);
  });
  __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);
  std::atexit(report);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 5) {
    case 0:
      fuzzType<sensor_msgs::JointState>(0, body, n);
      break;
    case 1:
      fuzzType<walker_msgs::HipTorque>(1, body, n);
      break;
    case 2:
      fuzzType<walker_msgs::WalkerState>(2, body, n);
      break;
    case 3:
      fuzzType<walker_msgs::GaitEvent>(3, body, n);
      break;
    case 4:
      fuzzType<visualization_msgs::MarkerArray>(4, body, n);
      break;
  }
  return 0;
}
