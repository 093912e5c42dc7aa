#!/usr/bin/env bash
# Fuzzes vpc's readers of outside files with libFuzzer for a bounded total time:
#   fuzz_scenario  the scenario parser of vpc_run (apps/scenario/scenario.hpp);
#   fuzz_urdf      the URDF chain reader with its collision shapes and meshes;
#   fuzz_mesh      the mesh file reader (STL, OBJ, COLLADA through assimp).
#
#   scripts/fuzz.sh [seconds] [target...]   default 60 s, shared evenly by the targets (all three)
#
# Configures build/fuzz with clang and VPC_BUILD_FUZZERS=ON (nothing else), builds the targets
# (tests/fuzz), copies each target's seeds into its corpus build/fuzz/corpus[_urdf|_mesh], which
# keeps what earlier runs found, and runs the fuzzer on it. Seeds: fuzz_scenario examples/scenarios,
# tests/apps/bad, tests/fuzz/seeds; fuzz_urdf tests/fuzz/seeds_urdf; fuzz_mesh
# tests/fuzz/seeds_mesh. Exits non-zero on any finding (crash, sanitizer report, timeout, memory
# limit, unexpected error), whose input is saved as build/fuzz/artifacts/<target>-<kind>-<sha1>;
# replay it with
#   build/fuzz/tests/fuzz/<target> build/fuzz/artifacts/<file>
# Environment: FUZZ_BUILD_DIR (default build/fuzz), JOBS (build parallelism, default 2).
set -euo pipefail

seconds=${1:-60}
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -eq 0 ]; then
  echo "usage: scripts/fuzz.sh [seconds] [target...]   (seconds: a positive whole number, default" \
    "60; targets: fuzz_scenario fuzz_urdf fuzz_mesh, default all)" >&2
  exit 2
fi
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scenario fuzz_urdf fuzz_mesh)
for t in "${targets[@]}"; do
  case "$t" in
    fuzz_scenario | fuzz_urdf | fuzz_mesh) ;;
    *) echo "fuzz: unknown target '$t'; expected fuzz_scenario, fuzz_urdf or fuzz_mesh" >&2; exit 2 ;;
  esac
done
# Each target's share of the total, at least 1 s.
share=$((seconds / ${#targets[@]}))
[ "$share" -ge 1 ] || share=1
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
build=${FUZZ_BUILD_DIR:-build/fuzz}
jobs=${JOBS:-2}

# clang, libFuzzer's runtime (libclang_rt.fuzzer, in libclang-rt-14-dev) and the libraries: run
# the (idempotent) setup only when one of them is missing.
needed=(clang libclang-rt-14-dev cmake libeigen3-dev libnlopt-cxx-dev liburdfdom-dev libfcl-dev
  libassimp-dev libtinyxml2-dev libyaml-cpp-dev)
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
cmake --build "$build" --target "${targets[@]}" -j "$jobs"

artifacts=$build/artifacts
mkdir -p "$artifacts"
# Leaks inside assimp's failing importers are assimp's (tests/fuzz/lsan.supp says which).
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

# run_target <target> <corpus> <max_len> [libFuzzer options...]: runs one target for its share;
# prints its statistics; returns non-zero on a finding.
run_target() {
  local target=$1 corpus=$2 max_len=$3
  shift 3
  local log=$build/$target.log
  local inputs
  inputs=$(find "$corpus" -type f | wc -l)
  echo "fuzz: running $target for ${share} s on $corpus ($inputs inputs), log in $log"
  set +e
  "$build/tests/fuzz/$target" "$corpus" "$@" -max_total_time="$share" -max_len="$max_len" \
    -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$artifacts/$target-" -print_final_stats=1 \
    >"$log" 2>&1
  local rc=$?
  set -e
  local runs last cov
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\) ft: \([0-9]*\) corp: \([0-9]*\)\/\([^ ]*\).*/cov \1, ft \2, corpus \3 inputs (\4)/p' <<<"$last")
  echo "fuzz: $target: ${runs:-0} executions in ${share} s; ${cov:-no coverage line}"
  if [ "$rc" -ne 0 ]; then
    echo "fuzz: $target FAILED (libFuzzer exit code $rc); the finding:" >&2
    grep -E "ERROR|SUMMARY|$target:|Test unit written|runtime error" "$log" | head -n 20 >&2 || true
    ls "$artifacts" >&2
    return 1
  fi
}

failed=0
for t in "${targets[@]}"; do
  case "$t" in
    fuzz_scenario)
      # The files of tests/apps/bad name the models from their own folder (../../../models); the
      # fuzzer resolves model files from examples/scenarios (../../models).
      corpus=$build/corpus
      mkdir -p "$corpus"
      cp examples/scenarios/*.yaml tests/fuzz/seeds/*.yaml "$corpus/"
      for f in tests/apps/bad/*.yaml; do
        sed 's|\.\./\.\./\.\./models/|../../models/|' "$f" >"$corpus/bad_$(basename "$f")"
      done
      run_target fuzz_scenario "$corpus" 4096 -dict=tests/fuzz/scenario.dict || failed=1
      ;;
    fuzz_urdf)
      corpus=$build/corpus_urdf
      mkdir -p "$corpus"
      cp tests/fuzz/seeds_urdf/*.urdf "$corpus/"
      run_target fuzz_urdf "$corpus" 4096 -dict=tests/fuzz/urdf.dict || failed=1
      ;;
    fuzz_mesh)
      corpus=$build/corpus_mesh
      mkdir -p "$corpus"
      cp tests/fuzz/seeds_mesh/* "$corpus/"
      run_target fuzz_mesh "$corpus" 8192 -dict=tests/fuzz/mesh.dict || failed=1
      ;;
  esac
done
if [ "$failed" -ne 0 ]; then
  exit 1
fi
echo "fuzz: no finding"
