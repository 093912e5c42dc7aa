#!/usr/bin/env bash
# Sets up the machine, builds vpc (Release) and runs the main job: the paper's five scenarios
# (section 5) into results/<scenario>/, then prints the results table.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target vpc_run
# vpc_run exits 0 when the features converged, 1 when every constraint held but the image goal
# was not reached (section 5.3: the constraints make it unreachable, see the README); anything
# else (a ground-truth violation, a bad scenario, missing figures) fails the job.
status=0
for scenario in examples/scenarios/5.*.yaml; do
  name=$(basename "$scenario" .yaml)
  echo "== $name"
  rc=0
  build/release/apps/vpc_run "$scenario" --out "results/$name" || rc=$?
  if [ "$rc" -gt 1 ]; then
    echo "main: $name failed (vpc_run exit code $rc)" >&2
    status=1
  fi
done
echo
python3 scripts/results_table.py results
exit $status
