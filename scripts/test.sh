#!/usr/bin/env bash
# Sets up the machine, builds vpc (Release, warnings as errors) and runs the whole ctest suite.
# Usage: bash scripts/test.sh [preset]   (preset: release (default), debug, asan)
# Prints how long each step took (wall time), e.g. "test.sh: build 512 s".
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
step() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  echo "test.sh [$preset]: $name $((SECONDS - start)) s"
}
SECONDS=0
step setup bash scripts/setup.sh
jobs=$(nproc)
step configure cmake --preset "$preset"
step build cmake --build --preset "$preset" -j "$jobs"
step ctest ctest --preset "$preset" -j "$jobs"
echo "test.sh [$preset]: total $SECONDS s (load average now: $(cut -d' ' -f1-3 /proc/loadavg))"
