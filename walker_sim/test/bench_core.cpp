// Benchmarks of the core: the uniform model walking at k = 6, simulated with each integrator.
// The counter real_time_factor is simulated seconds per wall-clock second.
#include <benchmark/benchmark.h>
#include <walker_sim/closed_loop.h>
#include <walker_sim/simulator.h>

namespace {
using namespace walker_sim;

void walk(benchmark::State& state, IntegratorKind kind, double tolerance, double dt,
          double k = 6.0) {
  const WalkerModel model(WalkerParameters::paperUniform());
  walker_control::SelfExcitationConfig config;
  config.gain_nm_per_rad = k;
  config.theta3_source = walker_control::Theta3Source::kGroundTruth;
  SelfExcitationTorque law(model, config);
  SimulatorOptions options;
  options.integrator.kind = kind;
  options.integrator.tolerance = tolerance;
  options.integrator.fixed_step_s = dt;
  Simulator sim(model, options);
  sim.setTorqueSource(&law);
  // Start on the gait this integrator converges to.
  sim.reset(paperInitialState(model, 0.22));
  sim.advanceSteps(30);
  const HybridState on_cycle = sim.state();
  double simulated = 0.0;
  long steps = 0;
  long stops = 0;
  for (auto _ : state) {
    sim.reset(on_cycle);
    const double t0 = sim.state().time_s;
    steps += sim.advanceSteps(10);
    simulated += sim.state().time_s - t0;
    stops += sim.stopped() ? 1 : 0;
  }
  state.counters["stopped_runs"] = static_cast<double>(stops);
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void BM_WalkAdaptive1e10(benchmark::State& s) {
  walk(s, IntegratorKind::kAdaptive, 1e-10, 0.25e-3);
}
void BM_WalkAdaptive1e12(benchmark::State& s) {
  walk(s, IntegratorKind::kAdaptive, 1e-12, 0.25e-3);
}
void BM_WalkFixedRk4_250us(benchmark::State& s) {
  walk(s, IntegratorKind::kFixedStep, 1e-10, 0.25e-3);
}
// The paper's scheme at 2 ms lets the k = 6 gait die out (docs/reproduction.md); k = 7 walks.
void BM_WalkPaperRk4_2ms_k7(benchmark::State& s) {
  walk(s, IntegratorKind::kPaperFixedStep, 1e-10, 2e-3, 7.0);
}

void BM_Accelerations(benchmark::State& state) {
  const WalkerModel model(WalkerParameters::paperUniform());
  Vector3 theta(3.0, 0.1, 0.3), omega(0.8, -1.0, 0.5);
  for (auto _ : state) {
    theta[1] += 1e-9;
    benchmark::DoNotOptimize(model.accelerations(Leg::kInner, Phase::kKneeFree, theta, omega, 0.5));
  }
}
}  // namespace

BENCHMARK(BM_WalkAdaptive1e10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WalkAdaptive1e12)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WalkFixedRk4_250us)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WalkPaperRk4_2ms_k7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Accelerations);
BENCHMARK_MAIN();
