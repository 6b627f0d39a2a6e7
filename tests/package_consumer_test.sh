#!/usr/bin/env bash
# Installs the build into a scratch prefix, builds tests/package_consumer
# against it with find_package(formsim) and runs the paper scene with it.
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
