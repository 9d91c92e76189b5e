// From the core's floor frame (the paper's coordinates relative to the stance foot) to the ROS
// world frame of docs/conventions.md (REP 103: x forward = the paper's -x, z up; the floor
// descends along +x on a slope). ROS-free (Eigen only).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "walker_sim/hybrid_state.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
class WorldGeometry {
 public:
  explicit WorldGeometry(const WalkerModel& model) : model_(model) {}

  double slope() const { return model_.parameters().slope_rad; }

  // A point given in the floor frame relative to the stance foot (x along the floor in the
  // paper's sense, y along the floor's normal), with the stance foot at stance_foot_m along the
  // floor from the world origin.
  Eigen::Vector3d toWorld(double stance_foot_m, const Vector2& floor_point) const;
  // A point of the floor, s metres along it in the walking direction from the world origin.
  Eigen::Vector3d floorPoint(double s_m) const { return toWorld(s_m, Vector2::Zero()); }
  // The floor's direction (walking sense) and its upward normal, in the world frame.
  Eigen::Vector3d floorDirection() const;
  Eigen::Vector3d floorNormal() const;

  // Absolute paper angle (from the floor's downward normal) of the outer thighs.
  double outerThighAngle(const HybridState& s) const;
  // base_link in the world: the hip axis, oriented like the outer thighs (z from knee to hip).
  Eigen::Isometry3d basePose(const HybridState& s) const;

  Eigen::Vector3d hip(const HybridState& s) const;
  Eigen::Vector3d swingTip(const HybridState& s) const;
  Eigen::Vector3d stanceFoot(const HybridState& s) const { return floorPoint(s.stance_foot_m); }

  // Total potential energy, zero at world z = 0 (the start foot's height).
  double potentialEnergy(const HybridState& s) const;

 private:
  const WalkerModel& model_;
};

}  // namespace walker_sim
