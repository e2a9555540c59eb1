#!/usr/bin/env bash
# Views used by every registered solver on one instance at rcc 0.99 and 1.0
# (Kaba Table 1 layout, one column), with each RL agent's plan and its best
# answer during training. Usage: bench/solver_table.sh INSTANCE [seconds] [episodes]
set -euo pipefail
cd "$(dirname "$0")/.."
INST=$1; T=${2:-20}; EP=${3:-20000}
OUT=$(mktemp -d)
SOLVERS=$(./build/vpbench solvers --json | /usr/bin/python3 -c 'import json,sys; print(" ".join(s["name"] for s in json.load(sys.stdin)))')
for rcc in 0.99 1; do
  for s in $SOLVERS; do
    extra=(); [[ $s == rl-* ]] && extra=(--param episodes=$EP)
    ./build/vpbench solve "$INST" --solver "$s" --rcc $rcc --time-limit $T "${extra[@]}" -q \
      -o "$OUT/$s-$rcc.json" || true
  done
done
/usr/bin/python3 - "$OUT" $SOLVERS <<'PY'
import json, sys, os
out, solvers = sys.argv[1], sys.argv[2:]
print("| solver | rcc 0.99 | rcc 1.0 | time 0.99 / 1.0 (s) |")
print("|---|---|---|---|")
for s in solvers:
    cells, times = [], []
    for rcc in ("0.99", "1"):
        p = os.path.join(out, f"{s}-{rcc}.json")
        if not os.path.exists(p):
            cells.append("-"); times.append("-"); continue
        d = json.load(open(p))
        c = f"{len(d['selected'])}"
        if d.get("lower_bound") is not None: c += f" (bound {d['lower_bound']:.0f})"
        for b in d.get("alternatives", []):
            if b["name"] == "best_during_training": c += f"; best in training {len(b['selected'])}"
        if d["status"] not in ("feasible", "optimal", "time_limit"): c += f" [{d['status']}]"
        cells.append(c); times.append(f"{d['time_s']:.1f}")
    print(f"| {s} | {cells[0]} | {cells[1]} | {times[0]} / {times[1]} |")
PY
rm -rf "$OUT"
