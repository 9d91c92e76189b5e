// The rviz gait view's markers (walker/markers, visualization_msgs/MarkerArray): the floor with
// its slope, the footprints, the swing tip's and the hip's paths and a text above the hip. The one
// implementation (library walker_gait_markers) of the simulator's markers (walker_sim, from its
// ground truth) and walker_gait_estimator's (walker_control, from the leg odometry alone, as on
// the robot). Points are given in the markers' frame (REP 103: x forward, z up); the floor passes
// through its origin, descending along +x by the slope (0: the frame's x-y plane).
#pragma once

#include <geometry_msgs/Point.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

namespace walker_ros_utils {
// Which leg a footprint is of: the URDF's leg colours (walker_description), inner orange, outer
// blue (the inner legs: one footprint in the middle, the outer: one either side).
enum class FootprintLeg : std::uint8_t { kInner, kOuter };

class GaitMarkers {
 public:
  GaitMarkers(const std::string& frame, int path_points, int footprints, double slope_rad = 0.0);

  // A point of the floor, along_m along it in the walking direction from the frame's origin.
  geometry_msgs::Point floorPoint(double along_m) const;

  // Path points (call every path sample period); a new step_index starts a new swing tip path.
  void addSample(const geometry_msgs::Point& hip, const geometry_msgs::Point& swing_tip,
                 long step_index);
  // A footprint where a foot lands (heel strike) or stands at a reset, along the floor.
  void addFootprint(double along_floor_m, FootprintLeg leg);
  void clear();

  // The floor centred under the stance foot (along the floor); text: a line or two above the hip.
  const visualization_msgs::MarkerArray& build(const geometry_msgs::Point& hip,
                                               double stance_foot_along_m, const ros::Time& stamp,
                                               const std::string& text);

 private:
  struct Footprint {
    double along_m;
    FootprintLeg leg;
  };
  std::string frame_;
  std::size_t path_points_;
  std::size_t footprints_;
  double slope_rad_;
  std::deque<geometry_msgs::Point> hip_path_;
  // Swing tip segments: pairs of points of the same step (no jump at heel strike).
  std::deque<geometry_msgs::Point> tip_segments_;
  bool have_tip_ = false;
  long tip_step_ = -1;
  geometry_msgs::Point last_tip_;
  std::deque<Footprint> footprints_list_;
  visualization_msgs::MarkerArray array_;
};

}  // namespace walker_ros_utils
