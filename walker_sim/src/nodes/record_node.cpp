// walker_record: records topics into a bag, like `rosbag record -O BAG TOPICS...`, but with deep
// subscriber queues: rosbag record's are 100 messages per topic, and on a loaded machine its
// callbacks fall that far behind the suite's 1 kHz topics and lose messages. Here each topic
// holds up to ~queue messages (default 200000, minutes at 1 kHz) while the writer catches up.
//   walker_record -O BAG [--queue N] TOPIC...     BAG is written as BAG.active, renamed when done
//   walker_record -o PREFIX [--queue N] TOPIC...  PREFIX_YYYY-MM-DD-HH-MM-SS.bag
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>
#include <walker_ros_utils/guarded_subscriber.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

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
  std::string path;
  int queue = 200000;
  std::vector<std::string> topics;
};

// The command line; false (with the usage printed) when it is not one.
bool parseArguments(int argc, char** argv, RecordArguments* args) {
  std::string& path = args->path;
  int& queue = args->queue;
  std::vector<std::string>& topics = args->topics;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-O" && i + 1 < argc)
      path = argv[++i];
    else if (a == "-o" && i + 1 < argc) {
      char stamp[32];
      const std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "_%Y-%m-%d-%H-%M-%S", std::localtime(&now));
      path = std::string(argv[++i]) + stamp;
    } else if (a == "--queue" && i + 1 < argc)
      queue = std::atoi(argv[++i]);
    else
      topics.push_back(a);
  }
  if (path.empty() || topics.empty() || queue < 1) {
    std::fprintf(stderr, "usage: walker_record -O BAG | -o PREFIX [--queue N] TOPIC...\n");
    return false;
  }
  if (path.size() < 4 || path.compare(path.size() - 4, 4, ".bag") != 0) path += ".bag";
  return true;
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

int main(int argc, char** argv) {
  ros::init(argc, argv, "walker_record", ros::init_options::NoSigintHandler);
  RecordArguments args;
  if (!parseArguments(argc, argv, &args)) return 2;
  const std::string& path = args.path;
  Recorder recorder;
  try {
    recorder.bag.open(path + ".active", rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    ROS_FATAL("walker_record: cannot open %s.active: %s", path.c_str(), e.what());
    return 1;
  }
  // Our own SIGINT handler (roslaunch's way to stop a node): stop, write what the queues still
  // hold, close and rename the bag. (A shutdown over XML-RPC, rosnode kill, ends at once.)
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  ros::NodeHandle nh;
  // On sim time, the receipt times need the clock: wait for it (as rosbag record does).
  while (!g_stop && ros::ok() && !ros::Time::isValid())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::vector<RawSubscriber> subscribers = subscribeAll(nh, args, recorder);
  ROS_INFO("walker_record: recording %zu topics into %s", args.topics.size(), path.c_str());
  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (!g_stop && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (ros::ok()) {
    // Write what the queues hold (unsubscribing would drop it); publishers may still send.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!ros::getGlobalCallbackQueue()->isEmpty() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  spinner.stop();
  subscribers.clear();  // each unsubscribes before roscpp goes down
  ros::shutdown();
  {
    std::lock_guard<std::mutex> lock(recorder.mutex);
    recorder.bag.close();
  }
  if (std::rename((path + ".active").c_str(), path.c_str()) != 0) {
    ROS_ERROR("walker_record: cannot rename %s.active to %s", path.c_str(), path.c_str());
    return 1;
  }
  ROS_INFO("walker_record: %llu messages in %s", recorder.messages.load(), path.c_str());
  return 0;
}
