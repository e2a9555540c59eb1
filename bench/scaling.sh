#!/usr/bin/env bash
# Scaling study (docs/performance.md, "Scaling"): the embedded knot at detail
# D (25 600, 102 400, 409 600 faces) seen from sphere:V views (300, 1 000,
# 3 000). For each size: extraction (wall, peak memory), load (`info` wall),
# greedy, lambda-greedy, local search and lagrangian with a time limit (their
# covers and lagrangian's bound), one RL agent's time per episode. Writes
# OUT/scaling.tsv, prints a table and the exponent b of time ~ nonzeros^b
# fitted per measure, and draws OUT/scaling.png (log-log, gnuplot).
# Usage: bench/scaling.sh OUT [details="1 2 4"] [views="300 1000 3000"] [seconds=10]
# VPBENCH=path runs another binary (default ./build/vpbench).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=$1; DETAILS=${2:-"1 2 4"}; VIEWS=${3:-"300 1000 3000"}; T=${4:-10}
VP=${VPBENCH:-./build/vpbench}
mkdir -p "$OUT"
TSV=$OUT/scaling.tsv
[[ -f $TSV ]] || printf 'detail\tviews\tfaces\tnonzeros\textract_s\textract_mb\tload_s\tgreedy_s\tgreedy_views\tlambda_s\tlambda_views\tlocal_views\tlagr_views\tlagr_bound\trl_episode_s\n' > "$TSV"
field() { /usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); v=d.get(sys.argv[2]); print("" if v is None else v)' "$1" "$2"; }
for d in $DETAILS; do
  for v in $VIEWS; do
    grep -q "^$d	$v	" "$TSV" && continue
    inst=$OUT/knot-d$d-v$v.vpb
    /usr/bin/time -f '%e %M' -o "$OUT/time.txt" $VP extract --scene knot --detail "$d" --views "sphere:$v" -q -o "$inst"
    read -r ex_s ex_kb < "$OUT/time.txt"
    /usr/bin/time -f '%e' -o "$OUT/time.txt" $VP info "$inst" --json > "$OUT/info.json"
    load_s=$(cat "$OUT/time.txt")
    faces=$(field "$OUT/info.json" faces); nnz=$(field "$OUT/info.json" nnz)
    row=("$d" "$v" "$faces" "$nnz" "$ex_s" "$((ex_kb / 1024))" "$load_s")
    for s in greedy lambda-greedy; do
      $VP solve "$inst" --solver $s --time-limit "$T" -q -o "$OUT/sol.json"
      row+=("$(field "$OUT/sol.json" time_s)" "$(field "$OUT/sol.json" objective)")
    done
    $VP solve "$inst" --solver local-search --time-limit "$T" -q -o "$OUT/sol.json"
    row+=("$(field "$OUT/sol.json" objective)")
    $VP solve "$inst" --solver lagrangian --time-limit "$T" -q -o "$OUT/sol.json"
    row+=("$(field "$OUT/sol.json" objective)" "$(field "$OUT/sol.json" lower_bound)")
    $VP solve "$inst" --solver rl-sarsa --param episodes=3 --time-limit 600 -q -o "$OUT/sol.json"
    row+=("$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["time_s"] / 3)' "$OUT/sol.json")")
    (IFS=$'\t'; echo "${row[*]}") >> "$TSV"
    rm -f "$inst"
  done
done
/usr/bin/python3 - "$TSV" "$OUT" <<'PY'
import csv, math, sys, os
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
out = sys.argv[2]
print("| faces | views | nonzeros | extract s | extract MB | load s | greedy s (views) | λ-greedy s (views) | local search views | lagrangian views / bound | RL s/episode |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in rows:
    print(f"| {int(r['faces']):,} | {int(r['views']):,} | {int(r['nonzeros'])/1e6:.1f} M | {float(r['extract_s']):.2f} | {r['extract_mb']} | "
          f"{float(r['load_s']):.2f} | {float(r['greedy_s']):.3f} ({float(r['greedy_views']):.0f}) | {float(r['lambda_s']):.3f} ({float(r['lambda_views']):.0f}) | "
          f"{float(r['local_views']):.0f} | {float(r['lagr_views']):.0f} / {r['lagr_bound'] or '-'} | {float(r['rl_episode_s']):.3f} |")
def slope(key):
    pts = [(math.log(float(r["nonzeros"])), math.log(float(r[key]))) for r in rows if r[key] and float(r[key]) > 0]
    if len(pts) < 2: return float("nan")
    mx = sum(x for x, _ in pts) / len(pts); my = sum(y for _, y in pts) / len(pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)
measures = [("extract_s", "extraction"), ("extract_mb", "extraction peak memory"), ("load_s", "load"),
            ("greedy_s", "greedy"), ("lambda_s", "λ-greedy"), ("rl_episode_s", "RL episode (SARSA)")]
print("\n| measure | exponent b in nonzeros^b |\n|---|---:|")
for key, name in measures: print(f"| {name} | {slope(key):.2f} |")
with open(os.path.join(out, "scaling.dat"), "w") as f:
    for r in sorted(rows, key=lambda r: int(r["nonzeros"])):
        f.write(" ".join([r["nonzeros"]] + [r[k] or "NaN" for k, _ in measures if k != "extract_mb"]) + "\n")
with open(os.path.join(out, "scaling.gp"), "w") as g:
    g.write(f'set terminal pngcairo size 900,600\nset output "{os.path.join(out, "scaling.png")}"\n'
            'set logscale xy\nset xlabel "nonzeros"\nset ylabel "seconds"\nset key left top\nset grid\n'
            f'set title "vpbench on the knot: time against instance size (2-core VM)"\n')
    cols = [n for k, n in measures if k != "extract_mb"]
    g.write("plot " + ", ".join(f'"{os.path.join(out, "scaling.dat")}" using 1:{i + 2} with points pointsize 1.5 title "{n}"'
                                for i, n in enumerate(cols)) + "\n")
os.system(f'gnuplot "{os.path.join(out, "scaling.gp")}"')
PY
