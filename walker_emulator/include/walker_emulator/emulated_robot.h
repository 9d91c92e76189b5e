// The robot behind the emulated device, without ROS: walker_sim's hybrid core run at a fixed
// step (RK4 with exact events) with the hip torque held from the device's applied current
// (torque constant, the motor's peak torque, the gear), and the encoders as the device reads
// them (quantised counts, offsets, optional noise). walker_emulator runs it in real time.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "walker_emulator/device_logic.h"
#include "walker_sim/simulator.h"
#include "walker_sim/torque_source.h"

namespace walker_emulator {

struct EmulatedRobotOptions {
  double integration_step_s = 0.00025;  // RK4 step; events are located exactly inside it
  double initial_step_length_m = 0.22;  // paperInitialState: in the k = 6 gait's basin
  walker_sim::Leg initial_stance = walker_sim::Leg::kInner;
  double initial_omega_ratio = 7.53;  // paperInitialState's theta1' / theta0
  // Encoders (protocol.md 8). The motor encoder turns with the rotor: the model's
  // hip_gear_ratio times per hip turn.
  double motor_counts_per_rev = 10000.0;
  double knee_counts_per_rev = 4000.0;
  // The counts read in the calibration pose (hip 0, knees on their stoppers at -phi_off), for
  // hip, inner_knee, outer_knee: 0 when the robot was powered up in that pose (what the
  // driver's default calibration assumes); else where the incremental encoders started.
  std::array<std::int32_t, 3> counts_at_pose{{0, 0, 0}};
  // Motor and amplifier.
  double torque_constant_nm_per_a = 0.30;  // at the motor shaft
  double motor_peak_torque_nm = 0.95;      // at the motor shaft (a 100 W AC servo)
  // Noise (standard deviations); 0 = none.
  double encoder_noise_counts = 0.0;
  double current_noise_ma = 0.0;
  unsigned seed = 1;
};

class EmulatedRobot {
 public:
  // Throws std::invalid_argument for non-physical parameters. The model is `parameters`, with its
  // drive train (rotor_inertia_kgm2, hip_gear_ratio, hip_friction_rate_scale_radps): the motor's
  // torque and its encoder go through hip_gear_ratio.
  EmulatedRobot(const walker_sim::WalkerParameters& parameters,
                const EmulatedRobotOptions& options);

  // Back to the initial state, at simulated time t_s (the encoders jump there).
  void reset(double t_s);
  // Back to the initial state, carried there over carry_s from t_s as a person puts the robot
  // back: until t_s + carry_s the encoders read the joints moving linearly from where they are to
  // the start's angles, and advanceTo() integrates nothing (the start is the state at
  // t_s + carry_s). carry_s <= 0: reset(t_s).
  void carryBack(double t_s, double carry_s);
  bool carrying(double t_s) const { return t_s < carry_end_s_; }
  // Integrates to t_s (simulated time, from the start) with the torque of this current held.
  void advanceTo(double t_s, std::int16_t applied_current_ma);
  // The encoder counts and the measured current the device reads at t_s (during a carry, the
  // carried pose; else the state's).
  DeviceSample sample(std::int16_t applied_current_ma, double t_s);

  // The hip torque (N m, URDF `hip` sense) a current produces: Kt, the motor's peak, the gear.
  double hipTorqueForCurrent(std::int16_t current_ma) const;
  double hipTorqueNm() const { return held_.get(); }
  bool fallen() const { return sim_->stopped(); }
  double timeS() const { return sim_->state().time_s; }

  const walker_sim::WalkerModel& model() const { return *model_; }
  walker_sim::Simulator& simulator() { return *sim_; }
  const walker_sim::HybridState& state() const { return sim_->state(); }
  const EmulatedRobotOptions& options() const { return options_; }

 private:
  EmulatedRobotOptions options_;
  std::unique_ptr<walker_sim::WalkerModel> model_;
  std::unique_ptr<walker_sim::Simulator> sim_;
  // The joint angles from the calibration pose (hip, inner_knee, outer_knee) of the state.
  std::array<double, 3> anglesFromPose() const;

  walker_sim::HeldTorque held_;
  // carryBack(): from these angles at carry_start_s_ to the start's at carry_end_s_.
  std::array<double, 3> carry_from_{};
  double carry_start_s_ = 0.0;
  double carry_end_s_ = -1.0;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace walker_emulator
