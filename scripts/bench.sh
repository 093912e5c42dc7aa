#!/usr/bin/env bash
# Builds vpc_bench (the release preset), runs it pinned to one core with 5 repetitions, keeps the
# Google Benchmark JSON in results/bench.json, and writes docs/benchmarks.md and
# docs/figures/step_scaling.png from that one run (scripts/bench_table.py): the machine and date,
# the solver strategies and what each buys, the controller step per scenario, IPOPT on the same
# problems, the scaling sweep (Np, Nc, arms) with its log-log figure, and every benchmark.
#
# Usage: bash scripts/bench.sh [filter]
#   no argument: the whole run; rewrites docs/benchmarks.md and the figure.
#   filter:      a --benchmark_filter regex, e.g. 'Scaling' or 'Ipopt|ControllerStep/': prints
#                the tables of that part and leaves docs/ alone (VPC_BENCH_WRITE_DOCS=1 writes).
# Environment:
#   VPC_BENCH_BUILD_DIR    build in this folder (Release) instead of the release preset's
#   VPC_BENCH_REPETITIONS  repetitions (default 5)
#   VPC_BENCH_STATES, VPC_BENCH_RECORD_SECONDS, VPC_BENCH_VERBOSE, VPC_BENCH_SCALING_*: read by
#                          vpc_bench itself (tests/benchmark/bench_controller.cpp,
#                          bench_scaling.cpp)
set -euo pipefail
cd "$(dirname "$0")/.."
filter=${1:-}
repetitions=${VPC_BENCH_REPETITIONS:-5}

if [[ -n "${VPC_BENCH_BUILD_DIR:-}" ]]; then
  build=$VPC_BENCH_BUILD_DIR
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DVPC_WARNINGS_AS_ERRORS=ON
  cmake --build "$build" --target vpc_bench -j 2
else
  build=build/release
  cmake --preset release
  cmake --build --preset release --target vpc_bench -j 2
fi
bench=$build/tests/benchmark/vpc_bench

pin=()
if command -v taskset >/dev/null 2>&1; then pin=(taskset -c 0); fi
args=(--benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true
      --benchmark_format=json --benchmark_out=results/bench.json)
if [[ -n "$filter" ]]; then args+=(--benchmark_filter="$filter"); fi

mkdir -p results
echo "bench.sh: ${pin[*]:-} $bench ${args[*]}" >&2
start=$SECONDS
# The console gets the JSON too (--benchmark_format); the file is what the tables read.
"${pin[@]}" "$bench" "${args[@]}" >/dev/null
echo "bench.sh: vpc_bench ran $((SECONDS - start)) s" >&2
# The figure needs matplotlib (Debian: python3-matplotlib): a python3 earlier in PATH (a pyenv, a
# venv) may lack it where the system's has it.
py=python3
if ! python3 -c 'import matplotlib' 2>/dev/null && /usr/bin/python3 -c 'import matplotlib' 2>/dev/null
then
  py=/usr/bin/python3
fi
if [[ -z "$filter" || "${VPC_BENCH_WRITE_DOCS:-0}" == 1 ]]; then
  mkdir -p docs/figures
  "$py" scripts/bench_table.py results/bench.json --markdown docs/benchmarks.md \
    --figure docs/figures/step_scaling.png
else
  "$py" scripts/bench_table.py results/bench.json
fi
