#include "walker_emulator/emulated_robot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "walker_sim/closed_loop.h"
#include "walker_sim/constants.h"

namespace walker_emulator {
namespace {

constexpr double kTwoPi = 2.0 * walker_sim::kPi;

walker_sim::SimulatorOptions simulatorOptions(double step_s) {
  walker_sim::SimulatorOptions o;
  o.integrator.kind = walker_sim::IntegratorKind::kFixedStep;
  o.integrator.fixed_step_s = step_s;
  return o;
}

}  // namespace

EmulatedRobot::EmulatedRobot(const walker_sim::WalkerParameters& parameters,
                             const EmulatedRobotOptions& options)
    : options_(options), rng_(options.seed) {
  const std::string error = walker_sim::validate(parameters);
  if (!error.empty()) {
    throw std::invalid_argument(error);
  }
  if (!(options.integration_step_s > 0.0) || !(parameters.hip_gear_ratio > 0.0) ||
      !(options.motor_counts_per_rev > 0.0) || !(options.knee_counts_per_rev > 0.0) ||
      !(options.torque_constant_nm_per_a > 0.0) || !(options.motor_peak_torque_nm > 0.0)) {
    throw std::invalid_argument("EmulatedRobotOptions: steps, counts, gear and motor must be > 0");
  }
  model_ = std::make_unique<walker_sim::WalkerModel>(parameters);
  sim_ = std::make_unique<walker_sim::Simulator>(*model_,
                                                 simulatorOptions(options.integration_step_s));
  sim_->setTorqueSource(&held_);
  reset(0.0);
}

void EmulatedRobot::reset(double t_s) {
  const double t = t_s;
  walker_sim::HybridState start =
      walker_sim::paperInitialState(*model_, options_.initial_step_length_m,
                                    options_.initial_stance, options_.initial_omega_ratio);
  start.time_s = t;
  held_.set(0.0);
  sim_->reset(start);
  carry_end_s_ = -1.0;
}

void EmulatedRobot::carryBack(double t_s, double carry_s) {
  const std::array<double, 3> from = anglesFromPose();
  reset(t_s + std::max(carry_s, 0.0));  // the start at the carry's end: nothing integrates before
  if (carry_s > 0.0) {
    carry_from_ = from;
    carry_start_s_ = t_s;
    carry_end_s_ = t_s + carry_s;
  }
}

double EmulatedRobot::hipTorqueForCurrent(std::int16_t current_ma) const {
  const double motor_nm = std::clamp(current_ma * 1e-3 * options_.torque_constant_nm_per_a,
                                     -options_.motor_peak_torque_nm, options_.motor_peak_torque_nm);
  return motor_nm * model_->parameters().hip_gear_ratio;
}

void EmulatedRobot::advanceTo(double t_s, std::int16_t applied_current_ma) {
  held_.set(hipTorqueForCurrent(applied_current_ma));
  if (!sim_->stopped() && t_s > sim_->state().time_s) {
    sim_->advanceTo(t_s);
  }
}

std::array<double, 3> EmulatedRobot::anglesFromPose() const {
  const walker_sim::HybridState& s = sim_->state();
  const walker_control::JointAngles q = walker_sim::jointAngles(*model_, s.stance, s.theta_rad);
  // Angles from the calibration pose: hip 0, each knee on its stopper (-phi_off).
  const walker_sim::WalkerParameters& p = model_->parameters();
  return {{q.hip_rad, q.inner_knee_rad + p.leg(walker_sim::Leg::kInner).knee_offset_rad,
           q.outer_knee_rad + p.leg(walker_sim::Leg::kOuter).knee_offset_rad}};
}

DeviceSample EmulatedRobot::sample(std::int16_t applied_current_ma, double t_s) {
  std::array<double, 3> from_pose = anglesFromPose();
  if (carrying(t_s)) {
    const double f = std::clamp((t_s - carry_start_s_) / (carry_end_s_ - carry_start_s_), 0.0, 1.0);
    for (int j = 0; j < 3; ++j) {
      from_pose[j] = carry_from_[j] + f * (from_pose[j] - carry_from_[j]);
    }
  }
  const double hip_counts_per_rad =
      options_.motor_counts_per_rev * model_->parameters().hip_gear_ratio / kTwoPi;
  const double knee_counts_per_rad = options_.knee_counts_per_rev / kTwoPi;
  auto counts = [this](double angle_rad, double per_rad, std::int32_t at_pose) {
    double c = angle_rad * per_rad;
    if (options_.encoder_noise_counts > 0.0) {
      c += options_.encoder_noise_counts * normal_(rng_);
    }
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(at_pose) +
                                     static_cast<std::uint32_t>(std::lround(c)));
  };
  DeviceSample d;
  d.motor_counts = counts(from_pose[0], hip_counts_per_rad, options_.counts_at_pose[0]);
  d.inner_knee_counts = counts(from_pose[1], knee_counts_per_rad, options_.counts_at_pose[1]);
  d.outer_knee_counts = counts(from_pose[2], knee_counts_per_rad, options_.counts_at_pose[2]);
  double measured = applied_current_ma;
  if (options_.current_noise_ma > 0.0) {
    measured += options_.current_noise_ma * normal_(rng_);
  }
  measured = std::clamp(measured, static_cast<double>(std::numeric_limits<std::int16_t>::min()),
                        static_cast<double>(std::numeric_limits<std::int16_t>::max()));
  d.motor_current_ma = static_cast<std::int16_t>(std::lround(measured));
  return d;
}

}  // namespace walker_emulator
