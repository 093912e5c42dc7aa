#!/usr/bin/env bash
# Sets up the machine, builds vpc (Release) and runs the main job: the paper's five scenarios
# (section 5) into results/<scenario>/, then prints the results table.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target vpc_run
status=0
for scenario in examples/scenarios/5.*.yaml; do
  name=$(basename "$scenario" .yaml)
  echo "== $name"
  build/release/apps/vpc_run "$scenario" --out "results/$name" || status=1
done
echo
python3 scripts/results_table.py results
exit $status
