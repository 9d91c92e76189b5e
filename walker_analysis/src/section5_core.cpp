// walker_section5_core: Section 5's experiment on walker_sim's core alone (no ROS, no real
// time), to see quickly whether and from where the robot walks before running it in emulation.
//
// Two controllers (walker_analysis/section5.h):
//  - ideal:    walker_sim::SelfExcitationTorque (the law on the model's true phase, eq. 10),
//  - hardware: what the emulated chain does, a TorqueSource sampled every 1 ms
//              (SampledHardwareController): the joint angles the encoders give (quantised:
//              100000 counts per hip turn, 4000 per knee turn), walker_control's
//              GaitPhaseEstimator (knee free/locked from the knee angles) and SelfExcitationLaw
//              with the eq.-(10) estimate, the torque held for the next 1 ms.
// It searches a grid of starts (paperInitialState: step length, theta1'/theta0, stance leg) and
// prints, for the starts that walk, the steady gait: period (two steps), step length, speed.
//
// --urdf defaults to walker_description's urdf/walker.urdf (--model robot; --model identified:
// urdf/walker_identified.urdf), found in the source, devel or install space
// (walker_sim/package_files.h). --version prints the version and the git commit of the build.
//
// Every parameter of the model registry (walker_sim/model_registry.h, docs/model.md) is an option
// --NAME VALUE with the registry's range, as in walker_analysis (--heel-factor is an alias of
// --heel-strike-velocity-factor); --rotor-inertia is the hip motor rotor's at the motor (the hip
// sees --gear-ratio^2 times it) and --hip-friction-rate-scale the tanh scale of the URDF's hip
// friction: the emulator's rotor_inertia, gear_ratio and hip_friction_rate_scale;
// --knee-free-above and --knee-locked-below are walker_control's knee_free_above and
// knee_locked_below (the hardware controller's phase detection). --steps N (default 60) is the
// steps each start may walk: at most 1240, so that the 672 starts take at most 10^10 RK4 steps
// (~1 h) even if every one walks on; a larger N, or one that is not an integer >= 1, is refused
// in one line with exit status 2.
//
//   walker_section5_core [--model robot|identified | --urdf FILE] [--k 7] [--slope-deg 0.8]
//   [--heel-factor 0.94]
//                        [--rotor-inertia 0] [--gear-ratio 10] [--hip-friction-rate-scale 0.01]
//                        [--knee-free-above 0.02] [--knee-locked-below 0.005]
//                        [--controller hardware|ideal] [--steps 60] [--verbose]
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "walker_analysis/cli.h"
#include "walker_analysis/provenance.h"
#include "walker_analysis/section5.h"
#include "walker_control/self_excitation_law.h"
#include "walker_sim/closed_loop.h"
#include "walker_sim/constants.h"
#include "walker_sim/model_registry.h"
#include "walker_sim/package_files.h"
#include "walker_sim/simulator.h"
#include "walker_sim/urdf_loader.h"

namespace {

using walker_sim::Leg;

using walker_sim::kPi;
using walker_sim::kRadPerDeg;

// The starts tried: both stance legs x 16 step lengths x 21 rate ratios (main's loops).
constexpr int kStarts = 2 * 16 * 21;
// The RK4 steps a run may take: walker_analysis's cap (its command_parts.h), ~1 h at the measured
// 0.3-0.4 us a step. Each start may walk 3 s a step (runSection5Start's time limit) at 0.25 ms:
// with --steps N the run may take 672 x 3 s x N / 0.25 ms = 8.06e6 N steps (--steps 60: 4.8e8).
constexpr double kMaxFixedSteps = 1e10;
constexpr double kStepTime_s = walker_sim::analysis::kSection5StepTime_s;
constexpr double kIntegrationStep_s = walker_sim::analysis::kSection5IntegrationStep_s;

// walker_description's urdf/<file>; false (with a message naming where it looked) if absent.
bool findRobotUrdf(const std::string& file, std::string* urdf) {
  std::vector<std::string> searched;
  *urdf = walker_sim::findPackageFile("walker_description", "urdf/" + file, &searched);
  if (!urdf->empty()) return true;
  std::string dirs;
  for (const std::string& dir : searched) dirs += "\n  " + dir;
  std::fprintf(stderr,
               "walker_section5_core: walker_description's urdf/%s not found (pass --urdf "
               "FILE or source the workspace's setup.bash); searched:%s\n",
               file.c_str(), dirs.empty() ? " nothing" : dirs.c_str());
  return false;
}

// Section 5.3's experiment: k = 7 on the 0.8 deg slope, the heel strike's 0.94.
std::vector<walker_sim::ParameterSetting> section5Defaults() {
  std::vector<walker_sim::ParameterSetting> model;
  walker_sim::setParameter(&model, "k", 7.0);
  walker_sim::setParameter(&model, "slope_deg", 0.8);
  walker_sim::setParameter(&model, "heel_strike_velocity_factor", 0.94);
  return model;
}

struct Options {
  std::string urdf;                       // empty: walker_description's urdf_file
  std::string urdf_file = "walker.urdf";  // --model robot; identified: walker_identified.urdf
  // Every parameter of the model registry (walker_sim/model_registry.h), as walker_analysis's
  // --NAME VALUE, on top of the URDF's.
  std::vector<walker_sim::ParameterSetting> model = section5Defaults();
  walker_control::PhaseEstimatorConfig phase;  // the knee thresholds (walker_control's defaults)
  bool hardware = true, verbose = false;
  int max_steps = 60;
};

// --steps: an integer >= 1 whose run fits kMaxFixedSteps; false (after one line saying why).
bool parseSteps(const char* text, int* steps) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || n < 1) {
    std::fprintf(stderr, "walker_section5_core: --steps: expected an integer >= 1, got '%s'\n",
                 text);
    return false;
  }
  const double rk4_steps = kStarts * kStepTime_s * static_cast<double>(n) / kIntegrationStep_s;
  if (!(rk4_steps <= kMaxFixedSteps)) {
    std::fprintf(stderr,
                 "walker_section5_core: --steps %ld x %d starts x %g s (a step's time limit) / "
                 "%g s = %.3g RK4 steps: at most %.3g a run: use fewer --steps\n",
                 n, kStarts, kStepTime_s, kIntegrationStep_s, rk4_steps, kMaxFixedSteps);
    return false;
  }
  *steps = static_cast<int>(n);
  return true;
}

// A number, decimal only (no nan, inf, hex or trailing characters) within [lo, hi], as
// walker_analysis reads its options; false after one line naming the option.
bool parseNumber(const std::string& name, const char* text, double lo, double hi, double* value) {
  try {
    *value = walker_sim::analysis::decimalInRange(name, text, lo, hi);
    return true;
  } catch (const walker_sim::analysis::UsageError& e) {
    std::fprintf(stderr, "walker_section5_core: %s\n", e.what());
    return false;
  }
}

// The registry's row of an option "--NAME" (by its name or an alias), or nullptr.
const walker_sim::ModelParameter* registryOption(const std::string& a) {
  if (a.rfind("--", 0) != 0) return nullptr;
  return walker_sim::findModelParameter(a.substr(2));
}

// False on an unknown argument (after the usage line) or a refused value (after its reason).
// The model's ranges are the registry's; the knee thresholds' the controller's (~knee_free_above,
// ~knee_locked_below).
bool parseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : ""; };
    if (const walker_sim::ModelParameter* row = registryOption(a)) {
      double v = 0.0;
      if (!parseNumber(a, next(), row->min, row->max, &v)) return false;
      walker_sim::setParameter(&o->model, row->name, v);
    } else if (a == "--knee-free-above" || a == "--knee-locked-below") {
      double* field =
          a == "--knee-free-above" ? &o->phase.free_above_rad : &o->phase.locked_below_rad;
      if (!parseNumber(a, next(), 0.0, 0.5, field)) return false;
    } else if (a == "--urdf")
      o->urdf = next();
    else if (a == "--model") {
      const std::string m = next();
      if (m != "robot" && m != "identified") {
        std::fprintf(stderr,
                     "walker_section5_core: --model: expected robot or identified, got '%s'\n",
                     m.c_str());
        return false;
      }
      o->urdf_file = m == "robot" ? "walker.urdf" : "walker_identified.urdf";
    } else if (a == "--controller") {
      const std::string c = next();
      if (c != "hardware" && c != "ideal") {
        std::fprintf(stderr,
                     "walker_section5_core: --controller: expected hardware or ideal, got '%s'\n",
                     c.c_str());
        return false;
      }
      o->hardware = c == "hardware";
    } else if (a == "--steps") {
      if (!parseSteps(next(), &o->max_steps)) return false;
    } else if (a == "--verbose")
      o->verbose = true;
    else {
      std::printf(
          "usage: %s [--model robot|identified | --urdf FILE] [--k K] [--slope-deg DEG] "
          "[--heel-factor F] "
          "[--rotor-inertia KGM2] [--gear-ratio N] [--hip-friction-rate-scale RADPS] "
          "[--NAME VALUE: any parameter of the model registry, docs/model.md] "
          "[--knee-free-above RAD] [--knee-locked-below RAD] "
          "[--controller hardware|ideal] [--steps N] [--verbose] [--version]\n",
          argv[0]);
      return false;
    }
  }
  if (!(o->phase.locked_below_rad < o->phase.free_above_rad)) {
    std::fprintf(stderr,
                 "walker_section5_core: --knee-locked-below %g must be below --knee-free-above "
                 "(%g rad)\n",
                 o->phase.locked_below_rad, o->phase.free_above_rad);
    return false;
  }
  return true;
}

// The URDF's walker with the registry's settings (the floor, the heel strike, the hip's rotor,
// gear and friction rate scale, ...) and the gain k; false (with one line: the URDF's reader's or
// the core's reason) if the file cannot be read or the core refuses it.
bool walkerFor(const Options& o, walker_sim::WalkerParameters* p, double* k) {
  walker_sim::ModelValues values;
  try {
    values.parameters = walker_sim::loadWalkerFromUrdfFile(o.urdf);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walker_section5_core: --urdf %s: %s\n", o.urdf.c_str(), e.what());
    return false;
  }
  walker_sim::applySettings(o.model, &values);
  *p = values.parameters;
  *k = values.control.gain_nm_per_rad;
  const std::string invalid = walker_sim::validate(*p);
  if (!invalid.empty()) std::fprintf(stderr, "walker_section5_core: %s\n", invalid.c_str());
  return invalid.empty();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::printf("%s\n", walker_sim::analysis::versionLine("walker_section5_core").c_str());
    return 0;
  }
  Options options;
  if (!parseOptions(argc, argv, &options)) return 2;
  if (options.urdf.empty() && !findRobotUrdf(options.urdf_file, &options.urdf)) return 1;
  const std::string& urdf = options.urdf;
  const bool hardware = options.hardware, verbose = options.verbose;
  const int max_steps = options.max_steps;
  walker_sim::WalkerParameters p;
  double k = 0.0;
  if (!walkerFor(options, &p, &k)) return 2;
  const double slope_deg = p.slope_rad / kRadPerDeg, heel = p.heel_strike_velocity_factor;
  const walker_sim::WalkerModel model(p);
  std::printf(
      "%s: k = %.2f N m/rad, slope %.2f deg, heel-strike factor %.2f, knee offsets %.2f / "
      "%.2f deg, %s controller; starts: step length x theta1'/theta0 x stance\n",
      urdf.c_str(), k, slope_deg, heel, p.leg(Leg::kInner).knee_offset_rad * 180 / kPi,
      p.leg(Leg::kOuter).knee_offset_rad * 180 / kPi, hardware ? "hardware" : "ideal");
  int tried = 0, walked = 0, best_steps = -1;
  walker_sim::analysis::Section5Outcome best;
  double best_step0 = 0, best_ratio = 0;
  Leg best_stance = Leg::kInner;
  for (const walker_sim::analysis::Section5Start& start : walker_sim::analysis::section5Starts()) {
    const walker_sim::analysis::Section5Outcome o =
        walker_sim::analysis::runSection5Start(model, k, hardware, options.phase, start, max_steps);
    ++tried;
    if (!o.fell) ++walked;
    if (verbose || !o.fell) {
      std::printf("  step0 %.2f m, ratio %4.1f, stance %s: %d steps%s%s", start.step_length_m,
                  start.omega_ratio, walker_sim::legName(start.stance), o.steps,
                  o.fell ? ", stopped: " : "", o.reason.c_str());
      if (!o.fell) {
        std::printf("; period %.3f s, step %.3f m, speed %.3f m/s", o.period_s, o.step_m,
                    o.speed_mps);
      }
      std::printf("\n");
    }
    if (o.steps > best_steps) {
      best_steps = o.steps;
      best = o;
      best_step0 = start.step_length_m;
      best_ratio = start.omega_ratio;
      best_stance = start.stance;
    }
  }
  std::printf(
      "%d of %d starts walk %d steps; the longest walk: %d steps from step0 %.2f m, ratio "
      "%.1f, stance %s%s%s\n",
      walked, tried, max_steps, best_steps, best_step0, best_ratio,
      walker_sim::legName(best_stance), best.fell ? ", then " : "", best.reason.c_str());
  if (best.period_s > 0.0) {
    std::printf(
        "  its gait (last steps): period %.3f s, step %.3f m, speed %.3f m/s (paper: 1.9 s, "
        "0.28 m, 0.29 m/s)\n",
        best.period_s, best.step_m, best.speed_mps);
  }
  return 0;
}
