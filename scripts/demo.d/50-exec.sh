#!/usr/bin/env bash
# The closed loop in the physics simulator: scenario 2 executed by the arm
# (take the apples off the board, put the board on the plate), then scenario
# 1 with faults over seeded trials, then scenario 4 with a failed cut
# (pictures in keyframes/, a film of it).
set -euo pipefail
out="$APLOOP_DEMO_OUT/exec"
"$APLOOP_BIN" execute scenario2 --action "put on top" --main "cutting board" \
  --secondary plate --out "$out/scenario2" --overwrite --quiet
# An escalated trial (exit 1) is a result, not a demo failure; bad input or
# an internal error (2, 3) is.
set +e
"$APLOOP_BIN" execute scenario1 --action "push together" --main "red apple" \
  --secondary pedestal --faults all=0.2 --trials 5 --no-pictures --out "$out/scenario1-faults" \
  --overwrite --quiet
code=$?
set -e
[ "$code" -le 1 ]
echo "exec: $out/scenario2/report.md, keyframes in $out/scenario2/keyframes/"
# Scenario 4's story with the kitchen rules: the first cut does not separate
# the cucumber (seed 1 of cut-fail and slip faults at 30 %), the loop sees
# no piece, cuts again and puts the knife back into its holder; filmed.
set +e
"$APLOOP_BIN" execute scenario4 --action cut --main cucumber --secondary knife \
  --rules "$APLOOP_ROOT/data/rules/kitchen.json" --faults cut-fail=0.3,slip=0.3 --seed 1 \
  --animation --out "$out/scenario4" --overwrite --quiet >"$out/scenario4.txt"
code=$?
set -e
[ "$code" -le 1 ]
grep -h "^\[plan\|fault:" "$out/scenario4/events.log" | sed 's/^/  /'
echo "exec: scenario 4 $(head -1 "$out/scenario4.txt"): $out/scenario4/keyframes/, $out/scenario4/animation.mp4"
grep -h "Trials:" "$out/scenario1-faults/report.md" || true
