#!/usr/bin/env bash
# Fuzzes the scenario parser of vpc_run (apps/scenario.hpp) with libFuzzer for a bounded time.
#
#   scripts/fuzz.sh [seconds]      default 60
#
# Configures build/fuzz with clang and VPC_BUILD_FUZZERS=ON (nothing else), builds fuzz_scenario
# (tests/fuzz), copies the seeds (examples/scenarios, tests/apps/bad, tests/fuzz/seeds) into the
# corpus build/fuzz/corpus, which keeps what earlier runs found, and runs the fuzzer on it. Exits
# non-zero on any finding (crash, sanitizer report, timeout, memory limit, unexpected error),
# whose input is saved as build/fuzz/artifacts/<kind>-<sha1>; replay it with
#   build/fuzz/tests/fuzz/fuzz_scenario build/fuzz/artifacts/<file>
# Environment: FUZZ_BUILD_DIR (default build/fuzz), JOBS (build parallelism, default 2).
set -euo pipefail

seconds=${1:-60}
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -eq 0 ]; then
  echo "usage: scripts/fuzz.sh [seconds]   (a positive whole number, default 60)" >&2
  exit 2
fi
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build=${FUZZ_BUILD_DIR:-build/fuzz}
jobs=${JOBS:-2}

# clang, libFuzzer's runtime (libclang_rt.fuzzer, in libclang-rt-14-dev) and the libraries: run
# the (idempotent) setup only when one of them is missing.
needed=(clang libclang-rt-14-dev cmake libeigen3-dev libnlopt-cxx-dev liburdfdom-dev libfcl-dev
  libyaml-cpp-dev)
for p in "${needed[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    echo "fuzz: $p is missing; running scripts/setup.sh"
    bash scripts/setup.sh
    break
  fi
done
cxx=$(command -v clang++ || true)
if [ -z "$cxx" ]; then
  echo "fuzz: clang++ not found" >&2
  exit 1
fi

mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DVPC_BUILD_FUZZERS=ON -DVPC_BUILD_TESTS=OFF -DVPC_BUILD_EXAMPLES=OFF \
  -DVPC_BUILD_BENCHMARKS=OFF -DVPC_BUILD_APPS=OFF >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" --target fuzz_scenario -j "$jobs"

# The seeds. The files of tests/apps/bad name the models from their own folder (../../../models);
# the fuzzer resolves model files from examples/scenarios (../../models).
corpus=$build/corpus
artifacts=$build/artifacts
mkdir -p "$corpus" "$artifacts"
cp examples/scenarios/*.yaml tests/fuzz/seeds/*.yaml "$corpus/"
for f in tests/apps/bad/*.yaml; do
  sed 's|\.\./\.\./\.\./models/|../../models/|' "$f" >"$corpus/bad_$(basename "$f")"
done
seeds=$(find "$corpus" -type f | wc -l)

log=$build/fuzz.log
echo "fuzz: running fuzz_scenario for ${seconds} s on $corpus ($seeds inputs), log in $log"
set +e
"$build/tests/fuzz/fuzz_scenario" "$corpus" -dict=tests/fuzz/scenario.dict \
  -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$artifacts/" -print_final_stats=1 >"$log" 2>&1
rc=$?
set -e

runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
cov=$(sed -n 's/.* cov: \([0-9]*\) ft: \([0-9]*\) corp: \([0-9]*\)\/\([^ ]*\).*/cov \1, ft \2, corpus \3 inputs (\4)/p' <<<"$last")
echo "fuzz: ${runs:-0} executions in ${seconds} s; ${cov:-no coverage line}"
if [ "$rc" -ne 0 ]; then
  echo "fuzz: FAILED (libFuzzer exit code $rc); the finding:" >&2
  grep -E 'ERROR|SUMMARY|fuzz_scenario:|Test unit written|runtime error' "$log" | head -n 20 >&2 || true
  ls "$artifacts" >&2
  exit 1
fi
echo "fuzz: no finding"
