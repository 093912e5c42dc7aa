#!/usr/bin/env bash
# Builds vpc_bench (the release preset), runs it pinned to one core with 5 repetitions, writes the
# Google Benchmark JSON to results/bench.json and prints its Markdown tables
# (scripts/bench_table.py): median and spread of every benchmark, the finite-difference / analytic
# ratio of each scenario, the horizon scaling and the NLopt algorithm comparison.
#
# Usage: bash scripts/bench.sh [filter]     filter: a --benchmark_filter regex, e.g. 'Controller'
# Environment:
#   VPC_BENCH_BUILD_DIR    build in this folder (Release) instead of the release preset's
#   VPC_BENCH_REPETITIONS  repetitions (default 5)
#   VPC_BENCH_STATES, VPC_BENCH_RECORD_SECONDS, VPC_BENCH_VERBOSE: read by vpc_bench itself (see
#                          tests/benchmark/bench_controller.cpp)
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
  cmake --build --preset release --target vpc_bench
fi
bench=$build/tests/benchmark/vpc_bench

pin=()
if command -v taskset >/dev/null 2>&1; then pin=(taskset -c 0); fi
args=(--benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true
      --benchmark_format=json --benchmark_out=results/bench.json)
if [[ -n "$filter" ]]; then args+=(--benchmark_filter="$filter"); fi

mkdir -p results
echo "bench.sh: ${pin[*]:-} $bench ${args[*]}" >&2
# The console gets the JSON too (--benchmark_format); the file is what the tables read.
"${pin[@]}" "$bench" "${args[@]}" >/dev/null
python3 scripts/bench_table.py results/bench.json
