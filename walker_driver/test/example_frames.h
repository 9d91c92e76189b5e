// The State frame that doc/protocol.md shows as its example (sequence number 0x1234 there), for
// the protocol tests and the fuzzer's seed corpus.
#pragma once

#include "walker_driver/protocol.h"

namespace walker_driver::protocol {
inline StateFrame exampleStateFrame() {
  StateFrame s;
  s.device_time_us = 1000000;
  s.motor_counts = -12345;
  s.inner_knee_counts = 1000;
  s.outer_knee_counts = 0;
  s.motor_current_ma = -1500;
  s.applied_current_ma = -1520;
  s.status = status::kEnabled | status::kCommandValid;
  s.faults = 0;
  s.last_command_seq = 0x0BCD;
  s.last_command_age_us = 250;
  s.rx_error_count = 3;
  return s;
}
}  // namespace walker_driver::protocol
