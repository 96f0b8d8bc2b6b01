#!/usr/bin/env bash
# Full robots in network namespaces (issue 13): `aploop fleet merge` and
# three `aploop robot run` processes (two WheelPis on different squares and
# a FlyPi; sim renders the omnidirectional camera, EVO runs on it, and the
# robot graph's keyframe_publish node sends EVO's keyframes over the
# runtime's DDS transport), each in its own namespace on one bridge
# (scripts/netns-hosts.sh). The robots fly in lockstep (simulated time, so
# a loaded machine changes the wall time, not the run). Prints what the
# merging node received and merged, the traffic per host, and each merged
# frame against the truth: `fleet truth` aligns the robot's EVO trajectory
# to the simulator's (EVO's drift is part of the error).
# The robot files are copies of robots/wheelpi-sim.yaml and
# robots/flypi-sim.yaml with the names wheelpi1, wheelpi2 and flypi;
# wheelpi2 drives its square the other way round, the FlyPi gets a
# keyframe_publish node. Needs root and nft (Debian: nftables).
# Usage: bench/fleet_netns_robots.sh build/bin/aploop [DURATION=30] [WORLD=indoor] [KEEP_DIR]
set -euo pipefail
bin="$(realpath "$1")"
duration="${2:-30}"
world="${3:-indoor}"
keep="${4:-}"
here="$(cd "$(dirname "$0")" && pwd)"
robots="$here/../robots"
# shellcheck source=../scripts/netns-hosts.sh
source "$here/../scripts/netns-hosts.sh"
command -v nft >/dev/null || { echo "needs nft (apt-get install nftables)"; exit 2; }
NETNS_UNAVAILABLE_EXIT=2 netns_session 4 keep
tmp="$NETNS_TMP"
export ROS_DOMAIN_ID=$(( ($$ % 200) + 1 ))
for h in 0 1 2 3; do netns_count "$h"; done

sed 's/^name: wheelpi_sim/name: wheelpi1/' "$robots/wheelpi-sim.yaml" >"$tmp/wheelpi1.yaml"
# The same square from the same start, clockwise: other views, the same room.
sed -e 's/^name: wheelpi_sim/name: wheelpi2/' \
  -e 's/waypoints: \[.*\]/waypoints: [1.5, -1.0, -1.0, -1.0, -1.0, 1.0, 1.5, 1.0, 1.5, 0.0]/' \
  "$robots/wheelpi-sim.yaml" >"$tmp/wheelpi2.yaml"
sed -e 's/^name: flypi-sim/name: flypi/' \
  -e 's/^  evo_trajectory: {type: trajectory}/&\n  keyframes_out: {type: keyframe_publish}/' \
  -e '$a\  - {from: evo.frame, to: keyframes_out.frame, policy: fifo, capacity: 16}' \
  "$robots/flypi-sim.yaml" >"$tmp/flypi.yaml"
for r in wheelpi1 wheelpi2 flypi; do
  grep -q "keyframes_out.frame" "$tmp/$r.yaml" || { echo "$r.yaml: no keyframe_publish"; exit 2; }
  "$bin" robot check "$tmp/$r.yaml" --sim "$world" >/dev/null
done

start=$(date +%s.%N)
# The merging node runs until the robots are done (it is stopped below).
ip netns exec "${NETNS_NAMES[0]}" "$bin" fleet merge --out "$tmp/merge.json" >"$tmp/merge.out" 2>"$tmp/merge.err" &
merge=$!
netns_track $merge
pids=()
n=1
for r in wheelpi1 wheelpi2 flypi; do
  ip netns exec "${NETNS_NAMES[$n]}" "$bin" robot run "$tmp/$r.yaml" --sim "$world" \
    --duration "$duration" --clock lockstep --out "$tmp/$r" >"$tmp/$r.out" 2>&1 &
  pids+=($!)
  netns_track $!
  n=$(( n + 1 ))
done
rc=0
for i in 0 1 2; do wait "${pids[$i]}" || { rc=$?; echo "robot $((i + 1)) exited $rc (see $tmp)"; }; done
sleep 3  # the last keyframes reach the merging node
kill -TERM "$merge"
wait "$merge" || true
end=$(date +%s.%N)
secs=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
echo "$world, $duration s simulated in lockstep, $secs s wall"
netns_traffic "$secs" merge wheelpi1 wheelpi2 flypi
jq -r '.robots[] | "\(.robot): \(.keyframes) keyframes, \(.keyframe_bytes_per_s | floor) B/s of keyframe payload (wall)"' "$tmp/merge.json"
jq -r '.sessions[] | "session \(.robot) #\(.session): \(.keyframes) keyframes, merged \(.merged); first keyframe at sim \(.first_stamp) s, merged at sim \(.merged_stamp // "-") s"' "$tmp/merge.json"
jq -r '"merger: \(.merger.keyframes) keyframes, \(.merger.verified) of \(.merger.verifications) verified, \(.merger.rejected_inconsistent) rejected"' "$tmp/merge.json"
# One truth file per session (EVO restarts its frame when it loses
# tracking): the session's EVO poses from its first keyframe to the next
# session's first keyframe (the first session from the start).
truths=()
for r in wheelpi1 wheelpi2 flypi; do
  mapfile -t starts < <(jq -r --arg r "$r" '[.sessions[] | select(.robot == $r) | .first_stamp] | sort | .[]' "$tmp/merge.json")
  for i in "${!starts[@]}"; do
    range=()
    [ "$i" -gt 0 ] && range+=(--from "${starts[$i]}")
    [ $((i + 1)) -lt ${#starts[@]} ] && range+=(--until "${starts[$((i + 1))]}")
    if "$bin" fleet truth --robot "$r" --gt "$tmp/$r/truth.tum" --est "$tmp/$r/evo_trajectory.tum" \
      "${range[@]}" --out "$tmp/$r.$((i + 1)).truth.json"; then
      truths+=("$tmp/$r.$((i + 1)).truth.json")
    fi
  done
done
"$bin" fleet compare "$tmp/merge.json" "${truths[@]}" \
  --max-rotation-deg 1 --max-translation-pct 2 --max-scale-pct 2 || rc=$?
if [ -n "$keep" ]; then mkdir -p "$keep" && cp -r "$tmp"/. "$keep"/; fi
exit "$rc"
