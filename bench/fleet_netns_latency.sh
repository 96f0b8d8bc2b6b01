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
NETNS_UNAVAILABLE_EXIT=2 netns_session 2
domain=$(( ($$ % 200) + 1 ))
ip netns exec "${NETNS_NAMES[1]}" "$bin" --role pong --domain "$domain" --payload "$payload" &
pong=$!
netns_track "$pong"
ip netns exec "${NETNS_NAMES[0]}" "$bin" --role ping --domain "$domain" --payload "$payload" \
  --count "$count"
wait "$pong" || true
