#!/usr/bin/env bash
# The fleet as separate hosts (issue 13): `aploop fleet merge` and three
# robots, each process in its own network namespace on one bridge
# (scripts/netns-hosts.sh), on one DDS domain. The robots are `aploop fleet
# replay` processes (synthetic keyframes of the bench/fleet_merge scenario,
# indoor world): a full `aploop robot run --sim` renders and runs EVO per
# robot, several times slower than real time on this machine, and its
# cross-robot ORB matches are too weak to merge reliably (docs/fleet.md),
# so it would neither fit CI's time nor give a bound to test.
# Faults: wheelpi2's process is killed (SIGKILL) and restarted with the
# same name and session id, a new DDS GUID and keyframe ids from 0; a
# second live process publishes keyframes as "wheelpi1" (a duplicate name).
# Bounds, fixed before running from the issue's goals: every robot's latest
# session merged, every merged frame within 1 deg, 2 % of the distance it
# travelled (worst keyframe position) and 2 % in scale; the duplicate
# counted and ignored; the restart a takeover and a second session.
# Needs root for `ip netns`; skips with the reason otherwise.
set -euo pipefail
bin="$(realpath "$1")"
src="$(realpath "$2")"
# shellcheck source=../../../scripts/netns-hosts.sh
source "$src/scripts/netns-hosts.sh"

netns_session 5
tmp="$NETNS_TMP"
export ROS_DOMAIN_ID=$(( ($$ % 200) + 1 ))
scenario=(--world indoor --seed 1 --duration 34 --rate 2 --quiet)
# Waits up to 20 s for a line matching $2 in file $1.
wait_for_line() {
  for _ in $(seq 200); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  echo "timed out waiting for '$2' in $1"
  cat "$1"
  exit 1
}

ip netns exec "${NETNS_NAMES[0]}" "$bin" --log-level info fleet merge --duration 30 --out "$tmp/merge.json" >"$tmp/merge.out" 2>"$tmp/merge.err" &
netns_track $!
merge=$!
ip netns exec "${NETNS_NAMES[1]}" "$bin" fleet replay --robot wheelpi1 "${scenario[@]}" --truth "$tmp/w1.json" \
  >"$tmp/w1.out" 2>&1 &
netns_track $!
ip netns exec "${NETNS_NAMES[2]}" "$bin" fleet replay --robot wheelpi2 "${scenario[@]}" --truth "$tmp/w2a.json" \
  >"$tmp/w2a.out" 2>&1 &
w2=$!
netns_track $w2
ip netns exec "${NETNS_NAMES[3]}" "$bin" fleet replay --robot flypi "${scenario[@]}" --truth "$tmp/fly.json" \
  >"$tmp/fly.out" 2>&1 &
netns_track $!

# wall = sim / 2 from when a replay starts publishing. The duplicate:
# another wheelpi1 (another seed: another frame and other keyframes) while
# the real one is live, sim 8-16.
wait_for_line "$tmp/merge.err" "listening to /wheelpi1/keyframes"
sleep 2
ip netns exec "${NETNS_NAMES[4]}" "$bin" fleet replay --robot wheelpi1 --world indoor --seed 2 \
  --duration 34 --rate 2 --from 8 --until 16 --quiet --wait-matching 0 >"$tmp/dup.out" 2>&1 &
netns_track $!
# wheelpi2 (from sim 4) dies after about 5 s of its run and comes back
# 3.5 s later, from sim 22: longer than the merge node's 3 s takeover
# silence (SIGKILL leaves its DDS lease alive for 10 s).
wait_for_line "$tmp/merge.err" "listening to /wheelpi2/keyframes"
sleep 5
kill -9 "$w2"
wait "$w2" 2>/dev/null || true
sleep 3.5
ip netns exec "${NETNS_NAMES[2]}" "$bin" fleet replay --robot wheelpi2 "${scenario[@]}" --from 22 \
  --truth "$tmp/w2b.json" >"$tmp/w2b.out" 2>&1 &
netns_track $!

# /tf as a ROS 2 tool would see it, from another host.
set +e
netns_on 4 "$bin" topic echo /tf --count 1 --timeout 20 >"$tmp/tf.txt" 2>"$tmp/tf.err"
tf_code=$?
wait "$merge"
merge_code=$?
set -e
cat "$tmp/merge.out"
if [ "$merge_code" -ne 0 ]; then
  echo "fleet merge exited $merge_code"
  cat "$tmp/merge.err"
  exit 1
fi
test "$tf_code" -eq 0 || { echo "no /tf message"; cat "$tmp/tf.err"; exit 1; }
grep -q 'frame_id: map' "$tmp/tf.txt"
grep -q 'child_frame_id: .*/odom' "$tmp/tf.txt"

s="$tmp/merge.json"
robot() { jq -r --arg r "$1" ".robots[] | select(.robot == \$r) | $2" "$s"; }
sessions() { jq --arg r "$1" '[.sessions[] | select(.robot == $r)] | length' "$s"; }
echo "wheelpi1: $(robot wheelpi1 .keyframes) keyframes, duplicate samples" \
  "$(robot wheelpi1 .duplicate_samples) from $(robot wheelpi1 '.duplicate_senders | length') sender(s)"
echo "wheelpi2: takeovers $(robot wheelpi2 .takeovers), sessions $(sessions wheelpi2)"
# The duplicate: counted, its sender named once, none of its keyframes used.
test "$(robot wheelpi1 '.duplicate_senders | length')" -eq 1
test "$(robot wheelpi1 .duplicate_samples)" -gt 0
test "$(robot wheelpi1 '.senders | length')" -eq 1
test "$(sessions wheelpi1)" -eq 1
grep -c "a second robot with the same name" "$tmp/merge.err" | grep -qx 1
# The restart: a takeover, a second session, no keyframe lost as a repeat.
test "$(robot wheelpi2 .takeovers)" -eq 1
test "$(robot wheelpi2 '.senders | length')" -eq 2
test "$(sessions wheelpi2)" -eq 2
test "$(jq .merger.duplicates "$s")" -eq 0
test "$(jq .dropped_unsound "$s")" -eq 0
# Accuracy against the truth the replays wrote.
"$bin" fleet compare "$s" "$tmp/w1.json" "$tmp/w2a.json" "$tmp/w2b.json" "$tmp/fly.json" \
  --max-rotation-deg 1 --max-translation-pct 2 --max-scale-pct 2
echo "fleet netns ok"
