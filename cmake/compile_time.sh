#!/usr/bin/env bash
# Compiler (and linker) launcher that times every command it runs: one line per translation unit
# or link, "<wall s> <user s> <sys s> <max RSS kB> <output file>", appended to $VPC_TIME_LOG
# (default: compile_times.log in the working directory of the command). Uses /usr/bin/time (Debian
# package `time`). To see where a clean build spends its time:
#   cmake --preset release -DCMAKE_CXX_COMPILER_LAUNCHER=$PWD/cmake/compile_time.sh
#   VPC_TIME_LOG=$PWD/times.log cmake --build --preset release -j 2
#   sort -rn -k2 times.log | head        # by CPU time; wall time depends on the load
set -euo pipefail
out=unknown
prev=
for a in "$@"; do
  if [ "$prev" = "-o" ]; then out=$a; fi
  prev=$a
done
exec /usr/bin/time -a -o "${VPC_TIME_LOG:-compile_times.log}" -f "%e %U %S %M ${out//%/%%}" "$@"
