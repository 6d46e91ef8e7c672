#!/usr/bin/env bash
# How often STOP is not needed (docs/false-stops.md): builds kinsweep_false_stops, runs it
# and writes the JSON and docs/false_stops.png.
#   bench/false_stops.sh [BUILD_DIR] [STATES] [SEED] [extra kinsweep_false_stops options]
# The figures go to BUILD_DIR/false_stops.json; the table to stdout.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build=${1:-build}
states=${2:-300}
seed=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
python=${PYTHON:-/usr/bin/python3}
cmake --build "$build" -j2 --target kinsweep_false_stops
cd "$root"
"$build/bench/kinsweep_false_stops" --states "$states" --seed "$seed" --json "$build/false_stops.json" "$@"
"$python" "$here/false_stops_plot.py" --out "$root/docs/false_stops.png" "$build/false_stops.json"
