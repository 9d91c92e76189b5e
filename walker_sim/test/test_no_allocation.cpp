// No heap allocation inside the integration loop: operator new is counted while the walker
// takes steps with every integrator.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "test_support.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace walker_sim::test {
TEST(NoAllocation, InTheIntegrationLoop) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  for (IntegratorKind kind :
       {IntegratorKind::kAdaptive, IntegratorKind::kFixedStep, IntegratorKind::kPaperFixedStep}) {
    SimulatorOptions options;
    options.integrator.kind = kind;
    Simulator sim(model, options);
    sim.setTorqueSource(&law);
    int steps = 0;
    sim.onStep([&](const StepRecord&) { ++steps; });
    sim.onEvent([](const GaitEventRecord&) {});
    sim.reset(paperInitialState(model, 0.22));
    sim.advanceSteps(1);
    const long before = g_allocations.load();
    sim.advanceSteps(6);
    const long during = g_allocations.load() - before;
    EXPECT_EQ(during, 0) << "integrator " << static_cast<int>(kind);
    EXPECT_GE(steps, 3);
  }
}
}  // namespace walker_sim::test
