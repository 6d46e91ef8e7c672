#!/usr/bin/env bash
# Certified against sampled motion validation in OMPL planning (docs/ompl.md): builds
# kinsweep_ompl_motions and runs it for each robot, one process each, two at a time (the
# machine's two cores), each with its own seeded queries. The tables go to stdout and to
# BUILD_DIR/ompl_motions_<robot>.md.
#   bench/ompl_motions.sh [BUILD_DIR] [QUERIES] [extra kinsweep_ompl_motions options]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build=${1:-build}
queries=${2:-100}
shift $(( $# < 2 ? $# : 2 ))
cmake --build "$build" -j2 --target kinsweep_ompl_motions
cd "$root"
robots=(panda justin_like_fixed justin_like_base)
status=0
running=0
for robot in "${robots[@]}"; do
  if (( running == 2 )); then
    wait -n || status=1
    running=$((running - 1))
  fi
  "$build/bench/kinsweep_ompl_motions" --robot "$robot" --queries "$queries" "$@" >"$build/ompl_motions_$robot.md" &
  running=$((running + 1))
done
while (( running > 0 )); do
  wait -n || status=1
  running=$((running - 1))
done
for robot in "${robots[@]}"; do cat "$build/ompl_motions_$robot.md"; done
exit $status
