// The pieces walker_analysis's subcommands share (option tables, their readers, report values)
// and each subcommand's two halves: its options (for the dispatch table and --help) and its run.
// Internal to the tool: the algorithms live in the analysis library's headers.
#pragma once

#include <chrono>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "walker_analysis/cli.h"
#include "walker_analysis/model_options.h"
#include "walker_analysis/parallel.h"
#include "walker_analysis/report.h"
#include "walker_analysis/studies.h"
#include "walker_sim/constants.h"
#include "walker_sim/gait/gait.h"

namespace walker_sim {
namespace analysis {
namespace command {
// A run holds every row it prints (basin cells, recorded steps, samples) in memory until it
// prints them: measured, ~1.5 kB a basin cell with --csv and ~2.4 kB with --json, ~5-8 kB a
// simulate sample. kMaxTableRows (10^6) rows a run therefore stay under ~8 GB; a grid that needs
// more is refused before anything is computed (exit 2), naming the options to change.
constexpr double kMaxRows = static_cast<double>(kMaxTableRows);
// Histories that are only measured, not printed (swing-sim's small cycle): ~80 bytes a sample.
constexpr double kMaxUnprintedSamples = 1e7;

// The work a run may do. Measured on this suite's shared 2-core machine, one thread: an RK4 step of
// the walker 0.3-0.4 us, a step of the gait with the adaptive integrator 0.06-0.45 ms, a
// limit-cycle solve ~2 ms (the uniform model; the robot's two-step maps take longer). A run whose
// count could pass its cap is refused before anything is computed (exit 2), naming the options
// whose product is too large: what was accepted took days (10^12 RK4 steps, 4 10^6 solves).
constexpr double kMaxFixedSteps = 1e10;  // RK4 steps (--integrator rk4|paper): ~1 h
constexpr double kMaxWalkedSteps = 1e8;  // gait steps simulated: 2-12 h if every run walks on
constexpr double kMaxCycleSolves = 1e6;  // limit-cycle solves: ~35 min
constexpr double kMaxSeedStarts = 1000;  // the seeds of one limit-cycle search (35 by default)

std::string count(double n);
// Refuses a run that would hold more than `limit` rows.
void requireRows(double rows, double limit, const std::string& what, const std::string& fix);
// Refuses a run that could do more than `limit` units of work:
// "<what> = <work> <unit>: at most <limit> a run: <fix>".
void requireWork(double work, double limit, const std::string& what, const std::string& unit,
                 const std::string& fix);
// The RK4 steps a fixed-step run of `simulated_s` may take (0 with the adaptive integrator), and
// its refusal past kMaxFixedSteps; `what` names the simulated time (e.g. "--duration 10").
double fixedSteps(const SimulatorOptions& o, double simulated_s);
void requireFixedSteps(const SimulatorOptions& o, double simulated_s, const std::string& what,
                       const std::string& fix);
// The simulated time of `steps` steps at most: each ends by the step timeout (5 s), and the text
// of that factor in a refusal (" x 5 s (a step's time limit)").
double timeLimitOfSteps(const SimulatorOptions& o, double steps);
std::string timeLimitText(const SimulatorOptions& o);
// The continuation points of a scan of k (--k-min..--k-max by --k-coarse-step), and its text.
double continuationPoints(const GainRangeOptions& o);
std::string continuationText(const OptionParser& p);
// Seconds of the steady clock since t0.
double secondsSince(std::chrono::steady_clock::time_point t0);

// Shared option tables and their readers (options.cpp).
void addModelOptions(OptionParser& p);
ModelSpec modelSpec(const OptionParser& p);
void addOutputOptions(OptionParser& p);
void addParallelOptions(OptionParser& p, bool shards);
size_t threadsOf(const OptionParser& p);
bool progressOf(const OptionParser& p);
void addIntegratorTolerance(OptionParser& p, const std::string& fallback);
LimitCycleOptions cycleOptions(const OptionParser& p);
void addCycleOptions(OptionParser& p);
GainRangeOptions rangeOptions(const OptionParser& p);
void addRangeOptions(OptionParser& p);
SimulatorOptions integratorOptions(const OptionParser& p, double default_tolerance);
void addIntegratorOptions(OptionParser& p, const std::string& tolerance);
// --continue-from and --continuation-steps (limit_cycle.cpp): the model a gait is continued from.
void addContinuationOptions(OptionParser& p);
ModelSpec continuationStart(const OptionParser& p);

// Shared report values (report_values.cpp).
Value modelSummary(const GaitModel& m);
Value complexArray(const std::vector<std::complex<double>>& ms);
// The multipliers' moduli (the JSON's "..._abs"), and their signed real values: a real
// multiplier's value, NaN (JSON null) for each of a complex pair (its value in "..._complex").
Value magnitudes(const std::vector<std::complex<double>>& ms);
double signedMultiplier(const std::complex<double>& m);
Value signedMultipliers(const std::vector<std::complex<double>>& ms);
// "<key>" signed, "<key>_abs" moduli, "<key>_complex" [re, im] pairs, in that order.
void setMultipliers(Value* summary, const std::string& key,
                    const std::vector<std::complex<double>>& ms);
Value vector3(const Vector3& v);
double nanIfInfinite(double x);
void cycleSummary(const LimitCycle& c, Value* s);  // the keys the issue names, and more
Table stepTable(const std::vector<StepRecord>& steps);
std::string shardText(const Shard& shard);
// One step of the cycle from its start, sampled every `period` seconds into `sample`.
void sampleOneStep(GaitSystem& system, const LimitCycle& c, double period,
                   const std::function<void(const HybridState&, const SampleExtras&)>& sample);

// The subcommands, one file each.
void modelOptions(OptionParser& p);
Report model(const OptionParser& p);
void swingLinearOptions(OptionParser& p);
Report swingLinear(const OptionParser& p);
void swingSimOptions(OptionParser& p);
Report swingSim(const OptionParser& p);
void limitCycleOptions(OptionParser& p);
Report limitCycle(const OptionParser& p);
void kRangeOptions(OptionParser& p);
Report kRange(const OptionParser& p);
void sweepOptions(OptionParser& p);
Report sweep(const OptionParser& p);
void bifurcationOptions(OptionParser& p);
Report bifurcation(const OptionParser& p);
void kneeTorqueOptions(OptionParser& p);
Report kneeTorque(const OptionParser& p);
void section5Options(OptionParser& p);
Report section5(const OptionParser& p);
void clearanceOptions(OptionParser& p);
Report clearance(const OptionParser& p);
void basinOptions(OptionParser& p);
Report basin(const OptionParser& p);
void timestepOptions(OptionParser& p);
Report timestep(const OptionParser& p);
void simulateOptions(OptionParser& p);
Report simulate(const OptionParser& p);
void mergeOptions(OptionParser& p);
Report merge(const OptionParser& p);
void fitOptions(OptionParser& p);
Report fit(const OptionParser& p);

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim
