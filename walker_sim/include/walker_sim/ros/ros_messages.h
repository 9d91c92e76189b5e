// Filling the suite's messages from the core's state and events (the simulation node's only
// mapping code). Joint names and senses: docs/conventions.md.
#pragma once

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Transform.h>
#include <sensor_msgs/JointState.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_msgs/WalkerState.h>
#include <walker_ros_utils/gait_markers.h>

#include "walker_sim/ros/gait_event.h"
#include "walker_sim/ros/world_geometry.h"
#include "walker_sim/simulator.h"

namespace walker_sim {
// Names hip, inner_knee, outer_knee; position (rad) and velocity (rad/s) as the encoders would
// read them; effort (N m): the hip motor torque on hip, 0 on the passive knees.
void fillJointState(const WalkerModel& model, const HybridState& state, double hip_torque_nm,
                    sensor_msgs::JointState* msg);

void fillWalkerState(const WalkerModel& model, const WorldGeometry& world, const HybridState& state,
                     const SampleExtras& extras, walker_msgs::WalkerState* msg);

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& pose);
geometry_msgs::Point toPoint(const Eigen::Vector3d& p);
// The gait view's footprint of a leg (walker_ros_utils/gait_markers.h).
walker_ros_utils::FootprintLeg footprintLeg(Leg leg);

// Everything but the header; the type is the core's (GaitEvent's constants: ros/gait_event.h).
void fillGaitEvent(const GaitEventRecord& record, walker_msgs::GaitEvent* msg);

}  // namespace walker_sim
