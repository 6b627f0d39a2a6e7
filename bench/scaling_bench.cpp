// Scaling: formations of 3, 30 and 300 agents among 10, 1k and 10k small
// obstacles (registry::scaling_scene). One iteration is one Simulation::step.
#include "bench_common.hpp"

#include "formsim/sim/simulation.hpp"

#include <memory>

namespace formsim::bench {
namespace {

void BM_ScalingStep(benchmark::State& state) {
  const int agents = static_cast<int>(state.range(0));
  const int obstacles = static_cast<int>(state.range(1));
  const Scene& scene = scaling(agents, obstacles);
  // Headless: no drawing aids (SimOptions::overlays), as a sweep runs it.
  const SimOptions headless{{}, false};
  auto sim = std::make_unique<Simulation>(scene, headless);
  std::int64_t steps = 0;
  for (auto _ : state) {
    if (sim->finished()) {
      state.PauseTiming();
      sim = std::make_unique<Simulation>(scene, headless);
      state.ResumeTiming();
    }
    sim->step();
    ++steps;
  }
  const double dt = scene.time.dt;
  state.counters["agents"] = agents;
  state.counters["obstacles"] = obstacles;
  state.counters["steps_per_s"] = rate(static_cast<double>(steps));
  // Simulated seconds per wall second (the real-time factor).
  state.counters["realtime_x"] = rate(static_cast<double>(steps) * dt);
  state.counters["contacts"] = sim->frame().contacts_total;
}
BENCHMARK(BM_ScalingStep)
    ->ArgNames({"agents", "obstacles"})
    ->ArgsProduct({{3, 30, 300}, {10, 1000, 10000}});

// Building the world (Box2D fixtures, broadphase) for the same scenes.
void BM_ScalingSetup(benchmark::State& state) {
  const Scene& scene = scaling(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    Simulation sim(scene);
    benchmark::DoNotOptimize(sim.frame().step);
  }
}
BENCHMARK(BM_ScalingSetup)
    ->ArgNames({"agents", "obstacles"})
    ->ArgsProduct({{3, 300}, {10, 10000}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace formsim::bench

BENCHMARK_MAIN();
