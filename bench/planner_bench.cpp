// The planner's decision time (FreeRegionPlanner::plan on a scanned memory)
// and the sensor's ray casts per update (RangeSensor::scan).
#include "bench_common.hpp"

#include "formsim/control/formation.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/planning/free_region_planner.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sensing/point_map.hpp"
#include "formsim/sensing/range_sensor.hpp"

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

namespace formsim::bench {
namespace {

// The paper's world with the memory the leader has built by the time it is
// at x along y = 110 (scans every 5 units on the way there).
struct PaperPlanning {
  const Scene& scene = paper();
  Formation formation{scene.formations[0]};
  PhysicsWorld world{scene};
  RangeSensor sensor{scene.formations[0].leader.sensor, scene.time.dt};
  ObstacleMemory memory{static_cast<int>(scene.obstacles.size()), scene.bounds ? 4 : 0};
  std::vector<Vec2> scan;

  explicit PaperPlanning(double upto_x) {
    const double y = scene.formations[0].agents.front().y;
    for (double x = scene.formations[0].agents.front().x; x <= upto_x + 1e-9; x += 5)
      sensor.scan(world, {Vec2(x, y), 0.0}, memory, scan);
  }
};

// Leader at x = 22.3 (the start: nothing in the way), 50 (gate 1 ahead,
// avoidance) and 130 (gate 2 right ahead).
void BM_PlannerDecide(benchmark::State& state) {
  const double x = static_cast<double>(state.range(0)) + (state.range(0) == 22 ? 0.3 : 0.0);
  PaperPlanning p(x);
  auto planner =
      std::make_unique<FreeRegionPlanner>(p.scene, p.scene.formations[0], p.formation, false);
  PlannerInput in;
  in.dt = p.scene.time.dt;
  in.leader.p = Vec2(x, p.scene.formations[0].agents.front().y);
  in.leader.theta = 0;
  in.leader.v = p.scene.formations[0].leader.speed;
  in.memory = &p.memory;
  in.scanned = true;
  PlannerView view;
  // The leader does not move here: a planner kept past recover_after (3 s)
  // would time its recovery and back-out instead of Table 1's search, so it
  // starts afresh (untimed) every 2 s of decisions.
  double t = 0;
  for (auto _ : state) {
    if (t >= 2.0 - 1e-9) {
      state.PauseTiming();
      planner =
          std::make_unique<FreeRegionPlanner>(p.scene, p.scene.formations[0], p.formation, false);
      t = 0;
      state.ResumeTiming();
    }
    in.time = t;
    t += 0.1;
    benchmark::DoNotOptimize(planner->plan(in, view));
  }
  state.counters["known_shapes"] = p.memory.known_shapes();
  state.counters["decisions_per_s"] = rate(static_cast<double>(state.iterations()));
}
BENCHMARK(BM_PlannerDecide)
    ->ArgName("leader_x")
    ->Arg(22)
    ->Arg(50)
    ->Arg(130)
    ->Unit(benchmark::kMicrosecond);

// The planner between sensor updates (9 steps in 10): steering only.
void BM_PlannerSteer(benchmark::State& state) {
  PaperPlanning p(50);
  FreeRegionPlanner planner(p.scene, p.scene.formations[0], p.formation, false);
  PlannerInput in;
  in.dt = p.scene.time.dt;
  in.leader.p = Vec2(50, p.scene.formations[0].agents.front().y);
  in.memory = &p.memory;
  in.scanned = true;
  PlannerView view;
  planner.plan(in, view);
  in.scanned = false;
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(in, view));
}
BENCHMARK(BM_PlannerSteer);

// The geometry the planner's decisions are made of: one sweep_clear of the
// paper's free region between two poses a short move apart (up to a segment
// of 6 and 0.2 rad), at 256 poses spread over the part of the world the
// leader knows when at x = 130 (gates 1 and 2 in memory).
void BM_SweepClear(benchmark::State& state) {
  PaperPlanning p(130);
  FreeRegionPlanner planner(p.scene, p.scene.formations[0], p.formation, false);
  const FreeRegion& region = planner.region();
  std::vector<std::pair<Pose, Pose>> moves;
  std::uint64_t x = 12345;  // a fixed LCG, so the set is the same on every run
  auto next = [&x] {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 256; ++i) {
    const Pose a{Vec2(40 + 120 * next(), 80 + 60 * next()), (next() - 0.5) * 3.0};
    const double turn = (next() - 0.5) * 0.4, len = 6 * next();
    const Pose b{a.p + len * heading(a.theta + turn / 2), a.theta + turn};
    moves.push_back({a, b});
  }
  std::size_t i = 0, clear = 0;
  for (auto _ : state) {
    const auto& [a, b] = moves[i++ & 255];
    clear += sweep_clear(region, a, b, p.memory) ? 1 : 0;
  }
  state.counters["clear_fraction"] =
      static_cast<double>(clear) / static_cast<double>(state.iterations());
  state.counters["known_shapes"] = p.memory.known_shapes();
}
BENCHMARK(BM_SweepClear);

// One sensor update in the paper's world, at the start and between gates.
void BM_SensorScanPaper(benchmark::State& state) {
  const Scene& scene = paper();
  PhysicsWorld world(scene);
  RangeSensor sensor(scene.formations[0].leader.sensor, scene.time.dt);
  ObstacleMemory memory(static_cast<int>(scene.obstacles.size()), scene.bounds ? 4 : 0);
  std::vector<Vec2> scan;
  const Pose pose{Vec2(static_cast<double>(state.range(0)), scene.formations[0].agents.front().y),
                  0.0};
  for (auto _ : state) {
    sensor.scan(world, pose, memory, scan);
    benchmark::DoNotOptimize(scan.data());
  }
  state.counters["rays_per_scan"] = sensor.rays_cast_last();
  state.counters["rays_configured"] = scene.formations[0].leader.sensor.rays;
  state.counters["hits"] = static_cast<double>(scan.size());
  state.counters["scans_per_s"] = rate(static_cast<double>(state.iterations()));
}
BENCHMARK(BM_SensorScanPaper)->ArgName("leader_x")->Arg(22)->Arg(110);

// One update of the points sensor model's map (PointMap::integrate) as the
// leader drives the paper's line at its speed, a scan every 0.5 units, from
// the start to past the second gate; the cast is timed apart, in
// BM_SensorScanPaper.
void BM_PointMapUpdate(benchmark::State& state) {
  const Scene& scene = paper();
  PhysicsWorld world(scene);
  RangeSensor sensor(scene.formations[0].leader.sensor, scene.time.dt);
  const double y = scene.formations[0].agents.front().y, x0 = scene.formations[0].agents.front().x;
  auto memory = std::make_unique<ObstacleMemory>(0, 0);
  auto map = std::make_unique<PointMap>(*memory, 0.0);
  Scan scan;
  int k = 0;
  for (auto _ : state) {
    const double x = x0 + 0.5 * k;
    if (x > 150) {
      state.PauseTiming();
      map.reset();
      memory = std::make_unique<ObstacleMemory>(0, 0);
      map = std::make_unique<PointMap>(*memory, 0.0);
      k = 0;
      state.ResumeTiming();
    }
    state.PauseTiming();
    sensor.cast(world, {Vec2(x0 + 0.5 * k, y), 0.0}, 0.1 * k, scan);
    state.ResumeTiming();
    map->integrate(scan, scene.formations[0].leader.speed);
    ++k;
  }
  state.counters["shapes"] = memory->known_shapes();
  state.counters["points"] = static_cast<double>(memory->grid().size());
}
BENCHMARK(BM_PointMapUpdate)->Unit(benchmark::kMicrosecond);

// One sensor update from the leader of the scaling scene (the corridor's
// edges in range): the cost follows what can be hit, not the world's size.
void BM_SensorScanScaling(benchmark::State& state) {
  const Scene& scene = scaling(3, static_cast<int>(state.range(0)));
  PhysicsWorld world(scene);
  RangeSensor sensor(scene.formations[0].leader.sensor, scene.time.dt);
  ObstacleMemory memory(static_cast<int>(scene.obstacles.size()), scene.bounds ? 4 : 0);
  std::vector<Vec2> scan;
  const AgentSpec& lead = scene.formations[0].agents.front();
  const Pose pose{Vec2(lead.x, lead.y), 0.0};
  for (auto _ : state) {
    sensor.scan(world, pose, memory, scan);
    benchmark::DoNotOptimize(scan.data());
  }
  state.counters["rays_per_scan"] = sensor.rays_cast_last();
  state.counters["hits"] = static_cast<double>(scan.size());
  state.counters["obstacles"] = static_cast<double>(scene.obstacles.size());
}
BENCHMARK(BM_SensorScanScaling)->ArgName("obstacles")->Arg(10)->Arg(1000)->Arg(10000);

}  // namespace
}  // namespace formsim::bench

BENCHMARK_MAIN();
