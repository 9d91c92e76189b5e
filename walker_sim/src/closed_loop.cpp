#include "walker_sim/closed_loop.h"

#include "walker_sim/constants.h"

namespace walker_sim {
namespace {
// The hip sign map has two writers, the plant's (WalkerModel) and the law's
// (SelfExcitationLaw): held to one map here, where both are seen. Inner stance = outer swing.
using Law = walker_control::SelfExcitationLaw;
using walker_control::SwingLeg;
static_assert(WalkerModel::swingTorque(Leg::kOuter, 1.0) ==
                  Law::swingTorqueFromHipMotorTorque(1.0, SwingLeg::kInner),
              "hip sign map: inner leg swinging");
static_assert(WalkerModel::swingTorque(Leg::kInner, 1.0) ==
                  Law::swingTorqueFromHipMotorTorque(1.0, SwingLeg::kOuter),
              "hip sign map: outer leg swinging");
static_assert(WalkerModel::hipMotorTorque(Leg::kOuter, 1.0) ==
                  Law::hipMotorTorqueFromSwingTorque(1.0, SwingLeg::kInner),
              "hip sign map: inner leg swinging");
static_assert(WalkerModel::hipMotorTorque(Leg::kInner, 1.0) ==
                  Law::hipMotorTorqueFromSwingTorque(1.0, SwingLeg::kOuter),
              "hip sign map: outer leg swinging");
}  // namespace

walker_control::JointAngles jointAngles(const WalkerModel& model, Leg stance,
                                        const Vector3& theta) {
  const double stance_thigh = theta[0] - kPi;
  const double stance_knee = -model.parameters().leg(stance).knee_offset_rad;
  const double swing_knee = theta[2] - theta[1];
  walker_control::JointAngles joints;
  if (stance == Leg::kInner) {
    joints.hip_rad = stance_thigh - theta[1];
    joints.inner_knee_rad = stance_knee;
    joints.outer_knee_rad = swing_knee;
  } else {
    joints.hip_rad = theta[1] - stance_thigh;
    joints.inner_knee_rad = swing_knee;
    joints.outer_knee_rad = stance_knee;
  }
  return joints;
}

walker_control::JointAngles jointRates(Leg stance, const Vector3& omega) {
  walker_control::JointAngles rates;
  const double swing_knee = omega[2] - omega[1];
  if (stance == Leg::kInner) {
    rates.hip_rad = omega[0] - omega[1];
    rates.outer_knee_rad = swing_knee;
  } else {
    rates.hip_rad = omega[1] - omega[0];
    rates.inner_knee_rad = swing_knee;
  }
  return rates;
}

double SelfExcitationTorque::hipTorqueNm(const TorqueQuery& query) {
  return law_.hipMotorTorque(jointAngles(model_, query.stance, query.theta_rad),
                             swingLegOf(query.stance), query.phase == Phase::kKneeFree,
                             model_.trueTheta3(query.theta_rad));
}

}  // namespace walker_sim
