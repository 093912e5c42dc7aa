#!/usr/bin/env bash
# Sets up the machine, builds vpc (Release) and runs the main job into results/<run>/:
#   - the paper's five scenarios (section 5) with VPC;
#   - the harvest: the same eight fruit picked by two arms, and by one arm alone;
#   - the classical IBVS baseline on the same scenarios and the two-arm harvest;
#   - the loop of example 05 on sections 5.2-5.5, in C++ and from Python (the module vpc), side
#     by side;
# then prints the result tables (scripts/results_table.py) and writes docs/results.md
# (scripts/results_page.py). Run as root (as on a fresh machine), it also installs the Python
# module where the system Python finds it (`python3 -c "import vpc"`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target vpc_run vpc_python 05_embed_in_your_loop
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
# The module is built for the system Python (python/CMakeLists.txt): a python3 earlier in PATH (a
# pyenv, a venv) may lack numpy where the system's has it.
py=python3
if ! python3 -c 'import numpy' 2>/dev/null && /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  py=/usr/bin/python3
fi
echo "== example 05 in C++ and from Python (reproducible: the step budget ends every step)"
for section in 5.2 5.3 5.4 5.5; do
  for program in build/release/examples/05_embed_in_your_loop \
                 "env PYTHONPATH=build/release/python $py examples/python/embed_in_your_loop.py"; do
    rc=0
    # shellcheck disable=SC2086  # the Python command is two words and a path
    line=$($program "$section" models --reproducible) || rc=$?
    echo "${program##*/}: $line"
    if [ "$rc" -ne 0 ]; then
      echo "main: ${program##*/} $section failed (exit code $rc)" >&2
      status=1
    fi
  done
done
if [ "$(id -u)" -eq 0 ]; then
  cmake --install build/release --component python | tail -n 1
  echo "main: the Python module is installed: python3 -c 'import vpc'"
else
  echo "main: the Python module is in build/release/python: PYTHONPATH=build/release/python python3"
fi
echo
python3 scripts/results_table.py results
python3 scripts/results_page.py results
exit $status
