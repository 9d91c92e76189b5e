// walker_gait_estimator: the GaitEstimatorNodelet in a process of its own (a nodelet::Loader), like
// pointcloud_to_laserscan's node. Exits with 1 when the nodelet does not start (bad parameters, a
// bad robot_description), after the one FATAL line in which the nodelet says why.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "walker_gait_estimator");
  nodelet::Loader loader(false);
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string my_argv(argv + 1, argv + argc);
  bool loaded = false;
  try {
    loaded = loader.load(ros::this_node::getName(), "walker_control/GaitEstimatorNodelet",
                         remappings, my_argv);
  } catch (const std::exception&) {
    // The nodelet said why in one FATAL line (its onInit); roscpp has shut down with its
    // NodeHandles, so nothing logged here would be printed.
    return 1;
  }
  if (!loaded) {
    ROS_FATAL(
        "walker_gait_estimator did not start: the nodelet walker_control/GaitEstimatorNodelet "
        "could not be loaded (see the error above)");
    return 1;
  }
  ros::spin();
  return 0;
}
