# Sourced by tests and benchmarks (bash): N "hosts" on one "WLAN" on this
# machine, each a network namespace with a veth pair whose other end is on
# a bridge in the root namespace. Used by apps/aploop/tests/topic_netns_test.sh,
# apps/aploop/tests/fleet_netns_test.sh and bench/fleet_netns_latency.sh.
#
#   source scripts/netns-hosts.sh
#   netns_session 3                 # or skip (tests) / fail (benches), see below
#   netns_on 0 cmd ... &            # in host 0's namespace, address ${NETNS_ADDRS[0]}
#   netns_track $!                  # killed when the script ends
#   ... "$NETNS_TMP/out.txt"        # a temp folder, removed at the end
#
# Needs root (or CAP_NET_ADMIN). Names carry this shell's pid, so runs in
# parallel do not collide; interface names stay within Linux's 15 characters.

NETNS_NAMES=() NETNS_IFACES=() NETNS_ADDRS=() NETNS_BRIDGE="" NETNS_REASON=""
netns_tag=$(( $$ % 100000 ))
netns_subnet="10.$(( 200 + netns_tag % 50 )).$(( netns_tag % 250 ))"

# True (0) when namespaces cannot be made here; NETNS_REASON says why.
netns_skip_reason() {
  if [ "$(id -u)" -ne 0 ]; then
    NETNS_REASON="network namespaces need root (running as uid $(id -u))"
    return 0
  fi
  if ! command -v ip >/dev/null; then
    NETNS_REASON="no 'ip' command (iproute2)"
    return 0
  fi
  return 1
}

# Creates N namespaces (N <= 9) on one bridge, addresses <subnet>.1 .. .N/24.
# Returns 1 with NETNS_REASON when `ip netns add` fails (no permission in a
# container, no netns support); anything failing later is an error.
netns_hosts_up() {
  local n="$1" i ns v err
  NETNS_BRIDGE="aplbr$netns_tag"
  for (( i = 0; i < n; i++ )); do
    ns="apln${i}_$netns_tag"
    if ! err=$(ip netns add "$ns" 2>&1); then
      NETNS_REASON="ip netns add failed: ${err%%$'\n'*}"
      return 1
    fi
    NETNS_NAMES+=("$ns")
  done
  ip link add "$NETNS_BRIDGE" type bridge
  ip link set "$NETNS_BRIDGE" up
  for (( i = 0; i < n; i++ )); do
    ns="${NETNS_NAMES[$i]}" v="aplv${i}_$netns_tag"
    ip link add "$v" type veth peer name "${v}p"
    ip link set "$v" netns "$ns"
    ip link set "${v}p" master "$NETNS_BRIDGE" up
    ip -n "$ns" addr add "$netns_subnet.$(( i + 1 ))/24" dev "$v"
    ip -n "$ns" link set "$v" up
    ip -n "$ns" link set lo up
    NETNS_IFACES+=("$v")
    NETNS_ADDRS+=("$netns_subnet.$(( i + 1 ))")
  done
}

# Cuts host i off the bridge (its end of the link goes down) or joins it again.
netns_link_down() { ip link set "${NETNS_IFACES[$1]}p" down; }
netns_link_up() { ip link set "${NETNS_IFACES[$1]}p" up; }

netns_hosts_down() {
  local ns
  for ns in "${NETNS_NAMES[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
  [ -n "$NETNS_BRIDGE" ] && ip link del "$NETNS_BRIDGE" 2>/dev/null || true
  NETNS_NAMES=() NETNS_IFACES=()
}

# What a namespace script does first: netns_session N [KEEP]. When namespaces
# cannot be made here it prints "SKIPPED: <reason>" and exits
# NETNS_UNAVAILABLE_EXIT (77 by default, the SKIP_RETURN_CODE of the CLI
# tests, so ctest counts a skip as a skip; benchmarks set 2: they were asked
# to run). Otherwise N hosts come up, NETNS_TMP is a new temp folder and, at
# exit, every process given to netns_track is killed (SIGKILL: a robot dies
# as on a power cut), the hosts go down and NETNS_TMP is removed (KEEP=keep:
# kept and printed, for a benchmark's outputs).
NETNS_UNAVAILABLE_EXIT="${NETNS_UNAVAILABLE_EXIT:-77}"
NETNS_PIDS=() NETNS_TMP="" netns_keep_tmp=""
netns_unavailable() {
  echo "SKIPPED: $*"
  exit "$NETNS_UNAVAILABLE_EXIT"
}
netns_track() { NETNS_PIDS+=("$@"); }
netns_session_end() {
  local p
  for p in "${NETNS_PIDS[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  netns_hosts_down
  if [ -n "$netns_keep_tmp" ]; then echo "outputs in $NETNS_TMP"; else rm -rf "$NETNS_TMP"; fi
}
netns_session() {
  netns_skip_reason && netns_unavailable "$NETNS_REASON"
  netns_keep_tmp="${2:-}"
  [ -z "$netns_keep_tmp" ] || [ "$netns_keep_tmp" = keep ] || { echo "netns_session: KEEP must be 'keep'"; exit 2; }
  NETNS_TMP="$(mktemp -d)"
  trap netns_session_end EXIT
  netns_hosts_up "$1" || netns_unavailable "$NETNS_REASON"
}
# netns_on H CMD...: runs CMD in host H's namespace.
netns_on() {
  local host="$1"
  shift
  ip netns exec "${NETNS_NAMES[$host]}" "$@"
}

# CYCLONEDDS_URI for a host with multicast off: its own interface, the
# given addresses as its only peers (what a WLAN that drops multicast needs).
netns_unicast_uri() {
  local iface="$1" peers="" a
  shift
  for a in "$@"; do peers+="<Peer address=\"$a\"/>"; done
  echo "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"$iface\"/></Interfaces>" \
       "<AllowMulticast>false</AllowMulticast></General><Discovery><Peers>$peers" \
       "</Peers><ParticipantIndex>auto</ParticipantIndex></Discovery></Domain></CycloneDDS>"
}

# Drops PCT % of host i's packets, both ways, at random (nftables' numgen;
# tc netem is not in every kernel). Needs `nft` (Debian: nftables).
netns_loss() {
  local ns="${NETNS_NAMES[$1]}" pct="$2"
  ip netns exec "$ns" nft add table inet aplloss
  ip netns exec "$ns" nft add chain inet aplloss in '{ type filter hook input priority 0; }'
  ip netns exec "$ns" nft add chain inet aplloss out '{ type filter hook output priority 0; }'
  ip netns exec "$ns" nft add rule inet aplloss in iifname != lo numgen random mod 100 '<' "$pct" counter drop
  ip netns exec "$ns" nft add rule inet aplloss out oifname != lo numgen random mod 100 '<' "$pct" counter drop
}

# Counts the bytes host i sends and receives on its veth (nftables counters);
# netns_bytes i prints "<sent> <received>".
netns_count() {
  local ns="${NETNS_NAMES[$1]}"
  ip netns exec "$ns" nft add table inet aplcount
  ip netns exec "$ns" nft add chain inet aplcount in '{ type filter hook input priority -10; }'
  ip netns exec "$ns" nft add chain inet aplcount out '{ type filter hook output priority -10; }'
  ip netns exec "$ns" nft add rule inet aplcount in iifname != lo counter
  ip netns exec "$ns" nft add rule inet aplcount out oifname != lo counter
}
netns_bytes() {
  local ns="${NETNS_NAMES[$1]}" out in
  out=$(ip netns exec "$ns" nft list chain inet aplcount out | grep -o 'bytes [0-9]*' | cut -d' ' -f2)
  in=$(ip netns exec "$ns" nft list chain inet aplcount in | grep -o 'bytes [0-9]*' | cut -d' ' -f2)
  echo "$out $in"
}
# netns_traffic SECS NAME...: one line per host 0, 1, ... (named NAME...),
# bytes per second sent and received over SECS seconds.
netns_traffic() {
  local secs="$1" i=0 h out in
  shift
  for h in "$@"; do
    read -r out in < <(netns_bytes $i)
    awk -v h="$h" -v o="$out" -v n="$in" -v s="$secs" \
      'BEGIN { printf "%-9s sent %8.0f B/s  received %8.0f B/s\n", h, o / s, n / s }'
    i=$(( i + 1 ))
  done
}
