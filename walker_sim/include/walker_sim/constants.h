// Constants shared by the walker packages' C++ code.
#pragma once

namespace walker_sim {
constexpr double kPi = 3.14159265358979323846;
}  // namespace walker_sim
