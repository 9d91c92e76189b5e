#include "walker_sim/urdf_loader.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <mutex>
#include <sstream>
#include <utility>

#include "walker_control/knee_stoppers.h"
#include "walker_control/xml_limits.h"

namespace walker_sim {
namespace {
constexpr double kOffAxisTolerance_m = 1e-6;
// The controller's and the driver's stopper reader allows the stoppers the model allows.
static_assert(kKneeOffsetRange_rad.max == walker_control::kMaxKneeStopperOffset_rad &&
              kKneeOffsetRange_rad.min == -kKneeOffsetRange_rad.max);

Eigen::Vector3d toEigen(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

// urdfdom says why it refuses a text (e.g. a non-numeric <dynamics damping>, naming the joint)
// only in its console_bridge log: collect the errors for the exception while it parses.
class ParserErrors : public console_bridge::OutputHandler {
 public:
  ParserErrors() : lock_(mutex()) { console_bridge::useOutputHandler(this); }
  ~ParserErrors() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      errors_ += (errors_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return errors_; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;  // the log handler is global
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::string errors_;
};

urdf::LinkConstSharedPtr requireLink(const urdf::ModelInterface& model, const std::string& name) {
  urdf::LinkConstSharedPtr link = model.getLink(name);
  if (!link)
    throw UrdfError("URDF has no link '" + name + "' (the walker's tree: docs/conventions.md)");
  return link;
}

urdf::JointConstSharedPtr requireJoint(const urdf::ModelInterface& model, const std::string& name,
                                       const std::string& parent, const std::string& child) {
  urdf::JointConstSharedPtr joint = model.getJoint(name);
  if (!joint)
    throw UrdfError("URDF has no joint '" + name + "' (the walker's tree: docs/conventions.md)");
  if (joint->parent_link_name != parent || joint->child_link_name != child)
    throw UrdfError("joint '" + name + "' must join '" + parent + "' to '" + child +
                    "', it joins '" + joint->parent_link_name + "' to '" + joint->child_link_name +
                    "'");
  if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS)
    throw UrdfError("joint '" + name + "' must be revolute");
  const Eigen::Vector3d axis = toEigen(joint->axis).normalized();
  if (std::abs(std::abs(axis.y()) - 1.0) > 1e-9)
    throw UrdfError("joint '" + name + "' must turn about the y axis (pitch), its axis is not y");
  return joint;
}

// The distal point of a segment: the origin of its child joint (knee) or of its foot link.
Eigen::Vector3d distalPoint(const urdf::ModelInterface& model, const std::string& link_name,
                            const std::string& child_joint) {
  if (!child_joint.empty())
    return toEigen(model.getJoint(child_joint)->parent_to_joint_origin_transform.position);
  urdf::LinkConstSharedPtr link = requireLink(model, link_name);
  for (const auto& joint : link->child_joints)
    if (joint->type == urdf::Joint::FIXED)
      return toEigen(joint->parent_to_joint_origin_transform.position);
  throw UrdfError("link '" + link_name +
                  "' has no fixed child (its foot): the shank's length is unknown");
}

struct Segment {
  SegmentParameters parameters;
  Eigen::Vector3d axis;
};

// The link's inertial as the model takes it, each number within its plausible range
// (parameters.h), or UrdfError naming the link, the quantity, its value and the allowed range.
Segment readSegment(const urdf::ModelInterface& model, const std::string& link_name,
                    const std::string& child_joint) {
  urdf::LinkConstSharedPtr link = requireLink(model, link_name);
  const auto refuse = [&link_name](const std::string& why) {
    throw UrdfError("link '" + link_name + "': " + why);
  };
  const auto& inertial = link->inertial;
  if (!inertial) throw UrdfError("link '" + link_name + "' has no <inertial>");
  if (!kLinkMassRange_kg.contains(inertial->mass))
    refuse("mass " + outOfRange(inertial->mass, kLinkMassRange_kg, "kg"));
  const Range entry_range{-kLinkInertiaRange_kgm2.max, kLinkInertiaRange_kgm2.max};
  for (const auto& [name, value] :
       {std::make_pair("ixx", inertial->ixx), std::make_pair("ixy", inertial->ixy),
        std::make_pair("ixz", inertial->ixz), std::make_pair("iyy", inertial->iyy),
        std::make_pair("iyz", inertial->iyz), std::make_pair("izz", inertial->izz)})
    if (!entry_range.contains(value))
      refuse(std::string("inertia ") + name + " " + outOfRange(value, entry_range, "kg m^2"));
  Eigen::Matrix3d inertia;
  inertia << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy,
      inertial->iyz, inertial->ixz, inertial->iyz, inertial->izz;
  const Eigen::Vector3d principal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
  std::ostringstream bad;
  if (!(principal.minCoeff() > 0.0))
    bad << "inertia is not positive definite (smallest principal moment " << principal.minCoeff()
        << ")";
  else if (principal[0] + principal[1] < principal[2] * (1.0 - 1e-12))
    bad << "inertia violates the triangle inequality (" << principal[0] << " + " << principal[1]
        << " < " << principal[2] << ")";
  if (!bad.str().empty()) refuse(bad.str());

  const Eigen::Vector3d distal = distalPoint(model, link_name, child_joint);
  Segment s;
  s.parameters.length_m = std::hypot(distal.x(), distal.z());
  if (!(s.parameters.length_m > 0.0))
    throw UrdfError("link '" + link_name + "' has zero length (its distal joint is at its origin)");
  if (!kLinkLengthRange_m.contains(s.parameters.length_m))
    refuse("length " + outOfRange(s.parameters.length_m, kLinkLengthRange_m, "m") +
           " (from its origin to its distal joint)");
  s.axis = Eigen::Vector3d(distal.x(), 0.0, distal.z()) / s.parameters.length_m;
  const urdf::Rotation& q = inertial->origin.rotation;
  const Eigen::Matrix3d rotation = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
  const Eigen::Matrix3d inertia_link = rotation * inertia * rotation.transpose();
  const Eigen::Vector3d com = toEigen(inertial->origin.position);
  const Eigen::Vector3d com_planar(com.x(), 0.0, com.z());
  s.parameters.com_m = com_planar.dot(s.axis);
  const double off_axis_m = (com_planar - s.parameters.com_m * s.axis).norm();
  if (!(off_axis_m <= kOffAxisTolerance_m)) {
    std::ostringstream off;
    off << "centre of mass is off the leg axis in the sagittal plane (by " << off_axis_m
        << " m, at most " << kOffAxisTolerance_m << " m)";
    refuse(off.str());
  }
  const Range on_link{0.0, s.parameters.length_m};
  if (!on_link.contains(s.parameters.com_m))
    refuse("centre of mass " + outOfRange(s.parameters.com_m, on_link, "m") +
           " (from its proximal joint along the link)");
  s.parameters.mass_kg = inertial->mass;
  s.parameters.inertia_kgm2 = inertia_link(1, 1);
  if (!kLinkInertiaRange_kgm2.contains(s.parameters.inertia_kgm2))
    refuse("pitch inertia (about y) " +
           outOfRange(s.parameters.inertia_kgm2, kLinkInertiaRange_kgm2, "kg m^2"));
  return s;
}

SegmentParameters sumPair(const Segment& a, const Segment& b, const std::string& what) {
  if (std::abs(a.parameters.length_m - b.parameters.length_m) > 1e-9)
    throw UrdfError("the two outer " + what +
                    "s differ in length; the outer pair must move as one");
  SegmentParameters sum;
  sum.length_m = a.parameters.length_m;
  sum.mass_kg = a.parameters.mass_kg + b.parameters.mass_kg;
  sum.com_m =
      (a.parameters.mass_kg * a.parameters.com_m + b.parameters.mass_kg * b.parameters.com_m) /
      sum.mass_kg;
  const double da = a.parameters.com_m - sum.com_m;
  const double db = b.parameters.com_m - sum.com_m;
  sum.inertia_kgm2 = a.parameters.inertia_kgm2 + b.parameters.inertia_kgm2 +
                     a.parameters.mass_kg * da * da + b.parameters.mass_kg * db * db;
  return sum;
}

struct JointDissipation {
  double damping_nms = 0.0;  // viscous, N m s/rad
  double friction_nm = 0.0;  // Coulomb, N m
};

// A joint's <dynamics damping="" friction=""/> (absent: both 0); each must be finite and >= 0.
JointDissipation readDynamics(const urdf::Joint& joint) {
  JointDissipation d;
  if (joint.dynamics) {
    d.damping_nms = joint.dynamics->damping;
    d.friction_nm = joint.dynamics->friction;
  }
  for (const auto& [what, value] :
       {std::make_pair("damping", d.damping_nms), std::make_pair("friction", d.friction_nm)})
    if (!std::isfinite(value) || value < 0.0) {
      std::ostringstream bad;
      bad << "joint '" << joint.name << "': <dynamics " << what << "> must be >= 0, got " << value;
      throw UrdfError(bad.str());
    }
  return d;
}

void readKnee(const urdf::JointConstSharedPtr& knee, LegParameters* leg) {
  if (!knee->limits)
    throw UrdfError("joint '" + knee->name +
                    "' has no <limit>: its lower limit is the knee stopper");
  if (!kKneeOffsetRange_rad.contains(-knee->limits->lower))
    throw UrdfError("joint '" + knee->name + "': <limit lower> (the knee stopper, -phi_off) " +
                    outOfRange(knee->limits->lower, kKneeOffsetRange_rad, "rad"));
  leg->knee_offset_rad = -knee->limits->lower;
  const JointDissipation d = readDynamics(*knee);
  leg->knee_damping_nms = d.damping_nms;
  if (d.friction_nm != 0.0) {
    std::ostringstream bad;
    bad << "joint '" << knee->name << "': <dynamics friction> must be 0 (the model has Coulomb "
        << "friction at the hip only), got " << d.friction_nm;
    throw UrdfError(bad.str());
  }
}
}  // namespace

WalkerParameters loadWalkerFromUrdfString(const std::string& urdf_xml) {
  // Size, depth, text and numbers before urdfdom sees it: its XML parser recurses once per
  // element level (a robot_description nested ~40,000 deep overflows the stack) and reads past
  // the end of truncated text, and it reads <mass value="nan"> (or "1e999") as 0.
  const std::string refused = walker_control::checkUrdfText(urdf_xml);
  if (!refused.empty()) throw UrdfError(refused);
  urdf::ModelInterfaceSharedPtr model;
  std::string parser_errors;
  {
    ParserErrors log;
    model = urdf::parseURDF(urdf_xml);
    parser_errors = log.text();
  }
  if (!model)
    throw UrdfError("robot description is not a valid URDF (urdfdom could not parse it" +
                    (parser_errors.empty() ? std::string() : ": " + parser_errors) + ")");
  const urdf::ModelInterface& m = *model;

  const urdf::JointConstSharedPtr hip = requireJoint(m, "hip", "base_link", "inner_thigh");
  const urdf::JointConstSharedPtr inner_knee =
      requireJoint(m, "inner_knee", "inner_thigh", "inner_shank");
  const urdf::JointConstSharedPtr outer_knee =
      requireJoint(m, "outer_knee", "outer_left_thigh", "outer_left_shank");
  requireJoint(m, "outer_knee_right", "outer_right_thigh", "outer_right_shank");
  for (const char* thigh : {"outer_left_thigh", "outer_right_thigh"}) {
    urdf::LinkConstSharedPtr link = requireLink(m, thigh);
    if (!link->parent_joint || link->parent_joint->parent_link_name != "base_link" ||
        link->parent_joint->type != urdf::Joint::FIXED)
      throw UrdfError(std::string("link '") + thigh +
                      "' must hang from 'base_link' by a fixed joint");
  }

  WalkerParameters p;
  LegParameters& inner = p.leg(Leg::kInner);
  inner.thigh = readSegment(m, "inner_thigh", "inner_knee").parameters;
  inner.shank = readSegment(m, "inner_shank", "").parameters;
  readKnee(inner_knee, &inner);

  LegParameters& outer = p.leg(Leg::kOuter);
  outer.thigh = sumPair(readSegment(m, "outer_left_thigh", "outer_knee"),
                        readSegment(m, "outer_right_thigh", "outer_knee_right"), "thigh");
  outer.shank = sumPair(readSegment(m, "outer_left_shank", ""),
                        readSegment(m, "outer_right_shank", ""), "shank");
  readKnee(outer_knee, &outer);
  const JointDissipation hip_dynamics = readDynamics(*hip);
  p.hip_damping_nms = hip_dynamics.damping_nms;
  p.hip_friction_nm = hip_dynamics.friction_nm;

  const std::string error = validate(p);
  if (!error.empty()) throw UrdfError("URDF gives invalid walker parameters: " + error);
  return p;
}

WalkerParameters loadWalkerFromUrdfFile(const std::string& path) {
  std::string text;
  const std::string why = walker_control::readTextFile(path, walker_control::kXmlMaxBytes, &text);
  if (!why.empty()) throw UrdfError("URDF file '" + path + "': " + why);
  try {
    return loadWalkerFromUrdfString(text);
  } catch (const UrdfError& e) {
    throw UrdfError("URDF file '" + path + "': " + e.what());
  }
}

}  // namespace walker_sim
