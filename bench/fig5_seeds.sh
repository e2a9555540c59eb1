#!/usr/bin/env bash
# Tamassia et al. Fig. 5 over seeds: the embedded city, and Trafalgar-21
# where ../shared/data/bal holds it, explored by 1, 2, 3 and 5 robots with
# every strategy (coordination per direction bin, the default) and with the
# coordinated strategy as published (per voxel), for seeds 1..S and each
# budget. Writes OUT/<scene>-<budget>-s<seed>[-voxel]/ (explore's sweep
# folders) and prints mean ± sd of the observed fraction over the seeds.
# Usage: bench/fig5_seeds.sh OUT [seeds=5] [budgets="400 600 800"]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=$1; SEEDS=${2:-5}; BUDGETS=${3:-"400 600 800"}
VP=./build/vpbench
BAL=../shared/data/bal/problem-21-11315-pre.txt
scenes=(city)
if [[ -f $BAL ]]; then scenes+=(trafalgar); else echo "fig5_seeds: $BAL absent, city only" >&2; fi
for scene in "${scenes[@]}"; do
  src=(--scene city)
  [[ $scene == trafalgar ]] && src=("$BAL" --metres-per-unit 20)
  for b in $BUDGETS; do
    for s in $(seq 1 "$SEEDS"); do
      d="$OUT/$scene-$b-s$s"
      [[ -f $d/fig5.jsonl ]] || $VP explore "${src[@]}" --robots 1,2,3,5 --strategy all --budget "$b" --seed "$s" \
        --no-plot -q -o "$d"
      [[ -f $d-voxel/fig5.jsonl ]] || $VP explore "${src[@]}" --robots 1,2,3,5 --strategy coordinated \
        --coordination voxel --budget "$b" --seed "$s" --no-plot -q -o "$d-voxel"
    done
  done
done
/usr/bin/python3 - "$OUT" <<'PY'
import json, sys, glob, os, statistics as st
rows = {}
for f in glob.glob(os.path.join(sys.argv[1], "*", "fig5.jsonl")):
    name = os.path.basename(os.path.dirname(f))
    scene, budget = name.split("-")[:2]
    voxel = name.endswith("-voxel")
    for line in open(f):
        r = json.loads(line)
        strategy = r["strategy"] + (" (per voxel)" if voxel else "")
        rows.setdefault((scene, int(budget), strategy, r["robots"]), []).append(r["observed_fraction"])
print("| scene | budget m | strategy | robots | seeds | observed fraction, mean ± sd |")
print("|---|---:|---|---:|---:|---:|")
for (scene, budget, strategy, robots), v in sorted(rows.items()):
    sd = st.stdev(v) if len(v) > 1 else float("nan")
    print(f"| {scene} | {budget} | {strategy} | {robots} | {len(v)} | {st.mean(v):.3f} ± {sd:.3f} |")
PY
