#!/usr/bin/env bash
# Two "hosts" on one "WLAN": two network namespaces, each with a veth pair
# whose other end is on a bridge in the root namespace. `aploop topic pub`
# runs in one, `aploop topic echo --count` in the other, twice: with Cyclone
# DDS's default configuration (SPDP discovery over multicast, which the
# bridge forwards) and with multicast off and unicast peers given in
# CYCLONEDDS_URI (what a WLAN that drops multicast needs). Needs root (or
# CAP_NET_ADMIN) for `ip netns`; without it the test says why and skips.
set -euo pipefail
bin="$(realpath "$1")"

skip() {
  echo "SKIPPED: $*"
  exit 0
}
test "$(id -u)" -eq 0 || skip "network namespaces need root (running as uid $(id -u))"
command -v ip >/dev/null || skip "no 'ip' command (iproute2)"

# Names of this run (interface names are at most 15 characters).
tag=$(( $$ % 100000 ))
na="aplna$tag" nb="aplnb$tag" br="aplbr$tag"
va="aplva$tag" vb="aplvb$tag"
subnet="10.$(( 200 + tag % 50 )).$(( tag % 250 ))"
tmp="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  ip netns del "$na" 2>/dev/null || true
  ip netns del "$nb" 2>/dev/null || true
  ip link del "$br" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT

ip netns add "$na" 2>"$tmp/err" || skip "ip netns add failed: $(head -1 "$tmp/err")"
ip netns add "$nb"
ip link add "$br" type bridge
ip link set "$br" up
for side in a b; do
  ns="$na" v="$va" addr="$subnet.1"
  if [ "$side" = b ]; then ns="$nb" v="$vb" addr="$subnet.2"; fi
  ip link add "$v" type veth peer name "${v}p"
  ip link set "$v" netns "$ns"
  ip link set "${v}p" master "$br" up
  ip -n "$ns" addr add "$addr/24" dev "$v"
  ip -n "$ns" link set "$v" up
  ip -n "$ns" link set lo up
done

export ROS_DOMAIN_ID=$(( (tag % 200) + 1 ))

# pub in namespace a, echo --count 3 in namespace b; CYCLONEDDS_URI of each side.
run_pair() {
  local mode="$1" uri_a="$2" uri_b="$3"
  CYCLONEDDS_URI="$uri_a" ip netns exec "$na" "$bin" topic pub /wheelpi1/pose \
    geometry_msgs/msg/PoseStamped "{header: {frame_id: $mode}, pose: {position: {x: 2.5}}}" \
    --rate 10 >"$tmp/pub.txt" 2>&1 &
  local pub=$!
  pids+=("$pub")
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
unicast() {  # own interface, the other side's address as the only peer
  echo "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"$1\"/></Interfaces>" \
       "<AllowMulticast>false</AllowMulticast></General><Discovery><Peers><Peer address=\"$2\"/>" \
       "</Peers><ParticipantIndex>auto</ParticipantIndex></Discovery></Domain></CycloneDDS>"
}
run_pair unicast "$(unicast "$va" "$subnet.2")" "$(unicast "$vb" "$subnet.1")"
echo "topic netns ok"
