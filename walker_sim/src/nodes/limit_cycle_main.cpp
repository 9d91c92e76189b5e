// walker_limit_cycle: the core's limit cycle (the law T2 = -k*theta3 on the true phase) as JSON.
//   walker_limit_cycle URDF [--k K] [--theta3-source ground_truth|estimate] [--step-length M]
//                           [--slope-deg D] [--heel-strike-velocity-factor F]
// The rostests and the suite benchmark use it as their reference.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "walker_sim/ros/limit_cycle.h"
#include "walker_sim/urdf_loader.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s URDF [--k K] [--theta3-source ground_truth|estimate] [--step-length M] "
                 "[--slope-deg D] [--heel-strike-velocity-factor F]\n",
                 argv[0]);
    return 2;
  }
  walker_sim::LimitCycleOptions options;
  options.law.theta3_source = walker_control::Theta3Source::kGroundTruth;
  double slope_deg = 0.0, factor = 1.0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const char* value = argv[i + 1];
    if (key == "--k")
      options.law.gain_nm_per_rad = std::atof(value);
    else if (key == "--theta3-source")
      options.law.theta3_source = std::strcmp(value, "estimate") == 0
                                      ? walker_control::Theta3Source::kEstimate
                                      : walker_control::Theta3Source::kGroundTruth;
    else if (key == "--step-length")
      options.start_step_length_m = std::atof(value);
    else if (key == "--slope-deg")
      slope_deg = std::atof(value);
    else if (key == "--heel-strike-velocity-factor")
      factor = std::atof(value);
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  try {
    walker_sim::WalkerParameters p = walker_sim::loadWalkerFromUrdfFile(argv[1]);
    p.slope_rad = slope_deg * M_PI / 180.0;
    p.heel_strike_velocity_factor = factor;
    const walker_sim::WalkerModel model(p);
    const walker_sim::LimitCycleResult r = walker_sim::findLimitCycle(model, options);
    std::printf(
        "{\"converged\": %s, \"message\": \"%s\", \"steps\": %d, \"period_s\": %.12g, "
        "\"mean_step_length_m\": %.12g, \"mean_velocity_mps\": %.12g, "
        "\"step_duration_s\": [%.12g, %.12g], \"step_length_m\": [%.12g, %.12g], "
        "\"k\": %.12g}\n",
        r.converged ? "true" : "false", r.message.c_str(), r.steps, r.period_s,
        r.mean_step_length_m, r.mean_velocity_mps, r.step[0].duration_s, r.step[1].duration_s,
        r.step[0].length_m, r.step[1].length_m, options.law.gain_nm_per_rad);
    return r.converged ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walker_limit_cycle: %s\n", e.what());
    return 1;
  }
}
