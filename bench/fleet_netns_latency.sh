#!/usr/bin/env bash
# Latency of the DDS transport between two network namespaces joined by
# veth pairs on a bridge (scripts/netns-hosts.sh, the "two hosts on a WLAN"
# set-up of the namespace tests): fleet_transport --role pong in one
# namespace, --role ping in the other. Needs root.
# Usage: bench/fleet_netns_latency.sh build/bench/fleet_transport [pose|image] [count]
set -euo pipefail
bin="$(realpath "$1")"
payload="${2:-pose}"
count="${3:-2000}"
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=../scripts/netns-hosts.sh
source "$here/../scripts/netns-hosts.sh"
if netns_skip_reason; then echo "$NETNS_REASON"; exit 2; fi
cleanup() {
  [ -n "${pong:-}" ] && kill "$pong" 2>/dev/null || true
  netns_hosts_down
}
trap cleanup EXIT
netns_hosts_up 2 || { echo "$NETNS_REASON"; exit 2; }
domain=$(( ($$ % 200) + 1 ))
ip netns exec "${NETNS_NAMES[1]}" "$bin" --role pong --domain "$domain" --payload "$payload" &
pong=$!
ip netns exec "${NETNS_NAMES[0]}" "$bin" --role ping --domain "$domain" --payload "$payload" \
  --count "$count"
wait "$pong" || true
pong=""
