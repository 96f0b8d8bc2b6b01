#!/usr/bin/env bash
# The fleet of apps/aploop/tests/fleet_netns_test.sh under network faults
# (issue 13): `aploop fleet merge` and three `aploop fleet replay` robots,
# each in its own network namespace (scripts/netns-hosts.sh), with
# LOSS % of every robot host's packets dropped at random both ways
# (nftables numgen; tc netem is not in this kernel) and the FlyPi's link
# cut for CUT seconds in the middle of its run. Prints the merge result
# against the truth (fleet compare) and the traffic per host (nftables
# byte counters on each veth) and per keyframe topic (CDR payload, from the
# merge summary). Needs root and nft (Debian: nftables).
# Usage: bench/fleet_netns_faults.sh build/bin/aploop [LOSS=10] [CUT=10] [RATE=1] [WORLD=indoor]
set -euo pipefail
bin="$(realpath "$1")"
loss="${2:-10}"
cut="${3:-10}"
rate="${4:-1}"
world="${5:-indoor}"
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=../scripts/netns-hosts.sh
source "$here/../scripts/netns-hosts.sh"
command -v nft >/dev/null || { echo "needs nft (apt-get install nftables)"; exit 2; }
NETNS_UNAVAILABLE_EXIT=2 netns_session 4 keep
tmp="$NETNS_TMP"
export ROS_DOMAIN_ID=$(( ($$ % 200) + 1 ))
for h in 0 1 2 3; do netns_count "$h"; done
if [ "$loss" -gt 0 ]; then for h in 1 2 3; do netns_loss "$h" "$loss"; done; fi
duration=40
wall=$(awk -v d="$duration" -v r="$rate" 'BEGIN { print d / r + 8 }')
scenario=(--world "$world" --seed 1 --duration "$duration" --rate "$rate" --quiet)
start=$(date +%s.%N)
ip netns exec "${NETNS_NAMES[0]}" "$bin" fleet merge --duration "$wall" --out "$tmp/merge.json" >"$tmp/merge.out" 2>"$tmp/merge.err" &
merge=$!
netns_track $merge
n=1
for r in wheelpi1 wheelpi2 flypi; do
  ip netns exec "${NETNS_NAMES[$n]}" "$bin" fleet replay --robot $r "${scenario[@]}" --truth "$tmp/$r.json" >"$tmp/$r.out" 2>&1 &
  netns_track $!
  n=$(( n + 1 ))
done
# The FlyPi flies from sim 10 s: cut its link at sim 20 s for CUT seconds.
sleep "$(awk -v r="$rate" 'BEGIN { print 20 / r }')"
if [ "$cut" -gt 0 ]; then
  echo "cutting flypi's link for $cut s"
  netns_link_down 3
  sleep "$cut"
  netns_link_up 3
fi
wait "$merge"
end=$(date +%s.%N)
cat "$tmp/merge.out"
secs=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
echo "$world, loss $loss %, cut $cut s, rate $rate, $secs s"
netns_traffic "$secs" merge wheelpi1 wheelpi2 flypi
jq -r '.robots[] | "\(.robot): \(.keyframes) keyframes, \(.keyframe_bytes_per_s | floor) B/s of keyframe payload"' "$tmp/merge.json"
jq -r '"merger: \(.merger.keyframes) keyframes, \(.merger.verified) of \(.merger.verifications) verified, \(.merger.rejected_inconsistent) rejected, dropped unsound \(.dropped_unsound)"' "$tmp/merge.json"
"$bin" fleet compare "$tmp/merge.json" "$tmp/wheelpi1.json" "$tmp/wheelpi2.json" "$tmp/flypi.json" \
  --max-rotation-deg 1 --max-translation-pct 2 --max-scale-pct 2 || true
