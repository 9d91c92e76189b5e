// The transforms between a URDF's links as its joints place them (ROS-free: urdfdom only), for
// walker_state_publisher, the suite's robot_state_publisher: a fixed joint's transform once, a
// moving joint's (revolute, continuous, prismatic; a mimic joint from the joint it follows) for
// each set of joint positions. What robot_state_publisher computes through KDL, without reading
// a JointState that any node may send (test_joint_transforms holds it to KDL).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace walker_control {

struct LinkTransform {
  std::string parent;  // link
  std::string child;   // link
  double xyz_m[3] = {0.0, 0.0, 0.0};
  double quaternion_xyzw[4] = {0.0, 0.0, 0.0, 1.0};
};

class JointTransforms {
 public:
  // From a URDF's text, checked by walker_control/xml_limits.h before urdfdom parses it. Throws
  // std::invalid_argument with the reason (a limit broken, the text not a URDF).
  static JointTransforms fromUrdf(const std::string& urdf_xml);

  // The fixed joints' transforms (for /tf_static).
  const std::vector<LinkTransform>& fixedTransforms() const { return fixed_; }
  // The moving joints' transforms for the positions given by joint name (rad or m); a joint
  // without a position (nor a mimic of one with a position) is left out. Non-finite positions
  // are left out too.
  std::vector<LinkTransform> movingTransforms(const std::map<std::string, double>& positions) const;
  // The names of the joints movingTransforms() can place.
  std::vector<std::string> movingJointNames() const;

 private:
  struct Moving {
    std::string name;
    std::string parent, child;
    bool prismatic = false;
    double origin_xyz[3];
    double origin_quaternion[4];  // x y z w
    double axis[3];
    std::string mimic_of;  // empty: its own position
    double mimic_multiplier = 1.0, mimic_offset = 0.0;
  };
  std::vector<LinkTransform> fixed_;
  std::vector<Moving> moving_;
};

}  // namespace walker_control
