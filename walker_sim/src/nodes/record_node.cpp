// walker_record: records topics into a bag, like `rosbag record -O BAG TOPICS...`, but with deep
// subscriber queues: rosbag record's are 100 messages per topic, and on a loaded machine its
// callbacks fall that far behind the suite's 1 kHz topics and lose messages. Here each topic
// holds up to ~queue messages (default 200000, minutes at 1 kHz) while the writer catches up.
//   walker_record [_bag:=BAG] [--queue N] TOPIC...
//     BAG: the private parameter ~bag (record.launch's bag:=), relative to the working directory
//     (ROS_HOME under roslaunch); ".bag" is appended when missing; empty or unset:
//     walker_YYYY-MM-DD-HH-MM-SS.bag. It is written as BAG.active and renamed to BAG when done.
//   walker_record --check-bag-hex xHEX
//     record.launch's check of bag:= while roslaunch reads it, before any node starts (no ROS):
//     HEX is the path's bytes in hex (a command parameter's string is split like a shell's),
//     relative to ROS_HOME. Prints the bag's absolute path (the ~bag it sets), or one line on
//     stderr and exits 1.
// A bag path, topic or option it cannot use is one line and exit status 2 before the bag is
// opened; a failure after (opening, writing, closing, renaming) is one line and exit status 1
// that says where what was recorded is.
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <sys/stat.h>
#include <topic_tools/shape_shifter.h>
#include <unistd.h>
#include <walker_ros_utils/guarded_subscriber.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "walker_sim/ros/bag_path.h"

namespace {
std::atomic<bool> g_stop{false};

struct Recorder {
  rosbag::Bag bag;
  std::mutex mutex;
  std::atomic<unsigned long long> messages{0};

  void write(const std::string& topic,
             const ros::MessageEvent<topic_tools::ShapeShifter const>& event) {
    ros::Time t = event.getReceiptTime();
    if (t < ros::TIME_MIN) t = ros::TIME_MIN;
    std::lock_guard<std::mutex> lock(mutex);
    bag.write(topic, t, event.getConstMessage(), event.getConnectionHeaderPtr());
    ++messages;
  }
};

struct RecordArguments {
  int queue = 200000;
  std::vector<std::string> topics;
};

// The command line (ros::init has taken the remappings and _param:= out of it); false, with one
// line, when it is not one.
bool parseArguments(int argc, char** argv, RecordArguments* args) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--queue" && i + 1 < argc) {
      const std::string value = argv[++i];
      char* end = nullptr;
      errno = 0;
      const long queue = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || errno != 0 || queue < 1 || queue > 10000000) {
        std::fprintf(
            stderr,
            "walker_record: --queue %s: not a whole number of messages from 1 to 10000000\n",
            walker_sim::printablePath(value).c_str());
        return false;
      }
      args->queue = static_cast<int>(queue);
    } else if (a == "-O" || a == "-o") {
      std::fprintf(
          stderr, "walker_record: %s: the bag is the parameter ~bag (_bag:=BAG), not an argument\n",
          a.c_str());
      return false;
    } else
      args->topics.push_back(a);
  }
  if (args->topics.empty()) {
    std::fprintf(stderr, "usage: walker_record [_bag:=BAG] [--queue N] TOPIC...\n");
    return false;
  }
  return true;
}

// False, with one line, when a topic is not a ROS name (resolving it would throw once the bag is
// open).
bool checkTopics(const ros::NodeHandle& nh, const RecordArguments& args) {
  for (const std::string& topic : args.topics) {
    try {
      nh.resolveName(topic);
    } catch (const ros::InvalidNameException& e) {
      ROS_FATAL("walker_record: topic %s: not a ROS name: %s",
                walker_sim::printablePath(topic).c_str(), e.what());
      return false;
    }
  }
  return true;
}

std::string workingDirectory() {
  std::vector<char> buffer(PATH_MAX);
  return getcwd(buffer.data(), buffer.size()) != nullptr ? std::string(buffer.data()) : ".";
}

// The bag's path from ~bag, checked (walker_sim::checkBagPath); false, with one line, when ~bag
// cannot be one.
bool bagPathParameter(std::string* path) {
  ros::NodeHandle private_nh("~");
  XmlRpc::XmlRpcValue value;
  std::string requested;
  if (private_nh.getParam("bag", value)) {
    if (value.getType() != XmlRpc::XmlRpcValue::TypeString) {
      std::ostringstream shown;
      value.write(shown);
      ROS_FATAL("walker_record: ~bag %s: not a path (a string parameter)", shown.str().c_str());
      return false;
    }
    requested = static_cast<std::string>(value);
  }
  if (requested.empty()) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(stamp, sizeof stamp, "walker_%Y-%m-%d-%H-%M-%S.bag", std::localtime(&now));
    requested = stamp;
  }
  const walker_sim::BagPathCheck check = walker_sim::checkBagPath(requested, workingDirectory());
  if (!check.error.empty()) {
    ROS_FATAL("walker_record: ~bag \"%s\": %s", walker_sim::printablePath(requested).c_str(),
              check.error.c_str());
    return false;
  }
  *path = check.path;
  return true;
}

// roslaunch ignores a NAME:=VALUE argument whose value has a newline (rosgraph's REMAP_PATTERN
// ends in ".*"), so such a bag:= reaches the check as no bag:= at all, which would record to the
// default name. It is still on the command line of the roslaunch running the check (the parent).
std::string bagArgumentRoslaunchIgnored() {
  std::ifstream cmdline("/proc/" + std::to_string(getppid()) + "/cmdline", std::ios::binary);
  std::string argument;
  while (std::getline(cmdline, argument, '\0'))
    if (argument.rfind("bag:=", 0) == 0 && argument.find('\n') != std::string::npos)
      return argument.substr(5);
  return "";
}

// walker_record --check-bag-hex xHEX: record.launch's check of bag:= (see the top of this file).
int checkBagArgument(int argc, char** argv) {
  const std::string hex = argc == 3 ? argv[2] : "";
  std::string requested;
  bool ok = hex.size() % 2 == 1 && hex[0] == 'x';
  for (size_t i = 1; ok && i < hex.size(); i += 2) {
    const std::string byte = hex.substr(i, 2);
    char* end = nullptr;
    const long b = std::strtol(byte.c_str(), &end, 16);
    ok = *end == '\0' && std::isxdigit(static_cast<unsigned char>(byte[0]));
    requested += static_cast<char>(b);
  }
  if (!ok) {
    std::fprintf(stderr, "usage: walker_record --check-bag-hex xHEX (HEX: the bag path's bytes)\n");
    return 2;
  }
  const std::string base = walker_sim::rosHomeDirectory();
  const std::string ignored = requested.empty() ? bagArgumentRoslaunchIgnored() : "";
  if (!ignored.empty()) {
    std::fprintf(stderr, "walker_record: bag:=%s: %s (roslaunch ignores such an argument)\n",
                 walker_sim::printablePath(ignored).c_str(),
                 walker_sim::checkBagPath(ignored, base).error.c_str());
    return 1;
  }
  if (requested.empty() || requested[0] != '/') mkdir(base.c_str(), 0777);  // as roslaunch would
  const walker_sim::BagPathCheck check = walker_sim::checkBagPath(requested, base);
  if (!check.error.empty()) {
    std::fprintf(stderr, "walker_record: bag:=%s: %s\n",
                 walker_sim::printablePath(requested).c_str(), check.error.c_str());
    return 1;
  }
  std::fputs(check.path.c_str(), stdout);
  return 0;
}

// The largest message recorded on a topic (walker_ros_utils/message_bounds.h checks each one
// against its declared layout too): the suite's small, fixed-layout topics a few kB, the rest
// (markers, TF, diagnostics, the log) 1 MiB.
walker_ros_utils::MessageLimits topicLimits(const std::string& topic) {
  walker_ros_utils::MessageLimits limits;
  static const char* const kSmall[] = {"/joint_states", "/walker/hip_torque", "/walker/state",
                                       "/walker/gait_event", "/clock"};
  for (const char* small : kSmall)
    if (topic == small) return limits;
  limits.max_message_bytes = 1 << 20;
  limits.max_array_elements = 1 << 20;
  limits.max_string_bytes = 1 << 20;
  return limits;
}

// One deep-queued, any-type subscriber per topic, each writing into the recorder's bag. Every
// publisher is recorded; a message whose bytes do not hold what it declares (or over its
// topic's limit) is not, and a connection that sends nothing else is dropped
// (walker_ros_utils/guarded_subscriber.h).
using RawSubscriber = walker_ros_utils::GuardedSubscriber<topic_tools::ShapeShifter>;
std::vector<RawSubscriber> subscribeAll(ros::NodeHandle& nh, const RecordArguments& args,
                                        Recorder& recorder) {
  std::vector<RawSubscriber> subscribers;
  for (const std::string& topic : args.topics) {
    const std::string resolved = nh.resolveName(topic);
    walker_ros_utils::GuardedSubscriptionOptions options;
    options.topic = resolved;
    options.queue_size = static_cast<uint32_t>(args.queue);
    options.limits = topicLimits(resolved);
    subscribers.emplace_back(nh, options, [&recorder, resolved](const RawSubscriber::Event& e) {
      recorder.write(resolved, e);
      return true;
    });
  }
  return subscribers;
}
}  // namespace

namespace {
// Subscribes and writes until SIGINT (or the master shuts the node down), then writes what the
// queues still hold. Returns why recording stopped early, or "".
std::string record(ros::NodeHandle& nh, const RecordArguments& args, Recorder& recorder,
                   const std::string& path) {
  // On sim time, the receipt times need the clock: wait for it (as rosbag record does).
  while (!g_stop && ros::ok() && !ros::Time::isValid())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::vector<RawSubscriber> subscribers;
  try {
    subscribers = subscribeAll(nh, args, recorder);
  } catch (const std::exception& e) {
    return std::string("cannot subscribe: ") + e.what();
  }
  ROS_INFO("walker_record: recording %zu topics into %s", args.topics.size(), path.c_str());
  // The callbacks run here, not in an AsyncSpinner, whose thread would end the process on a
  // write that throws (a full disk) with the bag still BAG.active.
  std::atomic<bool> spinning{true}, failed{false};
  std::string failure;
  std::thread spinner([&] {
    while (spinning && !failed) {
      try {
        ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.02));
      } catch (const std::exception& e) {
        failure = std::string("cannot write message ") +
                  std::to_string(recorder.messages.load() + 1) + ": " + e.what();
        failed = true;
      }
    }
  });
  while (!g_stop && ros::ok() && !failed)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (ros::ok() && !failed) {
    // Write what the queues hold (unsubscribing would drop it); publishers may still send.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!failed && !ros::getGlobalCallbackQueue()->isEmpty() &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  spinning = false;
  spinner.join();
  subscribers.clear();  // each unsubscribes before roscpp goes down
  ros::shutdown();
  return failure;
}

// One line on stderr. Not ROS_ERROR: after ros::shutdown() rosconsole prints nothing more, and
// these lines say where the recording is.
__attribute__((format(printf, 1, 2))) void sayAfterShutdown(const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::vfprintf(stderr, format, args);
  va_end(args);
  std::fputc('\n', stderr);
}

// Closes the bag and renames BAG.active to BAG; every way this can fail says where the recording
// is. The exit status: 0 when all went well.
int finish(Recorder& recorder, const std::string& path, const std::string& failure) {
  const std::string active = path + ".active";
  const unsigned long long messages = recorder.messages.load();
  try {
    std::lock_guard<std::mutex> lock(recorder.mutex);
    recorder.bag.close();
  } catch (const std::exception& e) {
    sayAfterShutdown(
        "walker_record: cannot close %s: %s%s; its %llu messages are left there unindexed "
        "(`rosbag reindex` recovers those of its finished chunks)",
        active.c_str(), e.what(), failure.empty() ? "" : (" (after: " + failure + ")").c_str(),
        messages);
    return 1;
  }
  if (messages == 0 && !failure.empty()) {
    const bool removed = std::remove(active.c_str()) == 0;
    sayAfterShutdown("walker_record: %s; nothing was recorded%s", failure.c_str(),
                     removed ? (", " + active + " removed").c_str()
                             : (": " + active + " is left behind (empty)").c_str());
    return 1;
  }
  if (std::rename(active.c_str(), path.c_str()) != 0) {
    sayAfterShutdown("walker_record: cannot rename %s to %s: %s; its %llu messages are left in %s",
                     active.c_str(), path.c_str(), std::strerror(errno), messages, active.c_str());
    return 1;
  }
  if (!failure.empty()) {
    sayAfterShutdown("walker_record: %s; the %llu messages before it are in %s", failure.c_str(),
                     messages, path.c_str());
    return 1;
  }
  sayAfterShutdown("walker_record: %llu messages in %s", messages, path.c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "--check-bag-hex") == 0)
    return checkBagArgument(argc, argv);
  ros::init(argc, argv, "walker_record", ros::init_options::NoSigintHandler);
  RecordArguments args;
  if (!parseArguments(argc, argv, &args)) return 2;
  ros::NodeHandle nh;
  std::string path;
  if (!checkTopics(nh, args) || !bagPathParameter(&path)) return 2;
  const std::string active = path + ".active";
  // Never destroyed: the destructor of a bag whose opening or closing failed half-way closes it
  // again and throws (std::terminate, the bag left as BAG.active without a word).
  Recorder& recorder = *new Recorder;
  try {
    recorder.bag.open(active, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    // checkBagPath saw no BAG.active: whatever is there now, the failed open made.
    const bool left = std::remove(active.c_str()) != 0 && errno != ENOENT;
    ROS_FATAL("walker_record: cannot open %s: %s%s", active.c_str(), e.what(),
              left ? "; it is left behind" : "");
    return 1;
  }
  // Our own SIGINT handler (roslaunch's way to stop a node): stop, write what the queues still
  // hold, close and rename the bag. (A shutdown over XML-RPC, rosnode kill, ends at once.)
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  std::string failure;
  try {
    failure = record(nh, args, recorder, path);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  return finish(recorder, path, failure);
}
