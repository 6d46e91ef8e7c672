#!/usr/bin/env bash
# The slipping base (docs/closed-loop.md#a-slipping-base): base-only episodes of the
# Justin-class model with the wheels sliding at S, the model declaring S or nothing, for
# S = 0.05 (the scene's) and 0.2 m/s. Two runs at a time, one per core; the outputs go to
# BUILD_DIR/slip_<S>_<declared|undeclared>.txt and their rows to stdout.
#   bench/closed_loop/slip.sh [BUILD_DIR] [EPISODES] [SEED]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-build}
episodes=${2:-200}
seed=${3:-1}
cmake --build "$build" -j2 --target kinsweep_closed_loop
cd "$root"
# The scene with another declared slip_speed, beside the original (its paths are relative).
trap 'rm -f "$here"/.slip_scene_*.yaml' EXIT
for d in 0 0.05 0.2; do
  sed "s/slip_speed: 0.05}/slip_speed: $d}/" "$here/justin_scene.yaml" >"$here/.slip_scene_$d.yaml"
done
run() {  # S declared-speed name
  "$build/bench/closed_loop/kinsweep_closed_loop" --robot justin_like --episodes "$episodes" --seed "$seed" \
    --sensitivity 1 --base-only --slip "$1" --model "$here/.slip_scene_$2.yaml" >"$build/slip_$1_$3.txt"
}
for s in 0.05 0.2; do
  run "$s" "$s" declared &
  run "$s" 0 undeclared &
  wait -n
  wait -n
done
for f in "$build"/slip_0.05_declared.txt "$build"/slip_0.05_undeclared.txt "$build"/slip_0.2_declared.txt \
         "$build"/slip_0.2_undeclared.txt; do
  echo "== $f"
  grep -E "^\| 1 \||without the monitor|base slip" "$f"
done
