#include "walker_control/joint_transforms.h"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <stdexcept>

#include "walker_control/xml_limits.h"

namespace walker_control {
namespace {

// q = a * b (Hamilton product, x y z w).
void multiply(const double a[4], const double b[4], double q[4]) {
  q[0] = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
  q[1] = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
  q[2] = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
  q[3] = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
}

// v rotated by the unit quaternion q.
void rotate(const double q[4], const double v[3], double out[3]) {
  const double p[4] = {v[0], v[1], v[2], 0.0};
  const double conj[4] = {-q[0], -q[1], -q[2], q[3]};
  double t[4], r[4];
  multiply(q, p, t);
  multiply(t, conj, r);
  out[0] = r[0];
  out[1] = r[1];
  out[2] = r[2];
}

void copyPose(const urdf::Pose& pose, double xyz[3], double quaternion[4]) {
  xyz[0] = pose.position.x;
  xyz[1] = pose.position.y;
  xyz[2] = pose.position.z;
  pose.rotation.getQuaternion(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
}

}  // namespace

JointTransforms JointTransforms::fromUrdf(const std::string& urdf_xml) {
  const std::string refused = checkXmlText(urdf_xml);
  if (!refused.empty()) throw std::invalid_argument(refused);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::invalid_argument("the URDF does not parse");
  JointTransforms t;
  for (const auto& entry : model->joints_) {
    const urdf::Joint& joint = *entry.second;
    if (joint.type == urdf::Joint::FIXED) {
      LinkTransform f;
      f.parent = joint.parent_link_name;
      f.child = joint.child_link_name;
      copyPose(joint.parent_to_joint_origin_transform, f.xyz_m, f.quaternion_xyzw);
      t.fixed_.push_back(f);
      continue;
    }
    if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS &&
        joint.type != urdf::Joint::PRISMATIC)
      continue;  // floating and planar joints: robot_state_publisher leaves them out as well
    Moving m;
    m.name = joint.name;
    m.parent = joint.parent_link_name;
    m.child = joint.child_link_name;
    m.prismatic = joint.type == urdf::Joint::PRISMATIC;
    copyPose(joint.parent_to_joint_origin_transform, m.origin_xyz, m.origin_quaternion);
    const double norm = std::sqrt(joint.axis.x * joint.axis.x + joint.axis.y * joint.axis.y +
                                  joint.axis.z * joint.axis.z);
    if (!(norm > 0.0) || !std::isfinite(norm))
      throw std::invalid_argument("joint '" + joint.name + "' has no usable axis");
    m.axis[0] = joint.axis.x / norm;
    m.axis[1] = joint.axis.y / norm;
    m.axis[2] = joint.axis.z / norm;
    if (joint.mimic) {
      m.mimic_of = joint.mimic->joint_name;
      m.mimic_multiplier = joint.mimic->multiplier;
      m.mimic_offset = joint.mimic->offset;
    }
    t.moving_.push_back(m);
  }
  return t;
}

std::vector<std::string> JointTransforms::movingJointNames() const {
  std::vector<std::string> names;
  for (const Moving& m : moving_) names.push_back(m.name);
  return names;
}

std::vector<LinkTransform> JointTransforms::movingTransforms(
    const std::map<std::string, double>& positions) const {
  std::vector<LinkTransform> out;
  for (const Moving& m : moving_) {
    const auto found = positions.find(m.mimic_of.empty() ? m.name : m.mimic_of);
    if (found == positions.end() || !std::isfinite(found->second)) continue;
    const double q =
        m.mimic_of.empty() ? found->second : m.mimic_multiplier * found->second + m.mimic_offset;
    LinkTransform t;
    t.parent = m.parent;
    t.child = m.child;
    if (m.prismatic) {
      const double shift[3] = {m.axis[0] * q, m.axis[1] * q, m.axis[2] * q};
      double rotated[3];
      rotate(m.origin_quaternion, shift, rotated);
      for (int i = 0; i < 3; ++i) t.xyz_m[i] = m.origin_xyz[i] + rotated[i];
      for (int i = 0; i < 4; ++i) t.quaternion_xyzw[i] = m.origin_quaternion[i];
    } else {
      const double s = std::sin(0.5 * q);
      const double about_axis[4] = {m.axis[0] * s, m.axis[1] * s, m.axis[2] * s, std::cos(0.5 * q)};
      for (int i = 0; i < 3; ++i) t.xyz_m[i] = m.origin_xyz[i];
      multiply(m.origin_quaternion, about_axis, t.quaternion_xyzw);
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace walker_control
