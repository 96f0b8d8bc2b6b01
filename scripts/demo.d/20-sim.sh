#!/usr/bin/env bash
# Demo step (camera/sim/eval): render a short indoor flight with the thesis's
# 480x480 hyperbolic-mirror camera, keep one frame, and plot the trajectory
# (the ground truth evaluated against itself draws the top view).
set -euo pipefail
: "${APLOOP_BIN:?}" "${APLOOP_DEMO_OUT:?}"
out="$APLOOP_DEMO_OUT/sim"
mkdir -p "$out"
"$APLOOP_BIN" sim --scene indoor --camera cata480 --preset short --supersampling 1 --seed 1 \
  --overwrite --out "$out/indoor-short"
frames=("$out"/indoor-short/mav0/cam0/data/*.png)
cp "${frames[$(( ${#frames[@]} / 2 ))]}" "$out/indoor_frame.png"
"$APLOOP_BIN" eval --gt "$out/indoor-short" --est "$out/indoor-short/groundtruth.tum" \
  --overwrite --out "$out/trajectory" >/dev/null
cp "$out/trajectory/top_view.png" "$out/indoor_trajectory.png"
echo "sim demo: EuRoC dataset   $out/indoor-short"
echo "sim demo: a frame         $out/indoor_frame.png"
echo "sim demo: trajectory plot $out/indoor_trajectory.png"
