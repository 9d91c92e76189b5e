#include "walker_sim/ros/ros_messages.h"

#include <Eigen/Geometry>
#include <cstdio>

#include "walker_control/joint_names.h"
#include "walker_sim/closed_loop.h"

namespace walker_sim {
void fillJointState(const WalkerModel& model, const HybridState& state, double hip_torque_nm,
                    sensor_msgs::JointState* msg) {
  if (msg->name.size() != 3) {
    msg->name.assign(walker_control::kWalkerJointNames.begin(),
                     walker_control::kWalkerJointNames.end());
    msg->position.resize(3);
    msg->velocity.resize(3);
    msg->effort.resize(3);
  }
  const walker_control::JointAngles q = jointAngles(model, state.stance, state.theta_rad);
  const walker_control::JointAngles w = jointRates(state.stance, state.omega_radps);
  msg->position[0] = q.hip_rad;
  msg->position[1] = q.inner_knee_rad;
  msg->position[2] = q.outer_knee_rad;
  msg->velocity[0] = w.hip_rad;
  msg->velocity[1] = w.inner_knee_rad;
  msg->velocity[2] = w.outer_knee_rad;
  msg->effort[0] = hip_torque_nm;
  msg->effort[1] = 0.0;
  msg->effort[2] = 0.0;
}

void fillWalkerState(const WalkerModel& model, const WorldGeometry& world, const HybridState& state,
                     const SampleExtras& extras, walker_msgs::WalkerState* msg) {
  msg->phase = state.phase == Phase::kKneeFree ? walker_msgs::WalkerState::PHASE_KNEE_FREE
                                               : walker_msgs::WalkerState::PHASE_KNEE_LOCKED;
  msg->stance_leg = state.stance == Leg::kInner ? walker_msgs::WalkerState::LEG_INNER
                                                : walker_msgs::WalkerState::LEG_OUTER;
  msg->step_index = static_cast<std::uint32_t>(state.step_index);
  for (int i = 0; i < 3; ++i) {
    msg->theta_rad[i] = state.theta_rad[i];
    msg->omega_radps[i] = state.omega_radps[i];
  }
  const Eigen::Vector3d hip = world.hip(state);
  msg->hip_position_m.x = hip.x();
  msg->hip_position_m.y = hip.y();
  msg->hip_position_m.z = hip.z();
  msg->kinetic_energy_j = model.kineticEnergy(state.stance, state.theta_rad, state.omega_radps);
  msg->potential_energy_j = world.potentialEnergy(state);
  msg->hip_torque_nm = extras.hip_torque_nm;
  msg->input_power_paper_w = extras.input_power_paper_w;
  msg->input_power_mechanical_w = extras.input_power_mechanical_w;
  msg->slope_rad = model.parameters().slope_rad;
}

geometry_msgs::Point toPoint(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

walker_ros_utils::FootprintLeg footprintLeg(Leg leg) {
  return leg == Leg::kInner ? walker_ros_utils::FootprintLeg::kInner
                            : walker_ros_utils::FootprintLeg::kOuter;
}

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& pose) {
  geometry_msgs::Transform t;
  t.translation.x = pose.translation().x();
  t.translation.y = pose.translation().y();
  t.translation.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.linear());
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  t.rotation.w = q.w();
  return t;
}

void fillGaitEvent(const GaitEventRecord& r, walker_msgs::GaitEvent* msg) {
  msg->type = toGaitEventType(r.type);  // GaitEvent's constants: ros/gait_event.h
  msg->stance_leg = r.stance == Leg::kInner ? walker_msgs::WalkerState::LEG_INNER
                                            : walker_msgs::WalkerState::LEG_OUTER;
  msg->step_index = static_cast<std::uint32_t>(r.step_index);
  msg->step_length_m = r.type == EventType::kHeelStrike ? r.step_length_m : 0.0;
  msg->step_duration_s = r.type == EventType::kHeelStrike ? r.step_duration_s : 0.0;
  for (int i = 0; i < 3; ++i) {
    msg->theta_rad[i] = r.theta_rad[i];
    msg->omega_before_radps[i] = r.omega_before_radps[i];
    msg->omega_after_radps[i] = r.omega_after_radps[i];
  }
  msg->energy_lost_j = r.energy_lost_j;
  char text[160];
  if (r.type == EventType::kHeelStrike)
    std::snprintf(text, sizeof text, "heel strike: step %d of %.4f m in %.4f s (%s leg stood)",
                  r.step_index, r.step_length_m, r.step_duration_s, legName(r.stance));
  else if (isFailure(r.type))
    std::snprintf(text, sizeof text,
                  "%s at t = %.4f s in step %d (%s leg standing): the walker stops until reset",
                  eventName(r.type), r.time_s, r.step_index, legName(r.stance));
  else
    std::snprintf(text, sizeof text, "%s at t = %.4f s in step %d", eventName(r.type), r.time_s,
                  r.step_index);
  msg->description = text;
}

}  // namespace walker_sim
