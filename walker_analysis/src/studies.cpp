#include "walker_analysis/studies.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace walker_sim {
namespace analysis {
namespace {
std::string number(double x, int digits = 4) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, x);
  return buffer;
}

std::complex<double> dominant(const LimitCycle& c) {
  return c.multipliers.empty() ? std::complex<double>(kNotANumber, kNotANumber)
                               : c.multipliers.front();
}

std::string multiplierText(std::complex<double> m) {
  if (std::abs(m.imag()) > 1e-9)
    return number(m.real(), 5) + (m.imag() > 0 ? "+" : "-") + number(std::abs(m.imag()), 5) +
           "i (|" + number(std::abs(m), 5) + "|)";
  return number(m.real(), 5);
}

LimitCycle solveAt(GaitSystem& system, double k, const Section* seed, const LimitCycleOptions& o,
                   bool search_if_needed) {
  system.setGain(k);
  if (seed) {
    LimitCycle c = solveLimitCycle(system, *seed, o);
    if (c.found || !search_if_needed) return c;
  }
  return findLimitCycle(system, o);
}

bool usable(const LimitCycle& c) { return c.found && c.has_multipliers && c.stable; }

std::string describeLoss(const LimitCycle& last_stable, const LimitCycle& beyond, double k_beyond) {
  std::string s;
  if (beyond.found && beyond.has_multipliers)
    s = std::string(stabilityName(beyond.stability)) + ": multiplier " +
        multiplierText(dominant(beyond)) + " at k = " + number(k_beyond, 5);
  else if (beyond.found)
    s = "a fixed point at k = " + number(k_beyond, 5) +
        ", but the step map fails next to it (no multipliers)";
  else
    s = "no fixed point at k = " + number(k_beyond, 5) + " (" + beyond.failure.substr(0, 120) + ")";
  if (last_stable.found) {
    s += "; last stable: largest multiplier " + multiplierText(dominant(last_stable)) +
         ", clearance " + number(1e3 * last_stable.min_clearance_m, 3) + " mm, step " +
         number(last_stable.step_length_m, 3) + " m";
  }
  return s;
}
}  // namespace

GainRange stableGainRange(GaitSystem& system, double k_seed, const Section* seed,
                          const GainRangeOptions& o, const LimitCycleOptions& co) {
  GainRange out;
  LimitCycleOptions cycle = co;
  cycle.multipliers = true;
  // A stable cycle to start from.
  LimitCycle start = solveAt(system, k_seed, seed, cycle, true);
  ++out.solves;
  double k0 = k_seed;
  if (!usable(start)) {
    for (int j = 1; j <= 12 && !usable(start); ++j) {
      const double dk = (j % 2 ? 1.0 : -1.0) * o.coarse_step * 2.0 * ((j + 1) / 2);
      k0 = k_seed + dk;
      if (k0 < o.k_min || k0 > o.k_max) continue;
      start = solveAt(system, k0, start.found ? &start.fixed_point : seed, cycle, true);
      ++out.solves;
    }
  }
  if (!usable(start)) {
    out.failure =
        "no stable cycle near k = " + number(k_seed) + ": " + start.failure.substr(0, 200);
    return out;
  }
  out.seed_k = k0;
  out.seed_fixed_point = start.fixed_point;
  for (int direction : {-1, +1}) {
    GainBoundary& b = direction < 0 ? out.lower : out.upper;
    double k_s = k0;
    LimitCycle c_s = start;
    LimitCycle c_u;
    double k_u = kNotANumber;
    for (;;) {
      double k_n = k_s + direction * o.coarse_step;
      const double limit = direction < 0 ? o.k_min : o.k_max;
      if ((direction < 0 && k_n < limit) || (direction > 0 && k_n > limit)) {
        if (std::abs(k_s - limit) < 1e-12) {
          b.at_limit = true;
          break;
        }
        k_n = limit;
      }
      LimitCycle c = solveAt(system, k_n, &c_s.fixed_point, cycle, false);
      ++out.solves;
      if (usable(c)) {
        k_s = k_n;
        c_s = c;
        continue;
      }
      k_u = k_n;
      c_u = c;
      break;
    }
    if (!b.at_limit) {
      while (std::abs(k_u - k_s) > o.resolution) {
        const double k_m = 0.5 * (k_s + k_u);
        LimitCycle c = solveAt(system, k_m, &c_s.fixed_point, cycle, false);
        ++out.solves;
        if (usable(c)) {
          k_s = k_m;
          c_s = c;
        } else {
          k_u = k_m;
          c_u = c;
        }
      }
      b.k_beyond = k_u;
      b.how = describeLoss(c_s, c_u, k_u);
      if (c_u.found && c_u.has_multipliers) {
        b.multiplier_real = dominant(c_u).real();
        b.multiplier_imag = dominant(c_u).imag();
      }
    } else
      b.how = "still stable at the scan limit k = " + number(k_s);
    b.k_stable = k_s;
    b.multiplier_at_stable = std::abs(dominant(c_s));
    b.clearance_at_stable_m = c_s.min_clearance_m;
    b.step_length_at_stable_m = c_s.step_length_m;
  }
  out.low = out.lower.k_stable;
  out.high = out.upper.k_stable;
  out.optimum = 0.5 * (out.low + out.high);
  out.found = true;
  system.setGain(out.optimum);
  return out;
}

// ------------------------------------------------------------------ sweeps
const char* sweepParameterName(SweepParameter p) {
  switch (p) {
    case SweepParameter::kGain:
      return "k";
    case SweepParameter::kLegLength:
      return "leg-length";
    case SweepParameter::kShankLengthRatio:
      return "shank-length-ratio";
    case SweepParameter::kShankMassRatio:
      return "shank-mass-ratio";
  }
  return "?";
}

SweepParameter parseSweepParameter(const std::string& name) {
  for (SweepParameter p : {SweepParameter::kGain, SweepParameter::kLegLength,
                           SweepParameter::kShankLengthRatio, SweepParameter::kShankMassRatio})
    if (name == sweepParameterName(p)) return p;
  throw std::invalid_argument(
      "--param: expected k, leg-length, shank-length-ratio or shank-mass-ratio, got '" + name +
      "'");
}

std::vector<double> sweepGrid(double from, double to, double step) {
  if (!std::isfinite(from) || !std::isfinite(to) || !std::isfinite(step))
    throw std::invalid_argument("--from, --to and --step must be numbers");
  if (!(step > 0.0)) throw std::invalid_argument("--step must be > 0");
  if (to < from) throw std::invalid_argument("--to must be >= --from");
  const double n = std::floor((to - from) / step + 0.5 + 1e-9);
  if (n > 100000)
    throw std::invalid_argument("the grid has more than 100000 points; use a larger --step");
  std::vector<double> grid;
  for (long i = 0; i <= static_cast<long>(n); ++i) grid.push_back(from + i * step);
  return grid;
}

double parameterValue(const WalkerParameters& p, double k, SweepParameter parameter) {
  const LegParameters& leg = p.leg(Leg::kInner);
  switch (parameter) {
    case SweepParameter::kGain:
      return k;
    case SweepParameter::kLegLength:
      return leg.length_m();
    case SweepParameter::kShankLengthRatio:
      return leg.shank.length_m / leg.length_m();
    case SweepParameter::kShankMassRatio:
      return leg.shank.mass_kg / leg.mass_kg();
  }
  return k;
}

void applyParameter(WalkerParameters* p, SweepParameter parameter, double value,
                    MassScaling scaling) {
  switch (parameter) {
    case SweepParameter::kGain:
      break;
    case SweepParameter::kLegLength:
      setLegLength(p, value, scaling);
      break;
    case SweepParameter::kShankLengthRatio:
      setShankLengthRatio(p, value);
      break;
    case SweepParameter::kShankMassRatio:
      setShankMassRatio(p, value);
      break;
  }
}

namespace {
// Where a continuation stands: the last fixed point found, at gain k.
struct SweepSeed {
  bool have = false;
  Section x = Section::Zero();
  double k = 0.0;
};

// Grid points i0..i1-1 in continuation order: from the one nearest the model's own value up to
// the end, then back down from it. *start: that first point.
std::vector<size_t> continuationOrder(const std::vector<double>& grid, size_t i0, size_t i1,
                                      double baseline, size_t* start) {
  size_t s = i0;
  for (size_t i = i0; i < i1; ++i)
    if (std::abs(grid[i] - baseline) < std::abs(grid[s] - baseline)) s = i;
  std::vector<size_t> order;
  for (size_t i = s; i < i1; ++i) order.push_back(i);
  for (size_t i = s; i-- > i0;) order.push_back(i);
  *start = s;
  return order;
}

// Solves one grid point from the seed and moves the seed on.
void solveSweepPoint(const GaitModel& base, const SweepOptions& o, const LimitCycleOptions& cycle,
                     GaitSystem* gain_system, SweepSeed* seed, SweepPoint* point) {
  if (o.parameter == SweepParameter::kGain) {
    point->k = point->value;
    point->gait = solveAt(*gain_system, point->k, seed->have ? &seed->x : nullptr, cycle, true);
    if (point->gait.found) {
      seed->x = point->gait.fixed_point;
      seed->have = true;
    }
    return;
  }
  GaitSystem system(point->parameters, base.control, analysisSimulatorOptions(o.tolerance));
  point->range =
      stableGainRange(system, seed->k, seed->have ? &seed->x : nullptr, o.gain_range, cycle);
  point->has_range = true;
  if (point->range.found) {
    seed->x = point->range.seed_fixed_point;
    seed->k = point->range.seed_k;
    seed->have = true;
  }
  point->k =
      o.optimum_k && point->range.found ? point->range.optimum : base.control.gain_nm_per_rad;
  const Section* start = point->range.found ? &point->range.seed_fixed_point : nullptr;
  point->gait = solveAt(system, point->k, start, cycle, true);
  if (point->gait.found && point->range.found) {
    // Carry the optimum's cycle on: it is the most robust start for the next point.
    seed->x = point->gait.fixed_point;
    seed->k = point->k;
  }
}
}  // namespace

std::vector<SweepPoint> runSweep(const GaitModel& base, const SweepOptions& o) {
  const std::vector<double> grid = sweepGrid(o.from, o.to, o.step);
  const size_t begin = o.shard.begin(grid.size()), end = o.shard.end(grid.size());
  std::vector<SweepPoint> points(end - begin);
  if (points.empty()) return points;
  const double baseline =
      parameterValue(base.parameters, base.control.gain_nm_per_rad, o.parameter);
  const size_t blocks = std::max<size_t>(1, std::min(o.threads, points.size()));
  ProgressBar progress(std::string("sweep ") + sweepParameterName(o.parameter), points.size(),
                       o.progress);
  LimitCycleOptions cycle = o.cycle;
  cycle.multipliers = o.multipliers || o.parameter != SweepParameter::kGain;
  parallelFor(blocks, blocks, [&](size_t block, size_t) {
    const size_t i0 = begin + (end - begin) * block / blocks;
    const size_t i1 = begin + (end - begin) * (block + 1) / blocks;
    if (i0 >= i1) return;
    size_t s = i0;
    const std::vector<size_t> order = continuationOrder(grid, i0, i1, baseline, &s);
    std::unique_ptr<GaitSystem> gain_system;
    if (o.parameter == SweepParameter::kGain)
      gain_system = std::make_unique<GaitSystem>(base.parameters, base.control,
                                                 analysisSimulatorOptions(o.tolerance));
    SweepSeed seed, anchor;
    seed.k = anchor.k = base.control.gain_nm_per_rad;
    for (size_t n = 0; n < order.size(); ++n) {
      const size_t i = order[n];
      if (n > 0 && i < s && order[n - 1] >= s) seed = anchor;  // turning back: continue from s
      SweepPoint& point = points[i - begin];
      point.index = i;
      point.value = grid[i];
      point.parameters = base.parameters;
      applyParameter(&point.parameters, o.parameter, grid[i], o.mass_scaling);
      solveSweepPoint(base, o, cycle, gain_system.get(), &seed, &point);
      if (i == s) anchor = seed;
      progress.advance();
    }
  });
  progress.finish();
  return points;
}

// ------------------------------------------------------------------ orbit diagram
std::vector<OrbitPoint> runOrbitDiagram(const GaitModel& base, const OrbitOptions& o) {
  const std::vector<double> grid = sweepGrid(o.from, o.to, o.step);
  const size_t begin = o.shard.begin(grid.size()), end = o.shard.end(grid.size());
  std::vector<OrbitPoint> points(end - begin);
  if (points.empty()) return points;
  const size_t blocks = std::max<size_t>(1, std::min(o.threads, points.size()));
  ProgressBar progress("orbits", points.size(), o.progress);
  parallelFor(blocks, blocks, [&](size_t block, size_t) {
    const size_t i0 = begin + (end - begin) * block / blocks;
    const size_t i1 = begin + (end - begin) * (block + 1) / blocks;
    GaitSystem system(base.parameters, base.control, o.simulator);
    bool have_state = false;
    HybridState state;
    // From the grid point nearest the model's k outward, each k starting where the previous ended.
    size_t s = i0;
    const std::vector<size_t> order =
        continuationOrder(grid, i0, i1, base.control.gain_nm_per_rad, &s);
    bool have_anchor = false;
    HybridState anchor;
    for (size_t n = 0; n < order.size(); ++n) {
      const size_t i = order[n];
      if (n > 0 && i < s && order[n - 1] >= s) {
        have_state = have_anchor;
        state = anchor;
      }
      OrbitPoint& p = points[i - begin];
      p.index = i;
      p.k = grid[i];
      system.setGain(p.k);
      HybridState start =
          have_state ? state : paperInitialState(system.model(), o.seed_step_length_m);
      start.time_s = 0.0;
      start.stance_foot_m = 0.0;
      start.step_index = 0;
      const StepMapResult r = system.run(start, o.transient_steps + o.record_steps);
      p.steps_walked = r.steps_done;
      p.walking = r.ok;
      p.outcome = r.ok ? "walking" : eventName(r.failure);
      const size_t first = r.steps.size() > static_cast<size_t>(o.record_steps)
                               ? r.steps.size() - static_cast<size_t>(o.record_steps)
                               : 0;
      if (r.ok) p.recorded.assign(r.steps.begin() + static_cast<long>(first), r.steps.end());
      have_state = r.ok;
      if (r.ok) state = r.end;
      if (i == s) {
        have_anchor = have_state;
        anchor = state;
      }
      progress.advance();
    }
  });
  progress.finish();
  return points;
}

// ------------------------------------------------------------------ basin
BasinCell classifyStart(GaitSystem& system, const HybridState& start,
                        const std::vector<Section>& orbit, int max_steps, double distance) {
  BasinCell cell;
  Simulator& sim = system.simulator();
  sim.onStep(nullptr);
  sim.onEvent(nullptr);
  sim.reset(start);
  const double max_duration = system.simulatorOptions().max_step_duration_s;
  for (int n = 1; n <= max_steps; ++n) {
    if (sim.advanceSteps(1, max_duration + 1.0) != 1 || sim.stopped()) {
      cell.outcome =
          sim.stopped() ? eventName(sim.stopReason()) : eventName(EventType::kStepTimeout);
      cell.steps = n - 1;
      return cell;
    }
    const Section x = GaitSystem::sectionOf(sim.state());
    // The orbit's section point for the leg now standing (one point for equal legs).
    const Section& target =
        orbit[orbit.size() == 1 ? 0 : (sim.state().stance == Leg::kInner ? 0 : 1)];
    if ((x - target).lpNorm<Eigen::Infinity>() < distance) {
      cell.converged = true;
      cell.outcome = "gait";
      cell.steps = n;
      return cell;
    }
  }
  cell.outcome = "walking";
  cell.steps = max_steps;
  return cell;
}

namespace {
void checkBasinGrid(const BasinOptions& o) {
  if (o.length_count < 1 || o.rate_count < 1)
    throw std::invalid_argument("basin: the grid needs at least one point on each axis");
  if (!(o.length_from > 0.0) || o.length_to < o.length_from || o.rate_to < o.rate_from)
    throw std::invalid_argument("basin: bad grid bounds");
}

// Point i of count evenly spaced from a to b (a alone when count is 1).
double gridPoint(double a, double b, size_t count, size_t i) {
  return count == 1 ? a : a + (b - a) * static_cast<double>(i) / static_cast<double>(count - 1);
}

// Cell i of the grid (row-major, step length outer): the run from paperInitialState with
// theta1' replaced by the cell's rate.
BasinCell basinCell(GaitSystem& system, const std::vector<Section>& orbit, const BasinOptions& o,
                    size_t i) {
  const size_t li = i / o.rate_count, ri = i % o.rate_count;
  const double length = gridPoint(o.length_from, o.length_to, o.length_count, li);
  const double rate = gridPoint(o.rate_from, o.rate_to, o.rate_count, ri);
  HybridState start;
  BasinCell cell;
  try {
    start = paperInitialState(system.model(), length);
    start.omega_radps[0] = rate;
    cell = classifyStart(system, start, orbit, o.max_steps, o.distance);
  } catch (const std::invalid_argument& e) {
    cell.outcome = "invalid start";
  }
  cell.index = i;
  cell.step_length_m = length;
  cell.omega1_radps = rate;
  return cell;
}
}  // namespace

BasinResult runBasin(const GaitModel& base, const BasinOptions& o) {
  checkBasinGrid(o);
  BasinResult result;
  {
    GaitSystem system(base.parameters, base.control);
    result.gait = findLimitCycle(system, LimitCycleOptions());
  }
  const size_t n = o.length_count * o.rate_count;
  const size_t begin = o.shard.begin(n), end = o.shard.end(n);
  result.cells.resize(end - begin);
  if (!result.gait.found) {
    for (size_t i = begin; i < end; ++i) {
      BasinCell& c = result.cells[i - begin];
      c.index = i;
      c.outcome = "no gait";
    }
    return result;
  }
  std::vector<Section> orbit{result.gait.fixed_point};
  if (result.gait.steps.size() >= 2)
    orbit.push_back(GaitSystem::sectionOf(result.gait.steps[0].end_state));
  const size_t threads = std::max<size_t>(1, o.threads);
  std::vector<std::unique_ptr<GaitSystem>> systems(threads);
  ProgressBar progress("basin", end - begin, o.progress);
  // Chunks of cells, handed out dynamically (cells differ a lot in cost).
  const size_t chunk = 16;
  const size_t chunks = (end - begin + chunk - 1) / chunk;
  parallelFor(chunks, threads, [&](size_t c, size_t worker) {
    if (!systems[worker])
      systems[worker] = std::make_unique<GaitSystem>(base.parameters, base.control,
                                                     analysisSimulatorOptions(o.tolerance));
    GaitSystem& system = *systems[worker];
    for (size_t i = begin + c * chunk; i < std::min(end, begin + (c + 1) * chunk); ++i) {
      result.cells[i - begin] = basinCell(system, orbit, o, i);
      progress.advance();
    }
  });
  progress.finish();
  return result;
}

}  // namespace analysis
}  // namespace walker_sim
