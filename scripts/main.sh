#!/usr/bin/env bash
# Sets up the machine, builds vpc (Release) and runs the main job: the example programs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
for example in build/release/examples/[0-9][0-9]_*; do
  [ -x "$example" ] || continue
  echo "== $(basename "$example")"
  "$example"
done
