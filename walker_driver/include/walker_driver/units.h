// Conversions between the device's units (encoder counts, milliamperes) and SI joint units.
// protocol.md, "Units and conversions", documents the defaults. Signs follow
// docs/conventions.md: a positive count or current means a positive joint angle or torque.
// Calibration offsets (the robot has no absolute angle sensor) belong to the driver.
#pragma once

#include <walker_ros_utils/angles.h>

#include <cstdint>

namespace walker_driver::protocol {

using walker_angles::kPi;

constexpr double kKneeEncoderPulsesPerRev = 1000.0;  // optical encoder lines
constexpr double kQuadratureFactor = 4.0;            // the device counts every edge of A and B
constexpr double kKneeCountsPerRev = kKneeEncoderPulsesPerRev * kQuadratureFactor;  // 4000
constexpr double kDefaultMotorCountsPerRev = 10000.0;  // 2500-line motor encoder, x4
constexpr double kDefaultGearRatio = 10.0;             // motor turns per hip turn
constexpr double kDefaultTorqueConstantNmPerA = 0.30;  // at the motor shaft (datasheet value)

struct DeviceUnits {
  double knee_counts_per_rev = kKneeCountsPerRev;
  double motor_counts_per_rev = kDefaultMotorCountsPerRev;
  double gear_ratio = kDefaultGearRatio;
  double torque_constant_nm_per_a = kDefaultTorqueConstantNmPerA;

  // Knee joint angle change (rad) for a count change.
  double kneeRad(std::int32_t counts) const;
  // Hip joint angle change (rad), inner thigh minus outer thigh, for a motor count change.
  double hipRad(std::int32_t motor_counts) const;
  // Hip torque (N m, on the inner leg about `hip`) produced by a motor current.
  double hipTorqueNm(std::int32_t current_ma) const;
  // The current for a hip torque, rounded to the nearest mA and saturated to the int16 range.
  // NaN gives 0.
  std::int16_t currentMaForHipTorque(double torque_nm) const;
};

}  // namespace walker_driver::protocol
