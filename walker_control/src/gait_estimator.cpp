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

ImuPitchError GaitEstimator::addImuPitch(double t_s, double pitch_rad) {
  if (!std::isfinite(t_s) || !std::isfinite(pitch_rad)) return ImuPitchError::kNonFinite;
  if (have_imu_ && t_s < imu_t_s_) return ImuPitchError::kOutOfOrder;
  if (have_imu_ && std::abs(pitch_rad - imu_pitch_rad_) >
                       options_.imu_max_pitch_rate_radps * (t_s - imu_t_s_) + 1e-3)
    return ImuPitchError::kTooFast;
  have_imu_ = true;
  imu_t_s_ = t_s;
  imu_pitch_rad_ = pitch_rad;
  return ImuPitchError::kNone;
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
  // The pitch: the IMU's while its last sample is recent, else eq. (10)'s (the thighs symmetric
  // about the vertical).
  const bool use_imu = have_imu_ && std::abs(t_s - imu_t_s_) <= options_.imu_timeout_s;
  const double eq10_pitch = -0.5 * position.hip_rad;
  const double pitch = use_imu ? imu_pitch_rad_ : eq10_pitch;
  // The hip from the stance foot: hip = foot - R_y(pitch) * (the foot in base_link).
  auto rotation = [](double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return [c, s](const std::array<double, 2>& b) {
      return std::array<double, 2>{c * b[0] + s * b[1], -s * b[0] + c * b[1]};
    };
  };
  const auto rotated = rotation(pitch);
  const std::array<double, 2> stance_in_base = feet_.foot(position, e.stance);
  if (detector_.samples() > 1 && use_imu != e.pitch_from_imu) {
    // The source changes: the hip where the last source puts it now; the stance foot anew from it.
    const std::array<double, 2> before = rotation(e.pitch_rad)(stance_in_base);
    const std::array<double, 2> after = rotated(stance_in_base);
    const double hip_x = e.stance_foot_x_m - before[0], hip_z = e.stance_foot_z_m - before[1];
    e.stance_foot_x_m = hip_x + after[0];
    e.stance_foot_z_m = hip_z + after[1];
  }
  e.pitch_from_imu = use_imu;
  e.pitch_rad = pitch;
  const std::array<double, 2> stance_foot = rotated(stance_in_base);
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
  const std::array<double, 2> swing_foot = rotated(feet_.foot(position, swing));
  e.swing_foot_x_m = e.hip_x_m + swing_foot[0];
  e.swing_foot_z_m = e.hip_z_m + swing_foot[1];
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
