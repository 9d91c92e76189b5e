#include "walker_ros_utils/gait_markers.h"

#include <cmath>

namespace walker_ros_utils {
namespace {
enum MarkerId { kFloor = 0, kFootprints, kHipPath, kTipPath, kText, kCount };

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point q;
  q.x = x;
  q.y = y;
  q.z = z;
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

GaitMarkers::GaitMarkers(const std::string& frame, int path_points, int footprints,
                         double slope_rad)
    : frame_(frame),
      path_points_(static_cast<std::size_t>(path_points > 0 ? path_points : 0)),
      footprints_(static_cast<std::size_t>(footprints > 0 ? footprints : 0)),
      slope_rad_(slope_rad) {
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

geometry_msgs::Point GaitMarkers::floorPoint(double along_m) const {
  // The floor's direction (walking sense): +x turned down by the slope about +y.
  return point(along_m * std::cos(slope_rad_), 0.0, -along_m * std::sin(slope_rad_));
}

void GaitMarkers::clear() {
  hip_path_.clear();
  tip_segments_.clear();
  footprints_list_.clear();
  have_tip_ = false;
  tip_step_ = -1;
}

void GaitMarkers::addSample(const geometry_msgs::Point& hip, const geometry_msgs::Point& tip,
                            long step_index) {
  hip_path_.push_back(hip);
  while (hip_path_.size() > path_points_) hip_path_.pop_front();
  if (have_tip_ && tip_step_ == step_index) {
    tip_segments_.push_back(last_tip_);
    tip_segments_.push_back(tip);
    while (tip_segments_.size() > 2 * path_points_) {
      tip_segments_.pop_front();
      tip_segments_.pop_front();
    }
  }
  last_tip_ = tip;
  have_tip_ = true;
  tip_step_ = step_index;
}

void GaitMarkers::addFootprint(double along_floor_m, FootprintLeg leg) {
  if (footprints_ == 0) return;
  footprints_list_.push_back(Footprint{along_floor_m, leg});
  while (footprints_list_.size() > footprints_) footprints_list_.pop_front();
}

const visualization_msgs::MarkerArray& GaitMarkers::build(const geometry_msgs::Point& hip_now,
                                                          double stance_foot_along_m,
                                                          const ros::Time& stamp,
                                                          const std::string& text) {
  for (auto& m : array_.markers) m.header.stamp = stamp;

  // The floor: a thin slab whose top face is the floor plane, centred under the stance foot; the
  // slope a rotation about +y (its upward normal: (sin, 0, cos)).
  visualization_msgs::Marker& floor = array_.markers[kFloor];
  const geometry_msgs::Point on_floor = floorPoint(stance_foot_along_m);
  const double half = 0.5 * floor.scale.z;
  floor.pose.position = point(on_floor.x - half * std::sin(slope_rad_), on_floor.y,
                              on_floor.z - half * std::cos(slope_rad_));
  floor.pose.orientation.x = 0.0;
  floor.pose.orientation.y = std::sin(0.5 * slope_rad_);
  floor.pose.orientation.z = 0.0;
  floor.pose.orientation.w = std::cos(0.5 * slope_rad_);

  visualization_msgs::Marker& feet = array_.markers[kFootprints];
  feet.pose.orientation = floor.pose.orientation;
  feet.points.clear();
  feet.colors.clear();
  for (const Footprint& f : footprints_list_) {
    // CUBE_LIST points are in the marker's (tilted) pose frame: along the floor, on it.
    const double c = f.along_m;
    const double side = f.leg == FootprintLeg::kInner ? 0.0 : 0.12;
    for (double y : {side, -side}) {
      geometry_msgs::Point p;
      p.x = c;
      p.y = y;
      p.z = 0.002;
      feet.points.push_back(p);
      feet.colors.push_back(f.leg == FootprintLeg::kInner ? kInnerColour : kOuterColour);
      if (side == 0.0) break;
    }
  }
  if (feet.points.empty())
    feet.action = visualization_msgs::Marker::DELETE;
  else
    feet.action = visualization_msgs::Marker::ADD;

  visualization_msgs::Marker& hip = array_.markers[kHipPath];
  hip.points.assign(hip_path_.begin(), hip_path_.end());
  hip.action =
      hip.points.size() >= 2 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;

  visualization_msgs::Marker& tip = array_.markers[kTipPath];
  tip.points.assign(tip_segments_.begin(), tip_segments_.end());
  tip.action =
      tip.points.size() >= 2 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;

  visualization_msgs::Marker& label = array_.markers[kText];
  label.pose.position = point(hip_now.x, hip_now.y, hip_now.z + 0.25);
  label.text = text;
  return array_;
}

}  // namespace walker_ros_utils
