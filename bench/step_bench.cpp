// One full step of the paper scene (sense, plan, control, physics, metrics:
// Simulation::step) against the bare Box2D step of the same world
// (PhysicsWorld::step with fixed commands).
#include "bench_common.hpp"

#include "formsim/physics/world.hpp"
#include "formsim/sim/simulation.hpp"

#include <atomic>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <new>

// A counting allocator for this program: every operator new is counted, so
// the step benchmarks can report the heap allocations per step.
namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

// GCC 12 flags free() on memory from the replaced operator new (which is malloc).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }
#pragma GCC diagnostic pop

namespace formsim::bench {
namespace {

// The whole paper run, step by step; a finished run starts over (untimed),
// so the figure is the mean over every phase of the run. Headless, as
// `formsim run --metrics` steps it: without the drawing aids (arg 0), and with
// them as a video run computes them (arg 1).
void BM_PaperStep(benchmark::State& state) {
  const SimOptions options{{}, state.range(0) != 0};
  auto sim = std::make_unique<Simulation>(paper(), options);
  std::int64_t steps = 0;
  std::uint64_t allocations = 0;
  for (auto _ : state) {
    if (sim->finished()) {
      state.PauseTiming();
      sim = std::make_unique<Simulation>(paper(), options);
      state.ResumeTiming();
    }
    const std::uint64_t before = g_allocations.load(std::memory_order_relaxed);
    sim->step();
    allocations += g_allocations.load(std::memory_order_relaxed) - before;
    ++steps;
  }
  benchmark::DoNotOptimize(sim->frame().time);
  state.counters["steps_per_s"] = rate(static_cast<double>(steps));
  state.counters["allocs_per_step"] =
      benchmark::Counter(static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PaperStep)->ArgName("overlays")->Arg(0)->Arg(1);

// Every agent driven straight at the leader's cruising speed.
void drive_straight(PhysicsWorld& world, const Scene& scene) {
  for (int i = 0; i < world.agent_count(); ++i)
    world.set_command(i, {scene.formations[0].leader.speed, 0});
}

// b2World::Step of the same world: agents driven straight at the leader's
// speed. The world restarts every 1000 steps (10 s), before the followers
// reach the first gate, so there are no contacts, as in the paper's run.
// With `every_step`, the commands are set at every step, as Simulation::step
// does; else once at each restart.
void box2d_steps(benchmark::State& state, bool every_step) {
  const Scene& scene = paper();
  const double dt = scene.time.dt;
  auto world = std::make_unique<PhysicsWorld>(scene);
  auto drive = [&] { drive_straight(*world, scene); };
  drive();
  std::uint64_t k = 0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    if (k == 1000) {
      state.PauseTiming();
      world = std::make_unique<PhysicsWorld>(scene);
      drive();
      k = 0;
      state.ResumeTiming();
    }
    ++k;
    if (every_step) drive();
    world->step(dt, k, static_cast<double>(k) * dt);
    ++steps;
  }
  benchmark::DoNotOptimize(world->agent_pose(0).p.x());
  state.counters["steps_per_s"] = rate(static_cast<double>(steps));
}

void BM_PaperBareBox2DStep(benchmark::State& state) { box2d_steps(state, false); }
BENCHMARK(BM_PaperBareBox2DStep);

void BM_PaperBox2DStepWithCommands(benchmark::State& state) { box2d_steps(state, true); }
BENCHMARK(BM_PaperBox2DStepWithCommands);

// The full step and the bare Box2D step in alternating chunks of 100 steps,
// each chunk timed in the thread's CPU time: a slow spell of the shared host
// lands on both alike, so their ratio holds where that of two separate
// benchmarks moves by 10% from run to run. Restarts are not timed.
std::int64_t thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

void BM_PaperStepOverBare(benchmark::State& state) {
  constexpr int kChunk = 100;
  const Scene& scene = paper();
  const double dt = scene.time.dt;
  const SimOptions options{{}, false};
  auto sim = std::make_unique<Simulation>(scene, options);
  auto world = std::make_unique<PhysicsWorld>(scene);
  auto drive = [&] { drive_straight(*world, scene); };
  drive();
  std::uint64_t k = 0;
  std::int64_t full_ns = 0, bare_ns = 0, steps = 0;
  for (auto _ : state) {
    std::int64_t t = thread_cpu_ns();
    for (int i = 0; i < kChunk; ++i) {
      if (sim->finished()) {
        full_ns += thread_cpu_ns() - t;
        sim = std::make_unique<Simulation>(scene, options);
        t = thread_cpu_ns();
      }
      sim->step();
    }
    full_ns += thread_cpu_ns() - t;
    t = thread_cpu_ns();
    for (int i = 0; i < kChunk; ++i) {
      if (k == 1000) {
        bare_ns += thread_cpu_ns() - t;
        world = std::make_unique<PhysicsWorld>(scene);
        drive();
        k = 0;
        t = thread_cpu_ns();
      }
      ++k;
      world->step(dt, k, static_cast<double>(k) * dt);
    }
    bare_ns += thread_cpu_ns() - t;
    steps += kChunk;
  }
  benchmark::DoNotOptimize(sim->frame().time);
  benchmark::DoNotOptimize(world->agent_pose(0).p.x());
  const double n = static_cast<double>(std::max<std::int64_t>(steps, 1));
  state.counters["full_ns"] = static_cast<double>(full_ns) / n;
  state.counters["bare_ns"] = static_cast<double>(bare_ns) / n;
  state.counters["ratio"] =
      bare_ns > 0 ? static_cast<double>(full_ns) / static_cast<double>(bare_ns) : 0.0;
}
BENCHMARK(BM_PaperStepOverBare);

// A whole headless paper run (construction included), as `formsim run` does it.
void BM_PaperRun(benchmark::State& state) {
  std::int64_t steps = 0;
  for (auto _ : state) {
    Simulation sim(paper(), SimOptions{{}, false});
    sim.run();
    steps += static_cast<std::int64_t>(sim.frame().step);
  }
  state.counters["steps_per_s"] = rate(static_cast<double>(steps));
}
BENCHMARK(BM_PaperRun)->Unit(benchmark::kMillisecond);

// A whole run across patrols (generate --family moving, seed 504), the
// speed timed against them (leader.speed_for_movers) or not: what the
// timing's predictions cost where something moves.
void BM_MovingRun(benchmark::State& state) {
  Scene scene = registry::moving_scene(504);
  scene.time.seed = 1;
  scene.formations[0].leader.speed_for_movers = state.range(0) != 0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    Simulation sim(scene, SimOptions{{}, false});
    sim.run();
    steps += static_cast<std::int64_t>(sim.frame().step);
  }
  state.counters["steps_per_s"] = rate(static_cast<double>(steps));
  state.counters["us_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MovingRun)->ArgName("timed")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace formsim::bench

BENCHMARK_MAIN();
