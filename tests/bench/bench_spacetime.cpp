// The space-time optimization of one beetle gait cycle (issue 10's benchmark): cold (first
// call: rest pose along the COM target, no follow term) and warm (the next round: follow term
// on a perturbed cold plan, started from its point, multipliers and references). Counters:
// iterations, Ipopt's own time (linear solves and its bookkeeping) and the derivative time (AD
// blocks and assembly), frames. Default: a 500-frame walk cycle (2.5 s at 5 ms);
// SKINBOT_BENCH_FRAMES overrides the frame count (same cycle, coarser steps).
//   OPENBLAS_NUM_THREADS=1 build/tests/bench/bench_spacetime --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "design/robot_spec.h"
#include "motion/spacetime/solve_spacetime.h"
#include "motion/spacetime/spacetime_feet.h"
#include "motion/spacetime/test_gait_plans.h"

namespace {
using namespace skinbot;
using namespace skinbot::motion;

struct Setup {
  design::RobotSpec robot;
  physics::multibody::Model model;
  GaitPlan plan;
  std::vector<SpacetimeFoot> feet;
  std::unique_ptr<SpacetimeResult> cold;
};

Setup& setup() {
  static std::unique_ptr<Setup> s;
  if (s) return *s;
  s = std::make_unique<Setup>();
  s->robot = design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml", false);
  s->model = design::toMultibodyModel(s->robot);
  test::TestGait t;
  t.gait = "walk";
  t.cycle_s = 2.5;
  t.frames = 500;
  if (const char* f = std::getenv("SKINBOT_BENCH_FRAMES")) t.frames = std::max(3, std::atoi(f));
  t.timestep_s = t.cycle_s / t.frames;
  t.speed_m_s = 0.06;
  s->plan = test::makeTestPlan(s->robot, t);
  s->plan.periodic = true;
  s->feet = feetFromRobot(s->robot, s->plan);
  return *s;
}

void report(benchmark::State& state, const SpacetimeResult& r, int frames) {
  state.counters["iterations"] = r.iterations;
  state.counters["ipopt_s"] = r.ipopt_seconds;
  state.counters["derivative_s"] = r.derivative_seconds;
  state.counters["total_s"] = r.seconds;
  state.counters["frames"] = frames;
  state.counters["converged"] = r.success ? 1 : 0;
  state.counters["max_violation"] = r.max_constraint_violation;
}

void BM_Spacetime_beetle_cold(benchmark::State& state) {
  Setup& s = setup();
  for (auto _ : state) {
    auto r = std::make_unique<SpacetimeResult>(
        solveSpacetime(s.model, s.plan, s.feet, design::restConfiguration(s.robot)));
    report(state, *r, s.plan.frames);
    s.cold = std::move(r);
  }
}

void BM_Spacetime_beetle_warm(benchmark::State& state) {
  Setup& s = setup();
  if (!s.cold) {
    s.cold = std::make_unique<SpacetimeResult>(
        solveSpacetime(s.model, s.plan, s.feet, design::restConfiguration(s.robot)));
  }
  SpacetimeInputs in;
  const int nx = 6 + s.model.numJoints();
  // Follow targets: the cold plan's frame variables with the joints moved by a smooth
  // 0.02 rad wave (a stand-in for the frame-by-frame plan of the alternation's next round).
  SpacetimeProblem layout(s.model, s.plan, s.feet, {});
  for (int i = 0; i < s.plan.frames; ++i) {
    VecX target = s.cold->x.segment(layout.frameOffset(i), nx);
    for (int j = 6; j < nx; ++j) target(j) += 0.02 * std::sin(0.1 * i + j);
    in.follow.push_back(target);
  }
  for (auto _ : state) {
    const SpacetimeResult r = solveSpacetime(
        s.model, s.plan, s.feet, design::restConfiguration(s.robot), {}, in, s.cold.get());
    report(state, r, s.plan.frames);
  }
}

BENCHMARK(BM_Spacetime_beetle_cold)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Spacetime_beetle_warm)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
