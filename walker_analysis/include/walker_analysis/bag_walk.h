// A recorded walk's joint angles from a rosbag (library walker_analysis_bag, on rosbag_storage and
// sensor_msgs; linked by walker_analysis and its tests only: walker_analysis_studies stays
// ROS-free).
#pragma once

#include <string>
#include <vector>

#include "walker_analysis/bag_steps.h"
#include "walker_analysis/recorded_walk.h"

namespace walker_sim {
namespace analysis {
// The URDF's joint names the samples need (docs/conventions.md): hip, inner_knee, outer_knee.
const std::vector<std::string>& walkerJointNames();

// Every sensor_msgs/JointState of `topic` in the bag at `path`, in the order recorded, its time
// the header stamp (the bag's receive time when the stamp is 0). Other joints are ignored.
// Throws std::invalid_argument naming --bag and the file, or the topic: no such file or not a
// bag, no such topic (with the bag's topics), a message without one of the walker's joints (the
// names found and the ones needed), fewer positions than names, a non-finite angle (the
// message's number and time).
std::vector<JointSample> readJointStatesBag(const std::string& path, const std::string& topic);

// The HEEL_STRIKE walker_msgs/GaitEvents of `topic` in the bag at `path`, in the order recorded,
// their time the header stamp; none when the bag has no such topic. Throws std::invalid_argument
// naming --bag and the file or topic: not a bag, a message of another type or that does not
// decode, a non-finite time, length or duration, a stance leg other than inner or outer.
std::vector<RecordedHeelStrike> readGaitEventsBag(const std::string& path,
                                                  const std::string& topic);

}  // namespace analysis
}  // namespace walker_sim
