#!/usr/bin/env bash
# Demo step (vo): EVO over a short indoor flight (the sim step's, else a
# 3 s one rendered here), fused with the IMU and VO only; prints both drifts
# next to the ground truth and keeps the fused top view.
set -euo pipefail
: "${APLOOP_BIN:?}" "${APLOOP_DEMO_OUT:?}"
out="$APLOOP_DEMO_OUT/vo"
mkdir -p "$out"
dataset="$APLOOP_DEMO_OUT/sim/indoor-short"
if [ ! -s "$dataset/mav0/cam0/data.csv" ] || [ ! -s "$dataset/groundtruth.tum" ]; then
  dataset="$out/indoor-3s"
  "$APLOOP_BIN" sim --scene indoor --camera cata480 --preset short --duration 3 --supersampling 1 \
    --seed 1 --quiet --overwrite --out "$dataset" >/dev/null
fi
"$APLOOP_BIN" vo run --dataset "$dataset" --mcap --quiet --overwrite --out "$out/fused" >/dev/null
"$APLOOP_BIN" vo run --dataset "$dataset" --imu off --quiet --overwrite --out "$out/vo-only" >/dev/null
cp "$out/fused/top_view.png" "$out/trajectory.png"

row() {  # name, summary.json
  jq -r --arg name "$1" '"\($name)|\(.alignment)|\(.path_length_m)|\(.ate_rmse_m)|\(.final_displacement_m)|\(.drift_percent)"' "$2" |
    awk -F'|' '{ printf "  %-16s %-6s %8.3f %9.4f %10.4f %8.2f\n", $1, $2, $3, $4, $5, $6 }'
}
echo "vo demo: $(grep -vc '^#' "$dataset/groundtruth.tum") ground-truth poses, $(tail -n +2 "$dataset/mav0/cam0/data.csv" | wc -l) frames from $dataset"
printf '  %-16s %-6s %8s %9s %10s %8s\n' run align "path[m]" "ATE[m]" "final[m]" "drift[%]"
printf '  %-16s %-6s %8.3f %9.4f %10.4f %8.2f\n' "ground truth" - "$(jq .path_length_m "$out/fused/summary.json")" 0 0 0
row "fused VO + IMU" "$out/fused/summary.json"
row "VO only" "$out/vo-only/summary.json"
echo "  (VO only gets its scale from the ground truth through the Sim(3) alignment; fused is metric"
echo "   on its own, SE(3) alignment; on a 3 s flight its scale has not settled yet, see docs/benchmarks.md)"
echo "vo demo: outputs           $out/fused (with run.mcap, a ROS 2 recording), $out/vo-only"
echo "vo demo: trajectory plot   $out/trajectory.png"
