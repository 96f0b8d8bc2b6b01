#!/usr/bin/env bash
# Fleet scaling (issue 13): `aploop fleet merge` with N = 2, 4, 8 robots on
# this machine (one host, loopback DDS). Robot i replays the scenario's
# robot (wheelpi1, wheelpi2, flypi in turn) of seed 1 + i / 3 under the name
# r<i>: the same paths with other odometry frames and descriptor noise.
# Prints per N: sessions merged, keyframes, the merge process's CPU time,
# the slowest robot's first keyframe -> merged (node time), the keyframe
# payload per second summed over robots, and fleet compare's verdict (1 deg,
# 2 % of travelled, 2 % scale).
# Usage: bench/fleet_scaling.sh build/bin/aploop [DURATION=25] [N...]
set -euo pipefail
bin="$(realpath "$1")"
duration="${2:-25}"
shift $(( $# >= 2 ? 2 : 1 ))
counts=("$@")
[ ${#counts[@]} -eq 0 ] && counts=(2 4 8)
tmp="$(mktemp -d)"
echo "outputs in $tmp"
kinds=(wheelpi1 wheelpi2 flypi)
for n in "${counts[@]}"; do
  export ROS_DOMAIN_ID=$(( ($$ + n) % 200 + 1 ))
  d="$tmp/n$n"
  mkdir -p "$d"
  /usr/bin/time -f "%U %S" -o "$d/time.txt" "$bin" fleet merge --duration $(( duration + 6 )) \
    --out "$d/merge.json" --quiet >"$d/merge.out" 2>&1 &
  merge=$!
  truths=()
  for (( i = 0; i < n; i++ )); do
    "$bin" fleet replay --robot "${kinds[$(( i % 3 ))]}" --name "r$i" --seed $(( 1 + i / 3 )) \
      --world indoor --duration "$duration" --quiet --truth "$d/r$i.json" >"$d/r$i.out" 2>&1 &
    truths+=("$d/r$i.json")
  done
  wait "$merge"
  wait
  read -r user sys <"$d/time.txt"
  merged=$(jq '[.sessions[] | select(.merged)] | length' "$d/merge.json")
  kfs=$(jq .merger.keyframes "$d/merge.json")
  bps=$(jq '[.robots[].keyframe_bytes_per_s] | add' "$d/merge.json")
  slowest=$(jq '[.sessions[] | select(.merged_s) | .merged_s - .first_keyframe_s] | max' "$d/merge.json")
  verdict=$("$bin" fleet compare "$d/merge.json" "${truths[@]}" | tail -1)
  awk -v n="$n" -v m="$merged" -v k="$kfs" -v u="$user" -v s="$sys" -v b="$bps" -v v="$verdict" -v w="$slowest" \
    'BEGIN { printf "N=%d: %d of %d merged, %d keyframes, merge CPU %.1f s (user %.1f), slowest first keyframe -> merged %.1f s, keyframe payload %.0f kB/s; %s\n", n, m, n, k, u + s, u, w, b / 1000, v }'
done
