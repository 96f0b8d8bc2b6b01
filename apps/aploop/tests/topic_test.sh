#!/usr/bin/env bash
# aploop topic end to end on this machine: a publisher in the background,
# then list (names and types from discovery), echo --count, hz, a one-shot
# pub reaching an echo started before it, and bad input (exit 2, one line).
# A domain and a namespace of this run keep parallel runs apart.
set -euo pipefail
bin="$1"
tmp="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
export ROS_DOMAIN_ID=$(( ($$ % 200) + 1 ))
ns="/cli$$"

for sub in list info echo hz pub; do
  "$bin" topic "$sub" --help >"$tmp/help.txt"
  grep -q "Example: aploop topic $sub" "$tmp/help.txt" || { echo "no example in topic $sub --help"; exit 1; }
done

"$bin" topic pub "$ns/pose" geometry_msgs/msg/PoseStamped \
  '{header: {frame_id: map}, pose: {position: {x: 1.5, y: -2}}}' --rate 20 --stamp >"$tmp/pub.txt" &
pids+=($!)

"$bin" topic list -t --timeout 2 >"$tmp/list.txt"
grep -qx "$ns/pose \[geometry_msgs/msg/PoseStamped\]" "$tmp/list.txt" \
  || { echo "list misses $ns/pose:"; cat "$tmp/list.txt"; exit 1; }

"$bin" topic echo "$ns/pose" --count 3 --timeout 10 >"$tmp/echo.txt"
test "$(grep -c '^---$' "$tmp/echo.txt")" -eq 3
grep -q '^  frame_id: map$' "$tmp/echo.txt"
grep -q '^    x: 1.5$' "$tmp/echo.txt"
grep -q '^    y: -2.0$' "$tmp/echo.txt"
grep -q '^    w: 1.0$' "$tmp/echo.txt"
# --stamp: wall-clock seconds since 1970 (after 2020-01-01).
sec="$(grep -m1 '^    sec: ' "$tmp/echo.txt" | awk '{print $2}')"
test "$sec" -gt 1577836800 || { echo "--stamp gave sec $sec"; exit 1; }

"$bin" topic info "$ns/pose" >"$tmp/info.txt"
grep -qx 'Type: geometry_msgs/msg/PoseStamped' "$tmp/info.txt"
grep -qx 'Publisher count: 1' "$tmp/info.txt"

"$bin" topic hz "$ns/pose" --duration 2.5 --timeout 5 >"$tmp/hz.txt"
rate="$(grep -m1 '^average rate: ' "$tmp/hz.txt" | awk '{print $3}')"
test -n "$rate" || { echo "hz printed no rate:"; cat "$tmp/hz.txt"; exit 1; }
# 20 Hz published; arrival times here, so a loaded machine may stretch it.
awk -v r="$rate" 'BEGIN { exit !(r > 10 && r < 40) }' || { echo "hz rate $rate for 20 Hz"; exit 1; }
grep -q 'std dev: .*window: ' "$tmp/hz.txt"

# A one-shot publish that waits for the echo started before it. The echo is
# reliable: a best-effort reader may match the writer a moment after the
# writer matched it, and lose a single sample sent in between (seen once
# under load); reliable delivery resends it.
"$bin" topic echo "$ns/tf" --type tf2_msgs/msg/TFMessage --qos-profile default --count 1 --timeout 15 >"$tmp/tf.txt" &
echo_pid=$!
"$bin" topic pub "$ns/tf" tf2_msgs/TFMessage \
  '{transforms: [{header: {frame_id: world}, child_frame_id: robot1/map, transform: {translation: {x: 4}}}]}' \
  --count 1 --wait-matching 1 >/dev/null
wait "$echo_pid"
grep -q '^- header:$' "$tmp/tf.txt"
grep -q '^  child_frame_id: robot1/map$' "$tmp/tf.txt"
grep -q '^      x: 4.0$' "$tmp/tf.txt"

# Nothing published: exit 1 with a reason.
set +e
"$bin" topic echo "$ns/nothing" --timeout 0.5 >/dev/null 2>"$tmp/err.txt"
code=$?
set -e
test "$code" -eq 1 || { echo "echo of nothing exited $code"; exit 1; }
grep -q "no publisher of $ns/nothing" "$tmp/err.txt"

# Bad input: exit 2 and one line naming the problem.
expect_bad() {
  local what="$1" pattern="$2"
  shift 2
  set +e
  "$@" >/dev/null 2>"$tmp/err.txt"
  local code=$?
  set -e
  test "$code" -eq 2 || { echo "$what: exit $code, not 2"; cat "$tmp/err.txt"; exit 1; }
  test "$(wc -l <"$tmp/err.txt")" -eq 1 || { echo "$what: not one line"; cat "$tmp/err.txt"; exit 1; }
  grep -q -- "$pattern" "$tmp/err.txt" || { echo "$what: '$pattern' not in"; cat "$tmp/err.txt"; exit 1; }
}
expect_bad "bad value" "pose.position.x: 'abc' is not a number" \
  "$bin" topic pub /p geometry_msgs/msg/PoseStamped '{pose: {position: {x: abc}}}' --count 1
expect_bad "unknown field" "positon: unknown field" \
  "$bin" topic pub /p geometry_msgs/msg/Pose '{positon: {x: 1}}' --count 1
expect_bad "not YAML" "not YAML" "$bin" topic pub /p geometry_msgs/msg/Point '{x: [1' --count 1
expect_bad "unknown type" "TYPE 'std_msgs/msg/Strin': unknown message type" \
  "$bin" topic pub /p std_msgs/msg/Strin '{}' --count 1
expect_bad "bad topic" "must not contain" "$bin" topic pub 'a//b' geometry_msgs/msg/Point --count 1
expect_bad "bad rate" "rate" "$bin" topic pub /p geometry_msgs/msg/Point --rate 0
expect_bad "bad domain" "ROS_DOMAIN_ID = '233'" env ROS_DOMAIN_ID=233 "$bin" topic list --timeout 0
expect_bad "bad qos" "unknown profile 'fast'" "$bin" topic echo /p --qos-profile fast --timeout 0.1
expect_bad "stamp without header" "has no header" \
  "$bin" topic pub /p geometry_msgs/msg/Point --stamp --count 1
expect_bad "bad echo type" "unknown message type" "$bin" topic echo /p --type nope/msg/X
echo "topic CLI ok"
