// Shared helpers for the benchmarks. Every scene comes from the
// one registry (formsim/registry.hpp, formsim/generator.hpp).
#pragma once

#include "formsim/generator.hpp"
#include "formsim/registry.hpp"
#include "formsim/scene/scene_io.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <utility>

namespace formsim::bench {

// The scaling scene, built and validated once per (agents, obstacles).
inline const Scene& scaling(int agents, int obstacles) {
  static std::map<std::pair<int, int>, Scene> cache;
  auto it = cache.find({agents, obstacles});
  if (it == cache.end()) {
    Scene s = registry::scaling_scene(agents, obstacles);
    validate_scene(s, s.name);
    it = cache.emplace(std::make_pair(agents, obstacles), std::move(s)).first;
  }
  return it->second;
}

inline const Scene& paper() {
  static const Scene s = registry::shipped("paper");
  return s;
}

inline benchmark::Counter rate(double per_iteration_total) {
  return benchmark::Counter(per_iteration_total, benchmark::Counter::kIsRate);
}

}  // namespace formsim::bench
