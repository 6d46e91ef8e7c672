#!/usr/bin/env bash
# Certified against sampled motion validation in OMPL planning (docs/ompl.md): builds
# kinsweep_ompl_motions and runs it for both robots, one process each (side by side on
# two cores), each with its own seeded queries. The tables go to stdout and to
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
status=0
for robot in panda justin_like_fixed; do
  "$build/bench/kinsweep_ompl_motions" --robot "$robot" --queries "$queries" "$@" >"$build/ompl_motions_$robot.md" &
done
wait -n || status=1
wait -n || status=1
cat "$build/ompl_motions_panda.md" "$build/ompl_motions_justin_like_fixed.md"
exit $status
