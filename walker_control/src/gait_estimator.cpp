// The gait estimator: the detector's events with their step figures, and the state from the knees.
#include "walker_control/gait_estimator.h"

#include <cmath>
#include <map>
#include <stdexcept>

#include "walker_control/joint_names.h"
#include "walker_ros_utils/angles.h"

namespace walker_control {
namespace {
using walker_angles::kPi;

SwingLeg otherLeg(SwingLeg leg) {
  return leg == SwingLeg::kInner ? SwingLeg::kOuter : SwingLeg::kInner;
}

// q * v * conj(q) for a unit quaternion (x, y, z, w).
std::array<double, 3> rotate(const double q[4], const std::array<double, 3>& v) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  // t = 2 q_vec x v; v' = v + w t + q_vec x t
  const double tx = 2.0 * (y * v[2] - z * v[1]);
  const double ty = 2.0 * (z * v[0] - x * v[2]);
  const double tz = 2.0 * (x * v[1] - y * v[0]);
  return {v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz),
          v[2] + w * tz + (x * ty - y * tx)};
}
}  // namespace

FootPositions FootPositions::fromUrdf(const std::string& urdf_xml) {
  FootPositions f;
  f.transforms_ = JointTransforms::fromUrdf(urdf_xml);
  // Both feet reach base_link through the walker's joints.
  for (SwingLeg leg : {SwingLeg::kInner, SwingLeg::kOuter}) {
    const std::array<double, 2> p = f.foot(JointAngles(), leg);
    if (!std::isfinite(p[0]))
      throw std::invalid_argument(std::string("the URDF has no chain of links from ") +
                                  (leg == SwingLeg::kInner ? kInnerFootLink : kOuterFootLink) +
                                  " to " + kBaseLink + " through hip, inner_knee and outer_knee");
  }
  return f;
}

std::array<double, 2> FootPositions::foot(const JointAngles& q, SwingLeg leg) const {
  std::map<std::string, double> positions = {{kHipJoint, q.hip_rad},
                                             {kInnerKneeJoint, q.inner_knee_rad},
                                             {kOuterKneeJoint, q.outer_knee_rad}};
  std::map<std::string, LinkTransform> parent_of;  // by child link
  for (const LinkTransform& t : transforms_.fixedTransforms()) parent_of[t.child] = t;
  for (const LinkTransform& t : transforms_.movingTransforms(positions)) parent_of[t.child] = t;
  std::string link = leg == SwingLeg::kInner ? kInnerFootLink : kOuterFootLink;
  std::array<double, 3> p{0.0, 0.0, 0.0};
  for (std::size_t depth = 0; link != kBaseLink; ++depth) {
    const auto it = parent_of.find(link);
    if (it == parent_of.end() || depth > parent_of.size()) {
      const double nan = std::nan("");
      return {nan, nan};
    }
    p = rotate(it->second.quaternion_xyzw, p);
    for (int k = 0; k < 3; ++k) p[k] += it->second.xyz_m[k];
    link = it->second.parent;
  }
  return {p[0], p[2]};
}

double FootPositions::footDistance(const JointAngles& q) const {
  const std::array<double, 2> a = foot(q, SwingLeg::kInner), b = foot(q, SwingLeg::kOuter);
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

void estimateAngles(const JointAngles& q, const JointAngles& v, SwingLeg swing,
                    std::array<double, 3>* theta, std::array<double, 3>* omega) {
  const bool inner = swing == SwingLeg::kInner;
  const double alpha = inner ? q.hip_rad : -q.hip_rad;
  const double alpha_dot = inner ? v.hip_rad : -v.hip_rad;
  const double beta_dot = inner ? v.inner_knee_rad : v.outer_knee_rad;
  (*theta)[0] = kPi - 0.5 * alpha;
  (*theta)[1] = 0.5 * alpha;
  (*theta)[2] = SelfExcitationLaw::estimateTheta3(q, swing);
  (*omega)[0] = -0.5 * alpha_dot;
  (*omega)[1] = 0.5 * alpha_dot;
  (*omega)[2] = 0.5 * alpha_dot + beta_dot;
}

GaitEstimator::GaitEstimator(const GaitEstimatorOptions& options, const FootPositions& feet)
    : options_(options),
      feet_(feet),
      detector_(options.locked, options.detection, options.history_s) {}

void GaitEstimator::add(double t_s, const JointAngles& position, const JointAngles& velocity,
                        std::vector<EstimatedGaitEvent>* events) {
  const bool was_flexed[2] = {detector_.flexed(SwingLeg::kInner),
                              detector_.flexed(SwingLeg::kOuter)};
  heel_buffer_.clear();
  knee_buffer_.clear();
  detector_.add({t_s, position.hip_rad, position.inner_knee_rad, position.outer_knee_rad},
                &heel_buffer_, &knee_buffer_);
  GaitEstimate& e = estimate_;
  e.t_s = t_s;
  // The hip from the stance foot: hip = foot - R_y(pitch) * (the foot in base_link).
  e.pitch_rad = -0.5 * position.hip_rad;
  const double c = std::cos(e.pitch_rad), s = std::sin(e.pitch_rad);
  auto rotated = [&](const std::array<double, 2>& b) {
    return std::array<double, 2>{c * b[0] + s * b[1], -s * b[0] + c * b[1]};
  };
  const std::array<double, 2> stance_foot = rotated(feet_.foot(position, e.stance));
  e.hip_x_m = e.stance_foot_x_m - stance_foot[0];
  e.hip_z_m = e.stance_foot_z_m - stance_foot[1];
  // The new swing leg: a knee that starts to flex (after the stream's first sample); the other
  // foot stands from now on, where the hip puts it.
  if (detector_.samples() > 1)
    for (SwingLeg leg : {SwingLeg::kInner, SwingLeg::kOuter})
      if (!was_flexed[leg == SwingLeg::kInner ? 0 : 1] && detector_.flexed(leg)) {
        e.stance = otherLeg(leg);
        ++e.step_index;
        const std::array<double, 2> foot = rotated(feet_.foot(position, e.stance));
        e.stance_foot_x_m = e.hip_x_m + foot[0];
        e.stance_foot_z_m = e.hip_z_m + foot[1];
      }
  const SwingLeg swing = otherLeg(e.stance);
  e.swing_knee_free = detector_.flexed(swing);
  estimateAngles(position, velocity, swing, &e.theta_rad, &e.omega_radps);

  for (const DetectedHeelStrike& h : heel_buffer_) {
    EstimatedGaitEvent ev;
    ev.kind = GaitEventKind::kHeelStrike;
    ev.t_s = h.t_s;
    ev.stance_before = h.new_swing;
    ev.step_index = static_cast<std::uint32_t>(heel_strikes_);
    const JointSample at = interpolateSample(detector_.recent(), h.t_s);
    const JointAngles q{at.hip_rad, at.inner_knee_rad, at.outer_knee_rad};
    ev.step_length_m = feet_.footDistance(q);
    ev.step_duration_s = have_heel_strike_ ? h.t_s - last_heel_strike_s_ : 0.0;
    std::array<double, 3> omega;
    estimateAngles(q, JointAngles(), otherLeg(h.new_swing), &ev.theta_rad, &omega);
    have_heel_strike_ = true;
    last_heel_strike_s_ = h.t_s;
    ++heel_strikes_;
    e.last_step_length_m = ev.step_length_m;
    e.last_step_duration_s = ev.step_duration_s;
    if (events != nullptr) events->push_back(ev);
  }
  for (const DetectedKneeStrike& k : knee_buffer_) {
    EstimatedGaitEvent ev;
    ev.kind = GaitEventKind::kKneeStrike;
    ev.t_s = k.t_s;
    ev.stance_before = otherLeg(k.swing);
    ev.step_index = static_cast<std::uint32_t>(heel_strikes_);
    ev.theta_rad = e.theta_rad;
    ++knee_strikes_;
    if (events != nullptr) events->push_back(ev);
  }
}

}  // namespace walker_control
