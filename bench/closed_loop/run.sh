#!/usr/bin/env bash
# The closed loop in MuJoCo (docs/closed-loop.md): builds kinsweep_closed_loop, runs one
# robot's episodes and writes the tables (stdout and BUILD_DIR/closed_loop_ROBOT.txt), the
# per-episode CSV (BUILD_DIR/closed_loop_ROBOT.csv) and docs/closed_loop_ROBOT.png.
#   bench/closed_loop/run.sh [BUILD_DIR] [EPISODES] [SEED] [extra kinsweep_closed_loop options]
# ROBOT is panda unless the extra options hold --robot NAME (panda, justin_like):
#   bench/closed_loop/run.sh build 1000 1 --robot justin_like
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-build}
episodes=${2:-1000}
seed=${3:-1}
shift $(( $# < 3 ? $# : 3 ))
robot=panda
args=("$@")
for ((i = 0; i + 1 < ${#args[@]}; ++i)); do
  if [[ ${args[i]} == --robot ]]; then robot=${args[i + 1]}; fi
done
python=${PYTHON:-/usr/bin/python3}
cmake --build "$build" -j2 --target kinsweep_closed_loop
cd "$root"
"$build/bench/closed_loop/kinsweep_closed_loop" --episodes "$episodes" --seed "$seed" \
  --csv "$build/closed_loop_$robot.csv" "$@" | tee "$build/closed_loop_$robot.txt"
"$python" "$here/plot.py" --out "$root/docs/closed_loop_$robot.png" "$build/closed_loop_$robot.csv"
