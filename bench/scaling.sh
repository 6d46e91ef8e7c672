#!/usr/bin/env bash
# Cycle cost against the number of bodies and against chain depth (docs/performance.md#scaling).
# Builds nothing: runs kinsweep_scaling RUNS times, then plots the per-figure medians
# into docs/img/scaling_{bodies,depth}.png and prints the tables.
#   bench/scaling.sh [BUILD_DIR] [RUNS] [TIME_MS]
# TIME_MS: timing budget per row and mode (default 600). The merged figures go to
# BUILD_DIR/scaling.json.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
runs=${2:-3}
time_ms=${3:-600}
python=${PYTHON:-/usr/bin/python3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$runs"); do
  echo "run $i of $runs" >&2
  "$build/bench/kinsweep_scaling" --time-ms "$time_ms" --json "$out/run$i.json" >"$out/run$i.txt"
done
cat "$out/run1.txt"
echo
"$python" "$here/scaling_plot.py" --out-dir "$here/../docs/img" --merged "$build/scaling.json" "$out"/run*.json
