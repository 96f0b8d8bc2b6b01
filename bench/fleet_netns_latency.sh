#!/usr/bin/env bash
# Latency of the DDS transport between two network namespaces joined by
# veth pairs on a bridge (the "two hosts on a WLAN" set-up of
# apps/aploop/tests/topic_netns_test.sh): fleet_transport --role pong in
# one namespace, --role ping in the other. Needs root.
# Usage: bench/fleet_netns_latency.sh build/bench/fleet_transport [pose|image] [count]
set -euo pipefail
bin="$(realpath "$1")"
payload="${2:-pose}"
count="${3:-2000}"
test "$(id -u)" -eq 0 || { echo "needs root (ip netns)"; exit 2; }
tag=$(( $$ % 100000 ))
na="aplba$tag" nb="aplbb$tag" br="aplbr$tag" va="aplxa$tag" vb="aplxb$tag"
cleanup() {
  [ -n "${pong:-}" ] && kill "$pong" 2>/dev/null || true
  ip netns del "$na" 2>/dev/null || true
  ip netns del "$nb" 2>/dev/null || true
  ip link del "$br" 2>/dev/null || true
}
trap cleanup EXIT
ip netns add "$na"
ip netns add "$nb"
ip link add "$br" type bridge
ip link set "$br" up
for side in a b; do
  ns="$na" v="$va" addr="10.232.0.1"
  if [ "$side" = b ]; then ns="$nb" v="$vb" addr="10.232.0.2"; fi
  ip link add "$v" type veth peer name "${v}p"
  ip link set "$v" netns "$ns"
  ip link set "${v}p" master "$br" up
  ip -n "$ns" addr add "$addr/24" dev "$v"
  ip -n "$ns" link set "$v" up
  ip -n "$ns" link set lo up
done
domain=$(( (tag % 200) + 1 ))
ip netns exec "$nb" "$bin" --role pong --domain "$domain" --payload "$payload" &
pong=$!
ip netns exec "$na" "$bin" --role ping --domain "$domain" --payload "$payload" --count "$count"
wait "$pong" || true
pong=""
