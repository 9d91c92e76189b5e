#include "walker_sim/ros/world_geometry.h"

#include <cmath>

#include "walker_sim/constants.h"

namespace walker_sim {

Eigen::Vector3d WorldGeometry::floorDirection() const {
  return Eigen::Vector3d(std::cos(slope()), 0.0, -std::sin(slope()));
}

Eigen::Vector3d WorldGeometry::floorNormal() const {
  return Eigen::Vector3d(std::sin(slope()), 0.0, std::cos(slope()));
}

Eigen::Vector3d WorldGeometry::toWorld(double stance_foot_m, const Vector2& p) const {
  // Forward along the floor is the paper's -x; up along the floor's normal is its +y.
  return (stance_foot_m - p.x()) * floorDirection() + p.y() * floorNormal();
}

double WorldGeometry::outerThighAngle(const HybridState& s) const {
  return s.stance == Leg::kOuter ? s.theta_rad[0] - kPi : s.theta_rad[1];
}

Eigen::Isometry3d WorldGeometry::basePose(const HybridState& s) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = hip(s);
  // A positive paper angle is a positive rotation about +y; the floor's normal is tilted by the
  // slope the same way.
  pose.linear() =
      Eigen::AngleAxisd(slope() + outerThighAngle(s), Eigen::Vector3d::UnitY()).toRotationMatrix();
  return pose;
}

Eigen::Vector3d WorldGeometry::hip(const HybridState& s) const {
  return toWorld(s.stance_foot_m, model_.hipPosition(s.stance, s.theta_rad));
}

Eigen::Vector3d WorldGeometry::swingTip(const HybridState& s) const {
  return toWorld(s.stance_foot_m, model_.swingTipPosition(s.stance, s.theta_rad));
}

double WorldGeometry::potentialEnergy(const HybridState& s) const {
  return model_.potentialEnergy(s.stance, s.theta_rad) +
         model_.footPotentialEnergy(s.stance_foot_m);
}

}  // namespace walker_sim
