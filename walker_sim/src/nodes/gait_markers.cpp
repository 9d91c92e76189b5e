#include "walker_sim/ros/gait_markers.h"

#include <Eigen/Geometry>

namespace walker_sim {
namespace {
enum MarkerId { kFloor = 0, kFootprints, kHipPath, kTipPath, kText, kCount };

geometry_msgs::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

std_msgs::ColorRGBA colour(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

// The URDF's leg colours (walker_description): inner orange, outer blue.
const std_msgs::ColorRGBA kInnerColour = colour(1.0f, 0.35f, 0.0f);
const std_msgs::ColorRGBA kOuterColour = colour(0.0f, 0.45f, 1.0f);
}  // namespace

GaitMarkers::GaitMarkers(const WorldGeometry& world, const std::string& frame, int path_points,
                         int footprints)
    : world_(world), frame_(frame), path_points_(path_points), footprints_(footprints) {
  array_.markers.resize(kCount);
  const char* names[kCount] = {"floor", "footprints", "hip_path", "swing_tip_path", "text"};
  for (int i = 0; i < kCount; ++i) {
    visualization_msgs::Marker& m = array_.markers[i];
    m.header.frame_id = frame_;
    m.ns = names[i];
    m.id = 0;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.frame_locked = false;
  }
  visualization_msgs::Marker& floor = array_.markers[kFloor];
  floor.type = visualization_msgs::Marker::CUBE;
  floor.color = colour(0.75f, 0.75f, 0.72f, 0.9f);
  floor.scale.x = 12.0;
  floor.scale.y = 0.6;
  floor.scale.z = 0.01;

  visualization_msgs::Marker& feet = array_.markers[kFootprints];
  feet.type = visualization_msgs::Marker::CUBE_LIST;
  feet.scale.x = 0.06;
  feet.scale.y = 0.05;
  feet.scale.z = 0.004;
  feet.color = colour(1, 1, 1);

  visualization_msgs::Marker& hip = array_.markers[kHipPath];
  hip.type = visualization_msgs::Marker::LINE_STRIP;
  hip.scale.x = 0.006;
  hip.color = colour(0.9f, 0.9f, 0.2f);

  visualization_msgs::Marker& tip = array_.markers[kTipPath];
  tip.type = visualization_msgs::Marker::LINE_LIST;
  tip.scale.x = 0.005;
  tip.color = colour(0.2f, 0.9f, 0.3f);

  visualization_msgs::Marker& text = array_.markers[kText];
  text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  text.scale.z = 0.05;
  text.color = colour(1, 1, 1);
}

void GaitMarkers::clear() {
  hip_path_.clear();
  tip_segments_.clear();
  footprints_list_.clear();
  have_tip_ = false;
  tip_step_ = -1;
  cleared_ = true;
}

void GaitMarkers::addSample(const HybridState& s) {
  hip_path_.push_back(world_.hip(s));
  while (hip_path_.size() > path_points_) hip_path_.pop_front();
  const Eigen::Vector3d tip = world_.swingTip(s);
  if (have_tip_ && tip_step_ == s.step_index) {
    tip_segments_.push_back(last_tip_);
    tip_segments_.push_back(tip);
    while (tip_segments_.size() > 2 * path_points_) {
      tip_segments_.pop_front();
      tip_segments_.pop_front();
    }
  }
  last_tip_ = tip;
  have_tip_ = true;
  tip_step_ = s.step_index;
}

void GaitMarkers::addFootprint(double along_floor_m, Leg leg) {
  if (footprints_ == 0) return;
  footprints_list_.push_back(Footprint{along_floor_m, leg});
  while (footprints_list_.size() > footprints_) footprints_list_.pop_front();
}

const visualization_msgs::MarkerArray& GaitMarkers::build(const HybridState& s,
                                                          const ros::Time& stamp,
                                                          const std::string& text) {
  for (auto& m : array_.markers) m.header.stamp = stamp;
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(world_.slope(), Eigen::Vector3d::UnitY()));

  // The floor: a thin slab whose top face is the floor plane, centred under the stance foot.
  visualization_msgs::Marker& floor = array_.markers[kFloor];
  const Eigen::Vector3d centre =
      world_.floorPoint(s.stance_foot_m) - 0.5 * floor.scale.z * world_.floorNormal();
  floor.pose.position = point(centre);
  floor.pose.orientation.x = tilt.x();
  floor.pose.orientation.y = tilt.y();
  floor.pose.orientation.z = tilt.z();
  floor.pose.orientation.w = tilt.w();

  visualization_msgs::Marker& feet = array_.markers[kFootprints];
  feet.pose.orientation = floor.pose.orientation;
  feet.points.clear();
  feet.colors.clear();
  for (const Footprint& f : footprints_list_) {
    // CUBE_LIST points are in the marker's (tilted) pose frame: along the floor, on it.
    const double c = f.along_m;
    const double side = f.leg == Leg::kInner ? 0.0 : 0.12;
    for (double y : {side, -side}) {
      geometry_msgs::Point p;
      p.x = c;
      p.y = y;
      p.z = 0.002;
      feet.points.push_back(p);
      feet.colors.push_back(f.leg == Leg::kInner ? kInnerColour : kOuterColour);
      if (side == 0.0) break;
    }
  }
  if (feet.points.empty())
    feet.action = visualization_msgs::Marker::DELETE;
  else
    feet.action = visualization_msgs::Marker::ADD;

  visualization_msgs::Marker& hip = array_.markers[kHipPath];
  hip.points.clear();
  for (const auto& p : hip_path_) hip.points.push_back(point(p));
  hip.action =
      hip.points.size() >= 2 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;

  visualization_msgs::Marker& tip = array_.markers[kTipPath];
  tip.points.clear();
  for (const auto& p : tip_segments_) tip.points.push_back(point(p));
  tip.action =
      tip.points.size() >= 2 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;

  visualization_msgs::Marker& label = array_.markers[kText];
  label.pose.position = point(world_.hip(s) + Eigen::Vector3d(0.0, 0.0, 0.25));
  label.text = text;
  cleared_ = false;
  return array_;
}

}  // namespace walker_sim
