#!/usr/bin/env bash
# Sets up the machine, builds vpc (Release, warnings as errors) and runs the whole ctest suite.
# Usage: bash scripts/test.sh [preset]   (preset: release (default), debug, asan)
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
bash scripts/setup.sh
jobs=$(nproc)
cmake --preset "$preset"
cmake --build --preset "$preset" -j "$jobs"
ctest --preset "$preset" -j "$jobs"
