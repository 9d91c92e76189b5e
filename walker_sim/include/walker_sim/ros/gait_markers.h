// The rviz gait view's markers (walker/markers, visualization_msgs/MarkerArray, frame world):
// the floor with its slope, the footprints, the swing tip's and the hip's paths and a text with
// phase, step and speed above the hip.
#pragma once

#include <visualization_msgs/MarkerArray.h>

#include <deque>
#include <string>

#include "walker_sim/ros/world_geometry.h"

namespace walker_sim {
class GaitMarkers {
 public:
  GaitMarkers(const WorldGeometry& world, const std::string& frame, int path_points,
              int footprints);

  // Path points (call every path sample period).
  void addSample(const HybridState& state);
  // A footprint where a foot lands (heel strike) or stands at a reset.
  void addFootprint(double along_floor_m, Leg leg);
  void clear();

  // text: a line or two shown above the hip.
  const visualization_msgs::MarkerArray& build(const HybridState& state, const ros::Time& stamp,
                                               const std::string& text);

 private:
  struct Footprint {
    double along_m;
    Leg leg;
  };
  const WorldGeometry& world_;
  std::string frame_;
  std::size_t path_points_;
  std::size_t footprints_;
  std::deque<Eigen::Vector3d> hip_path_;
  // Swing tip segments: pairs of points of the same step (no jump at heel strike).
  std::deque<Eigen::Vector3d> tip_segments_;
  bool have_tip_ = false;
  int tip_step_ = -1;
  Eigen::Vector3d last_tip_;
  std::deque<Footprint> footprints_list_;
  visualization_msgs::MarkerArray array_;
  bool cleared_ = true;
};

}  // namespace walker_sim
