// walker_test_flood: a foreign publisher of walker/hip_torque at the highest rate this process can
// manage, for the rostests command_flood and command_flood_open.
//   walker_test_flood SECONDS TORQUE_NM [nan]
// publishes HipTorque (TORQUE_NM, or NaN) stamped now as fast as it can for SECONDS of wall time,
// then prints "flood: N messages in S s (R messages/s), M to connected subscribers" and exits.
#include <ros/ros.h>
#include <walker_msgs/HipTorque.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  ros::init(argc, argv, "walker_test_flood");
  if (argc < 3) {
    std::fprintf(stderr, "usage: walker_test_flood SECONDS TORQUE_NM [nan]\n");
    return 2;
  }
  const double seconds = std::atof(argv[1]);
  walker_msgs::HipTorque msg;
  msg.torque_nm = argc > 3 && std::string(argv[3]) == "nan" ? std::nan("") : std::atof(argv[2]);
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<walker_msgs::HipTorque>("walker/hip_torque", 1000);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  unsigned long long sent = 0, to_subscribers = 0;
  while (ros::ok() && std::chrono::steady_clock::now() < end) {
    msg.header.stamp = ros::Time::now();
    const bool connected = pub.getNumSubscribers() > 0;
    pub.publish(msg);
    ++sent;
    if (connected) ++to_subscribers;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("flood: %llu messages in %.3f s (%.0f messages/s), %llu to connected subscribers\n",
              sent, wall, sent / wall, to_subscribers);
  std::fflush(stdout);
  return 0;
}
