#!/usr/bin/env bash
# A Google Benchmark binary run in N fresh processes; per benchmark the median,
# min and max of the per-process times. On the shared VMs this project is
# measured on, one process's figures can sit 25-60 % above the next one's
# (where the large arrays land); repetitions inside one process do not show
# that, fresh processes do.
# Usage: bench/processes.sh N BINARY [benchmark flags...]
#   e.g. bench/processes.sh 5 build/bench/bench_solvers --benchmark_filter='NonzeroPass|Greedy'
set -euo pipefail
(($# >= 2)) || { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
N=$1; BIN=$2; shift 2
[[ -x $BIN ]] || { echo "processes.sh: $BIN is not an executable (build it first)" >&2; exit 2; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
for i in $(seq "$N"); do
  "$BIN" "$@" --benchmark_format=json >"$OUT/$i.json" 2>"$OUT/$i.err" ||
    { cat "$OUT/$i.err" >&2; exit 1; }
done
/usr/bin/python3 - "$OUT" "$N" <<'PY'
import json, sys, statistics
out, n = sys.argv[1], int(sys.argv[2])
times, unit, order = {}, {}, []
for i in range(1, n + 1):
    for b in json.load(open(f"{out}/{i}.json"))["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        if b["name"] not in times:
            order.append(b["name"])
        times.setdefault(b["name"], []).append(b["real_time"])
        unit[b["name"]] = b["time_unit"]
print(f"{'benchmark':40s} {'median':>10s} {'min':>10s} {'max':>10s}  unit  processes")
for k in order:
    v = times[k]
    print(f"{k:40s} {statistics.median(v):10.0f} {min(v):10.0f} {max(v):10.0f}  {unit[k]:4s}  {len(v)}")
PY
