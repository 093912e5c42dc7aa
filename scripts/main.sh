#!/usr/bin/env bash
# Sets up the machine, builds vpc (Release) and runs the main job into results/<run>/:
#   - the paper's five scenarios (section 5) with VPC;
#   - the harvest: the same eight fruit picked by two arms, and by one arm alone;
#   - the classical IBVS baseline on the same scenarios and the two-arm harvest;
# then prints the result tables (scripts/results_table.py).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target vpc_run
run=build/release/apps/vpc_run
status=0
# VPC: exit code 0 converged, 1 every constraint held but the goal was not reached; anything else
# (a ground-truth violation, a bad scenario, missing figures) fails the job.
for scenario in examples/scenarios/5.*.yaml examples/scenarios/harvest-*.yaml; do
  name=$(basename "$scenario" .yaml)
  echo "== $name"
  rc=0
  "$run" "$scenario" --out "results/$name" || rc=$?
  if [ "$rc" -gt 1 ]; then
    echo "main: $name failed (vpc_run exit code $rc)" >&2
    status=1
  fi
done
# IBVS handles no constraint: a ground-truth violation (exit code 3) is its result, reported in
# the table; a bad scenario (2) or missing figures (4) still fail the job.
for scenario in examples/scenarios/5.*.yaml examples/scenarios/harvest-two-arms.yaml; do
  name=$(basename "$scenario" .yaml)-ibvs
  echo "== $name"
  rc=0
  "$run" "$scenario" --out "results/$name" --set controller.kind=ibvs --no-plots --quiet || rc=$?
  if [ "$rc" -eq 2 ] || [ "$rc" -eq 4 ]; then
    echo "main: $name failed (vpc_run exit code $rc)" >&2
    status=1
  fi
done
echo
python3 scripts/results_table.py results
exit $status
