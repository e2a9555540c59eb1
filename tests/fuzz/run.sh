#!/usr/bin/env bash
# Builds the libFuzzer targets with -fsanitize=fuzzer,address,undefined (clang)
# and runs each for SECONDS (default 60) on its seed corpus in
# tests/fuzz/corpus/<target>/, printing executions and findings per target.
# Usage: tests/fuzz/run.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/../.."
SECONDS_EACH=${1:-60}; shift || true
TARGETS=("$@"); ((${#TARGETS[@]})) || TARGETS=(vpi orlib_scp orlib_rail solution view_csv view_json rl_model campaign bal records tour vpb)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVPBENCH_FUZZ=ON \
  -DVPBENCH_BUILD_BENCH=OFF > /dev/null
cmake --build build-fuzz -j"$(nproc)" --target $(printf 'fuzz_%s ' "${TARGETS[@]}")
rm -rf build-fuzz/findings && mkdir -p build-fuzz/findings
for t in "${TARGETS[@]}"; do
  corpus=tests/fuzz/corpus/$t
  work=build-fuzz/corpus-$t
  mkdir -p "$work"
  log=build-fuzz/fuzz-$t.log
  # JSON inputs need room for deep nesting (the depth limit is 64 levels,
  # nlohmann's own recursion would fail near 10^5): 1 MB inputs.
  case $t in solution|view_json|rl_model|campaign|records|tour) max_len=1048576 ;; *) max_len=65536 ;; esac
  set +e
  UBSAN_OPTIONS=halt_on_error=1 ./build-fuzz/tests/fuzz/fuzz_$t "$work" "$corpus" -max_total_time="$SECONDS_EACH" -max_len=$max_len \
    -artifact_prefix=build-fuzz/findings/$t- -print_final_stats=1 > "$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -a -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  found=$(ls build-fuzz/findings/ 2>/dev/null | grep -c "^$t-" || true)
  echo "$t: $execs executions in ${SECONDS_EACH}s, exit $rc, $found findings"
done
