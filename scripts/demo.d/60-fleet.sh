#!/usr/bin/env bash
# Demo step (fleet): the vo step's run.mcap checked and listed (aploop mcap
# info), then played over Cyclone DDS on a domain of its own while `aploop
# record` records it again: the messages of both files side by side.
set -euo pipefail
: "${APLOOP_BIN:?}" "${APLOOP_DEMO_OUT:?}"
out="$APLOOP_DEMO_OUT/fleet"
mkdir -p "$out"
src="$APLOOP_DEMO_OUT/vo/fused/run.mcap"
if [ ! -s "$src" ]; then
  echo "fleet demo: no $src (the vo step writes it); skipped"
  exit 0
fi
echo "fleet demo: the vo run as a ROS 2 recording"
"$APLOOP_BIN" mcap info "$src" | sed 's/^/  /'
export ROS_DOMAIN_ID=$(( ($$ % 200) + 1 ))
"$APLOOP_BIN" record /evo/pose /imu /tf --duration 6 --quiet --overwrite --out "$out/replayed.mcap" >"$out/record.txt" &
rec=$!
sleep 1.5
"$APLOOP_BIN" play "$src" --rate 2 --delay 1 --quiet
wait $rec
echo "fleet demo: played over DDS (domain $ROS_DOMAIN_ID) and recorded again:"
sed 's/^/  /' "$out/record.txt"
echo "fleet demo: outputs        $out/replayed.mcap (open it in Foxglove or with ros2 bag)"
