#!/usr/bin/env bash
# The closed loop in MuJoCo (docs/closed-loop.md): builds kinsweep_closed_loop, runs the
# Panda's episodes and writes the tables (stdout and BUILD_DIR/closed_loop_panda.txt), the
# per-episode CSV (BUILD_DIR/closed_loop_panda.csv) and docs/closed_loop_panda.png.
#   bench/closed_loop/run.sh [BUILD_DIR] [EPISODES] [SEED] [extra kinsweep_closed_loop options]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-build}
episodes=${2:-1000}
seed=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
python=${PYTHON:-/usr/bin/python3}
cmake --build "$build" -j2 --target kinsweep_closed_loop
cd "$root"
"$build/bench/closed_loop/kinsweep_closed_loop" --episodes "$episodes" --seed "$seed" \
  --csv "$build/closed_loop_panda.csv" "$@" | tee "$build/closed_loop_panda.txt"
"$python" "$here/plot.py" --out "$root/docs/closed_loop_panda.png" "$build/closed_loop_panda.csv"
