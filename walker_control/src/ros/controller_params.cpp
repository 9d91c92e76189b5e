#include "walker_control/ros/controller_params.h"

#include "walker_control/ros/joint_state_params.h"

#include "walker_control/joint_plausibility.h"
#include "walker_control/ros/controller_logic.h"

namespace walker_control {
const walker_ros_utils::ParamTable& controllerParams() {
  using walker_ros_utils::choiceParam;
  using walker_ros_utils::numberParam;
  using walker_ros_utils::textParam;
  constexpr walker_ros_utils::ParamBound kOpen = walker_ros_utils::ParamBound::kOpen;
  constexpr walker_ros_utils::ParamBound kClosed = walker_ros_utils::ParamBound::kClosed;
  using O = ControllerNodeOptions;  // each row's field
  static const walker_ros_utils::ParamTable table = {
      numberParam("k", 6.0, kMinGainNmPerRad, kMaxGainNmPerRad, "N m/rad",
                  "the self-excitation gain of T2 = -k theta3 (live: dynamic_reconfigure)")
          .set<O>([](double k, O* o) {
            o->logic.law.gain_nm_per_rad = SelfExcitationLaw::unsignedZero(k);
          }),
      numberParam("max_torque", 20.0, kMinMaxTorqueNm, kMaxMaxTorqueNm, "N m",
                  "saturation of the hip command (live: dynamic_reconfigure)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.law.max_torque_nm; }),
      choiceParam("theta3_source", "estimate", "estimate|ground_truth",
                  "estimate: eq. (10) from the joint angles, as the robot must; ground_truth: "
                  "walker/state")
          .to<O>([](auto& o) -> auto& { return o.logic.law.theta3_source; },
                 {{"estimate", Theta3Source::kEstimate},
                  {"ground_truth", Theta3Source::kGroundTruth}}),
      numberParam("state_timeout", 0.05, 0.0, 10.0, "s",
                  "(wall) no joint state for this long -> one zero command and a warning", kOpen)
          .to(&O::state_timeout_s),
      maxStampAheadParam<O>(),
      numberParam("knee_free_above", 0.02, 0.0, 0.5, "rad",
                  "above the stopper: the swing knee counts as free (hysteresis)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.phase.free_above_rad; }),
      numberParam("knee_locked_below", 0.005, 0.0, 0.5, "rad",
                  "above the stopper: the swing knee counts as locked again (below "
                  "knee_free_above)",
                  kClosed, kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.phase.locked_below_rad; }),
      jointAngleMarginParam<O>(),
      jointVelocityFactorParam<O>(),
      textParam("state_source", "walker_sim walker_driver",
                "node names (space/comma-separated, resolved in the node's namespace) whose "
                "joint_states and walker/state are read, no other publisher is connected (in a "
                "nodelet manager the manager is added); '': every publisher (unsafe)")
          .to(&O::state_source),
      textParam("robot_description_param", "robot_description",
                "the parameter holding the URDF (the knee stoppers: its knee lower limits; the "
                "joints' ranges and velocity limits)")
          .to(&O::robot_description_param),
  };
  return table;
}

const std::set<std::string>& controllerSpecialParams() {
  static const std::set<std::string> none;
  return none;
}
}  // namespace walker_control
