#include "walker_driver/units.h"

#include <cmath>
#include <limits>

namespace walker_driver::protocol {
namespace {
constexpr double kTwoPi = 2.0 * kPi;
}  // namespace

double DeviceUnits::kneeRad(std::int32_t counts) const {
  return static_cast<double>(counts) * kTwoPi / knee_counts_per_rev;
}

double DeviceUnits::hipRad(std::int32_t motor_counts) const {
  return static_cast<double>(motor_counts) * kTwoPi / (motor_counts_per_rev * gear_ratio);
}

double DeviceUnits::hipTorqueNm(std::int32_t current_ma) const {
  return static_cast<double>(current_ma) * 1e-3 * torque_constant_nm_per_a * gear_ratio;
}

std::int16_t DeviceUnits::currentMaForHipTorque(double torque_nm) const {
  if (std::isnan(torque_nm)) {
    return 0;
  }
  const double ma = torque_nm / (torque_constant_nm_per_a * gear_ratio) * 1e3;
  constexpr double kMax = std::numeric_limits<std::int16_t>::max();
  constexpr double kMin = std::numeric_limits<std::int16_t>::min();
  if (!(ma < kMax)) {
    return std::numeric_limits<std::int16_t>::max();
  }
  if (!(ma > kMin)) {
    return std::numeric_limits<std::int16_t>::min();
  }
  return static_cast<std::int16_t>(std::lround(ma));
}

}  // namespace walker_driver::protocol
