#!/usr/bin/env bash
# Installs the build into a scratch prefix, builds tests/package_consumer
# against it with find_package(formsim) and runs the paper scene with it;
# then builds examples/custom_planner the same way and runs its scene.
# Usage: package_consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work="$build/package-check"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/package_consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
out=$("$work/build/consumer" "$src/scenes/paper.yaml")
echo "$out"
[ "$out" = "paper-figure-4: contacts 0, reached_goal true" ]
cmake -S "$src/examples/custom_planner" -B "$work/example" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/example" >/dev/null
out=$("$work/example/custom_planner" "$src/examples/custom_planner/beeline.yaml")
echo "$out"
# 2.5 units/s for 10 s, less the ramp from rest at 5 units/s^2 (0.625),
# and the first turn toward the goal.
[ "$out" = "beeline: the leader drove 24.381 in 10.00 s" ]
