#include "walker_control/self_excitation_law.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace walker_control {
SelfExcitationLaw::SelfExcitationLaw(const SelfExcitationConfig& config) : config_(config) {
  config_.gain_nm_per_rad = unsignedZero(config.gain_nm_per_rad);
}

std::string SelfExcitationLaw::validate(const SelfExcitationConfig& config) {
  std::ostringstream error;
  if (!std::isfinite(config.gain_nm_per_rad))
    error << "gain_nm_per_rad must be finite, got " << config.gain_nm_per_rad;
  else if (!(config.max_torque_nm > 0.0) || !std::isfinite(config.max_torque_nm))
    error << "max_torque_nm must be in (0, inf), got " << config.max_torque_nm;
  return error.str();
}

double SelfExcitationLaw::swingThighTorque(double theta3_rad) const {
  const double t2 = -config_.gain_nm_per_rad * theta3_rad;
  return std::clamp(t2, -config_.max_torque_nm, config_.max_torque_nm);
}

double SelfExcitationLaw::estimateTheta3(const JointAngles& joints, SwingLeg swing) {
  const bool inner_swings = swing == SwingLeg::kInner;
  const double alpha = inner_swings ? joints.hip_rad : -joints.hip_rad;
  const double beta = inner_swings ? joints.inner_knee_rad : joints.outer_knee_rad;
  return 0.5 * alpha + beta;
}

double SelfExcitationLaw::hipMotorTorque(const JointAngles& joints, SwingLeg swing,
                                         bool swing_knee_free, double true_theta3_rad) const {
  if (!swing_knee_free) return 0.0;
  const double theta3 = config_.theta3_source == Theta3Source::kGroundTruth
                            ? true_theta3_rad
                            : estimateTheta3(joints, swing);
  return hipMotorTorqueFromSwingTorque(swingThighTorque(theta3), swing);
}

GaitPhaseEstimator::GaitPhaseEstimator(const PhaseEstimatorConfig& config, SwingLeg initial_swing)
    : config_(config), swing_(initial_swing) {}

void GaitPhaseEstimator::reset(SwingLeg swing) {
  swing_ = swing;
  knee_free_ = false;
}

bool GaitPhaseEstimator::update(const JointAngles& joints) {
  const double inner_flex = joints.inner_knee_rad - config_.inner_stopper_rad;
  const double outer_flex = joints.outer_knee_rad - config_.outer_stopper_rad;
  const double swing_flex = swing_ == SwingLeg::kInner ? inner_flex : outer_flex;
  const double other_flex = swing_ == SwingLeg::kInner ? outer_flex : inner_flex;
  if (knee_free_) {
    if (swing_flex < config_.locked_below_rad) {
      knee_free_ = false;
      return true;
    }
    return false;
  }
  if (other_flex > config_.free_above_rad) {
    swing_ = swing_ == SwingLeg::kInner ? SwingLeg::kOuter : SwingLeg::kInner;
    knee_free_ = true;
    return true;
  }
  if (swing_flex > config_.free_above_rad) {
    knee_free_ = true;
    return true;
  }
  return false;
}

}  // namespace walker_control
