#!/usr/bin/env bash
# Instructions (Ir) per monitor cycle (of kinsweep-rt: valgrind cannot run OpenCV's start-up code) for every row of a benchmark file, by callgrind:
#   bench/callgrind.sh [BUILD_DIR] [BENCH.json] [CYCLES]
# Collects inside run_cycle only (--toggle-collect), so model loading, the split
# timings and the flop replay of `kinsweep bench` are not counted. run_cycle runs
# max(10, CYCLES/10) warm-up + CYCLES times per row.
set -euo pipefail
build=${1:-build}
bench=${2:-$(dirname "$0")/fig8.json}
cycles=${3:-20}
calls=$(( cycles + (cycles / 10 > 10 ? cycles / 10 : 10) ))
out=$(mktemp -d)
rows=$(python3 -c 'import json,sys; print("\n".join(r["name"] for r in json.load(open(sys.argv[1]))["rows"]))' "$bench")
printf '%-18s %14s %14s %14s %14s\n' row "Ir/cycle" "sweep" "reduction" "update_dist"
while IFS= read -r row; do
  valgrind --tool=callgrind --callgrind-out-file="$out/cg.out" --toggle-collect='kinsweep::run_cycle*' \
    "$build/kinsweep-rt" bench "$bench" --row "$row" --cycles "$cycles" --no-baselines --no-verdict >/dev/null 2>"$out/err"
  callgrind_annotate --inclusive=yes "$out/cg.out" 2>/dev/null >"$out/ann"
  ir() { { grep -E "$1" "$out/ann" || true; } | head -1 | awk '{gsub(",", "", $1); print $1}'; }
  total=$(grep -E '^summary:' "$out/cg.out" | awk '{print $2}')
  sweep=$(ir ':kinsweep::sweep\(')
  reduce=$(ir ':kinsweep::(PointReducer::reduce|reduce_points)\(')
  dist=$(ir ':kinsweep::update_distances\(')
  printf '%-18s %14d %14d %14d %14d\n' "$row" $(( total / calls )) $(( ${sweep:-0} / calls )) \
    $(( ${reduce:-0} / calls )) $(( ${dist:-0} / calls ))
done <<<"$rows"
rm -rf "$out"
