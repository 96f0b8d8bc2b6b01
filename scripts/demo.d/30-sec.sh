#!/usr/bin/env bash
# Demo step of the SEC planner: plans the four thesis scenarios (scenario 4
# without and with the kitchen rules), prints the plans and keeps JSON plans,
# PDDL files and scene-graph pictures in $APLOOP_DEMO_OUT/sec.
set -euo pipefail
root="${APLOOP_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}"
bin="${APLOOP_BIN:-$root/build/bin/aploop}"
out="${APLOOP_DEMO_OUT:-$root/out/demo}/sec"
mkdir -p "$out"
sc="$root/data/scenarios"
rules="$root/data/rules/kitchen.json"

run() {  # name, then the plan arguments
  local name="$1"; shift
  echo "-- $name"
  "$bin" plan "$@"
  "$bin" plan "$@" --json --output "$out/$name.json"
}
run scenario1 "$sc/scenario1.json" --action "push together" --main "red apple" --secondary pedestal
run scenario2 "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate \
  --emit-pddl "$out/scenario2-pddl"
run scenario3 "$sc/scenario3.json" --action pour --main bottle --secondary bowl
run scenario4-no-rules "$sc/scenario4.json" --action cut --main cucumber --secondary knife
run scenario4-kitchen-rules "$sc/scenario4.json" --action cut --main cucumber --secondary knife \
  --rules "$rules"
for n in 1 2 3 4; do
  "$bin" scene "$sc/scenario$n.json" --dot "$out/scenario$n.dot" >/dev/null 2>&1
  if command -v dot >/dev/null; then dot -Tpng "$out/scenario$n.dot" -o "$out/scenario$n.png"; fi
done
echo "SEC plans, PDDL and scene graphs are in $out"
