// Benchmarks of the analysis tool's three heavy paths (goals from issue 4, on 2 cores):
//   limit cycle of the uniform model at k = 6 with multipliers     <= 20 ms
//   k sweep 3..8 step 0.05 with multipliers                         <= 2 s
//   100 x 100 basin grid                                            <= 60 s
// Run: rosrun walker_analysis walker_analysis_bench  (medians over the repetitions are printed).
#include <benchmark/benchmark.h>

#include "walker_analysis/parallel.h"
#include "walker_analysis/studies.h"
#include "walker_sim/gait/gait.h"

using namespace walker_sim;
using namespace walker_sim::analysis;

namespace {
GaitModel uniform(double k) {
  GaitModel m;
  m.parameters = WalkerParameters::paperUniform();
  m.control.gain_nm_per_rad = k;
  m.control.theta3_source = walker_control::Theta3Source::kGroundTruth;
  return m;
}

void BM_LimitCycleK6(benchmark::State& state) {
  const GaitModel m = uniform(6.0);
  for (auto _ : state) {
    GaitSystem system(m.parameters, m.control);
    const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
    if (!c.found || !c.has_multipliers) state.SkipWithError("no limit cycle");
    benchmark::DoNotOptimize(c.multipliers);
  }
}
BENCHMARK(BM_LimitCycleK6)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

void BM_VariationalJacobianK6(benchmark::State& state) {
  const GaitModel m = uniform(6.0);
  GaitSystem system(m.parameters, m.control);
  const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
  for (auto _ : state) {
    const VariationalResult v = variationalJacobian(system, c.fixed_point);
    if (!v.ok) state.SkipWithError("variational failed");
    benchmark::DoNotOptimize(v.jacobian);
  }
}
BENCHMARK(BM_VariationalJacobianK6)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_SweepK3To8(benchmark::State& state) {
  const GaitModel m = uniform(6.0);
  SweepOptions o;
  o.parameter = SweepParameter::kGain;
  o.from = 3.0;
  o.to = 8.0;
  o.step = 0.05;
  o.threads = static_cast<size_t>(state.range(0));
  for (auto _ : state) {
    const std::vector<SweepPoint> points = runSweep(m, o);
    if (points.size() != 101) state.SkipWithError("wrong grid");
    benchmark::DoNotOptimize(points.data());
  }
}
BENCHMARK(BM_SweepK3To8)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_Basin100x100(benchmark::State& state) {
  const GaitModel m = uniform(6.0);
  BasinOptions o;
  o.length_count = 100;
  o.rate_count = 100;
  o.threads = static_cast<size_t>(state.range(0));
  for (auto _ : state) {
    const BasinResult b = runBasin(m, o);
    if (b.cells.size() != 10000) state.SkipWithError("wrong grid");
    benchmark::DoNotOptimize(b.cells.data());
  }
}
BENCHMARK(BM_Basin100x100)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
}  // namespace

BENCHMARK_MAIN();
