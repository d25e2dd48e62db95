// Design stage benchmark (DESIGN.md target: the beetle's design in well under a minute on
// 2 cores). Reports the per-stage breakdown as counters (seconds).
//   BM_Design_beetle_skinbot      the full design at the robot's skin resolution (14,152)
//   BM_Design_beetle_3k_skinbot   the same at 3,000 skin vertices
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "design/design_robot.h"
#include "design/robot_spec.h"

namespace {

void runDesign(benchmark::State& state, int skin_vertices) {
  const auto robot = skinbot::design::loadRobot(SKINBOT_SOURCE_DIR "/robots/beetle/robot.toml");
  skinbot::design::DesignOptions opt;
  opt.skin_vertices = skin_vertices;
  std::map<std::string, double> stages;
  int runs = 0;
  for (auto _ : state) {
    const auto d = skinbot::design::designRobot(robot, opt);
    benchmark::DoNotOptimize(d.weight_kg);
    for (const auto& [k, v] : d.times.all()) stages[k] += v;
    ++runs;
  }
  for (const auto& [k, v] : stages) state.counters[k + "_s"] = v / runs;
  if (robot.embedding) state.counters["embedding_s"] = robot.embedding->embedding_s;
}

void BM_Design_beetle_skinbot(benchmark::State& state) { runDesign(state, 0); }
void BM_Design_beetle_3k_skinbot(benchmark::State& state) { runDesign(state, 3000); }

}  // namespace

BENCHMARK(BM_Design_beetle_skinbot)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Design_beetle_3k_skinbot)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_MAIN();
