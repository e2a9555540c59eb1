#!/usr/bin/env bash
# Every registered solver on the OR-Library files present in ../shared/data/orlib
# (weighted, and with all costs 1), one time limit, gaps to OPTIMA.tsv.
# Usage: bench/orlib_table.sh [seconds] [files...]   (prints a Markdown table)
set -euo pipefail
cd "$(dirname "$0")/.."
T=${1:-10}; shift || true
DATA=../shared/data/orlib
[[ -d $DATA ]] || { echo "orlib_table: $DATA absent, nothing to measure" >&2; exit 0; }
FILES=("$@"); ((${#FILES[@]})) || FILES=($DATA/scp4?.txt $DATA/scp5?.txt)
OUT=$(mktemp -d)
SOLVERS=$(./build/vpbench solvers --json | /usr/bin/python3 -c 'import json,sys; print(" ".join(s["name"] for s in json.load(sys.stdin)))')
for f in "${FILES[@]}"; do
  b=$(basename "$f" .txt)
  for variant in weighted unicost; do
    inst=$f
    if [[ $variant == unicost ]]; then
      inst=$OUT/${b}_unicost.txt
      /usr/bin/python3 - "$f" "$inst" <<'PY'
import sys
t = open(sys.argv[1]).read().split()
m, n = int(t[0]), int(t[1])
open(sys.argv[2], "w").write(" ".join([t[0], t[1]] + ["1"] * n + t[2 + n:]) + "\n")
PY
    fi
    for s in $SOLVERS; do
      ./build/vpbench solve "$inst" --solver "$s" --time-limit "$T" -q -o "$OUT/$b-$variant-$s.json" || true
    done
  done
done
/usr/bin/python3 - "$OUT" "$DATA/OPTIMA.tsv" $SOLVERS <<'PY'
import json, sys, glob, os, collections
out, optima, solvers = sys.argv[1], sys.argv[2], sys.argv[3:]
best = {}
for line in open(optima).read().splitlines()[1:]:
    c = line.split("\t")
    best[c[0]] = float(c[4])
gaps = collections.defaultdict(list)
lb_gaps = collections.defaultdict(list)
runs, bound = [], collections.defaultdict(float)
for f in sorted(glob.glob(os.path.join(out, "*.json"))):
    d = json.load(open(f))
    name, variant, solver = os.path.basename(f)[:-5].split("-", 2)
    key = name if variant == "weighted" else name + "_unicost"
    runs.append((key, variant, solver, d["objective"]))
    if d.get("lower_bound") is not None:  # the best bound vpbench computed, over all solvers
        bound[key] = max(bound[key], d["lower_bound"])
for key, variant, solver, obj in runs:
    if key in best:
        gaps[(variant, solver)].append(100 * (obj - best[key]) / best[key])
    if bound[key] > 0:
        lb_gaps[(variant, solver)].append(100 * (obj - bound[key]) / bound[key])
print("| solver | gap to best known, weighted (%) | unicost (%) | gap to vpbench's best bound, weighted (%) | unicost (%) |")
print("|---|---|---|---|---|")
fmt = lambda g: f"{sum(g)/len(g):.2f} ({len(g)} files)" if g else "-"
for s in solvers:
    print(f"| {s} | {fmt(gaps[('weighted', s)])} | {fmt(gaps[('unicost', s)])} | "
          f"{fmt(lb_gaps[('weighted', s)])} | {fmt(lb_gaps[('unicost', s)])} |")
PY
rm -rf "$OUT"
