#!/usr/bin/env bash
# Installs every Debian 12 package vpc needs to build, test, benchmark and plot.
# Idempotent: does nothing when all are present. Works as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake g++ clang libclang-rt-14-dev
  libeigen3-dev libnlopt-cxx-dev liburdfdom-dev libfcl-dev libqhull-dev libassimp-dev
  libtinyxml2-dev
  libgtest-dev libbenchmark-dev
  libyaml-cpp-dev python3 python3-matplotlib python3-pil graphviz doxygen
  pybind11-dev python3-dev python3-numpy python3-pytest python3-setuptools python3-pip  # vpc for Python
  coinor-libipopt-dev   # the peer solver of vpc_bench only; graphviz draws docs/figures/data_flow.png
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "setup: missing packages (${missing[*]}) and neither root nor sudo; install them first" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
