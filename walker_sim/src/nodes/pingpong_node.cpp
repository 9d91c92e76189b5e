// walker_pingpong: the bare roscpp round trip, the baseline of walker_suite_bench.
//   walker_pingpong pong              echoes std_msgs/Header from ping to pong (tcpNoDelay)
//   walker_pingpong ping N            sends N pings one after the other; prints round trips/s
// Both serve their subscription from a queue of their own, as walker_sim and walker_control do.
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>

#include <boost/make_shared.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  ros::init(argc, argv, "walker_pingpong", ros::init_options::AnonymousName);
  const std::string role = argc > 1 ? argv[1] : "";
  ros::NodeHandle nh;
  ros::CallbackQueue queue;
  nh.setCallbackQueue(&queue);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  if (role == "pong") {
    ros::Publisher pub = nh.advertise<std_msgs::Header>("pong", 10);
    boost::function<void(const std_msgs::Header::ConstPtr&)> echo =
        [&pub](const std_msgs::Header::ConstPtr& m) { pub.publish(m); };
    ros::Subscriber sub =
        nh.subscribe<std_msgs::Header>("ping", 10, echo, ros::VoidConstPtr(), hints);
    while (ros::ok()) queue.callAvailable(ros::WallDuration(0.1));
    return 0;
  }
  if (role != "ping" || argc < 3) {
    std::fprintf(stderr, "usage: walker_pingpong pong | ping N\n");
    return 2;
  }
  const long n = std::atol(argv[2]);
  ros::Publisher pub = nh.advertise<std_msgs::Header>("ping", 10);
  std::uint32_t got = 0;
  boost::function<void(const std_msgs::Header::ConstPtr&)> receive =
      [&got](const std_msgs::Header::ConstPtr& m) { got = m->seq; };
  ros::Subscriber sub =
      nh.subscribe<std_msgs::Header>("pong", 10, receive, ros::VoidConstPtr(), hints);
  const auto connect_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (ros::ok() && (pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0)) {
    if (std::chrono::steady_clock::now() > connect_deadline) {
      std::fprintf(stderr, "walker_pingpong: no pong node\n");
      return 1;
    }
    queue.callAvailable(ros::WallDuration(0.01));
  }
  const auto start = std::chrono::steady_clock::now();
  long done = 0;
  for (std::uint32_t i = 1; i <= static_cast<std::uint32_t>(n) && ros::ok(); ++i) {
    auto m = boost::make_shared<std_msgs::Header>();
    m->seq = i;
    pub.publish(m);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (got != i && ros::ok() && std::chrono::steady_clock::now() < deadline)
      queue.callAvailable(ros::WallDuration(0.5));
    if (got != i) {
      std::fprintf(stderr, "walker_pingpong: ping %u lost\n", i);
      return 1;
    }
    ++done;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("walker_pingpong: %ld round trips in %.3f s: %.1f per second\n", done, wall,
              done / wall);
  return 0;
}
