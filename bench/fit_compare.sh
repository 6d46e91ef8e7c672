#!/usr/bin/env bash
# Fits every bundled robot (kinsweep fit, 12 points) and compares the fitted model with
# the hull-vertex model: usage bench/fit_compare.sh [BUILD_DIR] (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=$(mktemp -d)
data=tests/data
echo "| robot | bodies | static points per body, hull / fitted | static radius mean [m] | check cycle [us] | speed-up | min distance [m] |"
echo "|---|---|---|---|---|---|---|"
while read -r urdf srdf name; do
  args=()
  [ "$srdf" != "-" ] && args=(--srdf "$data/$srdf")
  "$build/kinsweep" fit "$data/$urdf" "${args[@]}" --points 12 --out "$out/$name.yaml" >/dev/null 2>&1
  "$build/bench/kinsweep_fit_compare" "$data/$urdf" "$out/$name.yaml" "$([ "$srdf" != "-" ] && echo "$data/$srdf")" "$name"
done <<'LIST'
panda/panda.urdf panda/panda.srdf panda
panda/panda_primitives.urdf - panda_primitives
ur5/ur5.urdf ur5/ur5.srdf ur5
stretch/stretch_re2.urdf stretch/stretch_description_standard.srdf stretch
talos/talos.urdf talos/talos.srdf talos
justin_like/justin_like.urdf - justin_like
LIST
