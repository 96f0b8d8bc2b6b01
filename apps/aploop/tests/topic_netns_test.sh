#!/usr/bin/env bash
# Two "hosts" on one "WLAN" (scripts/netns-hosts.sh: two network namespaces,
# veth pairs on a bridge). `aploop topic pub` runs in one, `aploop topic
# echo --count` in the other, twice: with Cyclone DDS's default
# configuration (SPDP discovery over multicast, which the bridge forwards)
# and with multicast off and unicast peers given in CYCLONEDDS_URI (what a
# WLAN that drops multicast needs). Needs root (or CAP_NET_ADMIN) for `ip
# netns`; without it the test says why and skips.
set -euo pipefail
bin="$(realpath "$1")"
src="$(realpath "$2")"
# shellcheck source=../../../scripts/netns-hosts.sh
source "$src/scripts/netns-hosts.sh"

netns_session 2
tmp="$NETNS_TMP"
na="${NETNS_NAMES[0]}" nb="${NETNS_NAMES[1]}"

export ROS_DOMAIN_ID=$(( ($$ % 200) + 1 ))

# pub in namespace a, echo --count 3 in namespace b; CYCLONEDDS_URI of each side.
run_pair() {
  local mode="$1" uri_a="$2" uri_b="$3"
  CYCLONEDDS_URI="$uri_a" ip netns exec "$na" "$bin" topic pub /wheelpi1/pose \
    geometry_msgs/msg/PoseStamped "{header: {frame_id: $mode}, pose: {position: {x: 2.5}}}" \
    --rate 10 >"$tmp/pub.txt" 2>&1 &
  local pub=$!
  netns_track "$pub"
  set +e
  CYCLONEDDS_URI="$uri_b" ip netns exec "$nb" "$bin" topic echo /wheelpi1/pose --count 3 \
    --timeout 10 >"$tmp/echo.txt" 2>"$tmp/echo.err"
  local code=$?
  set -e
  kill "$pub" 2>/dev/null || true
  wait "$pub" 2>/dev/null || true
  if [ "$code" -ne 0 ]; then
    echo "$mode: echo in $nb exited $code"
    cat "$tmp/echo.err" "$tmp/pub.txt"
    exit 1
  fi
  test "$(grep -c '^---$' "$tmp/echo.txt")" -eq 3
  grep -q "^  frame_id: $mode\$" "$tmp/echo.txt"
  grep -q '^    x: 2.5$' "$tmp/echo.txt"
  echo "$mode: 3 messages from $na reached $nb"
}

run_pair multicast "" ""
run_pair unicast "$(netns_unicast_uri "${NETNS_IFACES[0]}" "${NETNS_ADDRS[1]}")" \
  "$(netns_unicast_uri "${NETNS_IFACES[1]}" "${NETNS_ADDRS[0]}")"
echo "topic netns ok"
