#!/usr/bin/env bash
# aploop execute end to end: a scenario executed to success with its files,
# seeded trials with faults and their summary, escalation exits 1, bad input
# exits 2 with one line and leaves nothing behind.
set -euo pipefail
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

"$bin" execute scenario1 --action "push together" --main "red apple" --secondary pedestal \
  --out "$tmp/a" >"$tmp/a.txt" 2>"$tmp/a.err"
grep -q "^achieved" "$tmp/a.txt"
for f in events.log report.md summary.json keyframes/00_start.png keyframes/01_push_together.png \
         .aploop-output; do
  test -e "$tmp/a/$f" || { echo "missing $f"; exit 1; }
done
grep -q '"status": "achieved"' "$tmp/a/summary.json"
grep -q '"silent_failure": false' "$tmp/a/summary.json"
grep -q "predicted SEM" "$tmp/a/events.log"

# Cloud mode: the camera in the loop, its time per look in the summary.
"$bin" execute scenario1 --action "push together" --main "red apple" --secondary pedestal \
  --perception cloud --no-pictures --out "$tmp/k" >"$tmp/k.txt" 2>/dev/null
grep -q "^achieved" "$tmp/k.txt"
grep -q '"perception": "cloud"' "$tmp/k/summary.json"
grep -q '"render_ms_per_look"' "$tmp/k/summary.json"
grep -q '"silent_failure": false' "$tmp/k/summary.json"

# Trials with faults: the summary counts them; the same seed gives the same runs.
set +e
"$bin" execute scenario1 --action "push together" --main "red apple" --secondary pedestal \
  --faults dropout=0.2,spurious=0.2 --trials 3 --seed 7 --no-pictures --quiet --out "$tmp/t" >/dev/null
"$bin" execute scenario1 --action "push together" --main "red apple" --secondary pedestal \
  --faults dropout=0.2,spurious=0.2 --trials 3 --seed 7 --no-pictures --quiet --out "$tmp/u" >/dev/null
set -e
grep -q '"trials": 3' "$tmp/t/summary.json"
grep -q '"success_rate"' "$tmp/t/summary.json"
grep -q '"silent_failures": 0' "$tmp/t/summary.json"
diff <(grep -v wall_time "$tmp/t/summary.json") <(grep -v wall_time "$tmp/u/summary.json")

# Scenario 4 with the kitchen rules: the cut, the piece observed (scenario 3's
# pour takes ~50 s here: run by hand and in the benchmark, docs/exec.md).
rules="$(dirname "$0")/../../../data/rules/kitchen.json"
"$bin" execute scenario4 --action cut --main cucumber --secondary knife --rules "$rules" \
  --out "$tmp/c" >"$tmp/c.txt" 2>/dev/null
grep -q "^achieved" "$tmp/c.txt"
# The cut's keyframe (its number depends on the re-plans before it).
compgen -G "$tmp/c/keyframes/*_cut.png" >/dev/null
grep -q "(came apart)" "$tmp/c/events.log"
grep -q '"silent_failure": false' "$tmp/c/summary.json"

# No primitive for chop: escalated, exit 1, the reason said.
set +e
"$bin" execute scenario4 --action chop --main cucumber --no-pictures \
  --out "$tmp/p" >"$tmp/p.txt" 2>/dev/null
code=$?
set -e
test "$code" -eq 1
grep -q "escalated: no movement primitive for 'chop'" "$tmp/p.txt"

# Bad input: exit 2, one line naming what, no output folder.
check_bad() {
  local expect="$1"
  shift
  set +e
  "$bin" execute "$@" --out "$tmp/bad" 2>"$tmp/err.txt" >/dev/null
  local code=$?
  set -e
  test "$code" -eq 2 || { echo "'$*' exited $code"; cat "$tmp/err.txt"; exit 1; }
  test "$(wc -l <"$tmp/err.txt")" -eq 1 || { echo "'$*':"; cat "$tmp/err.txt"; exit 1; }
  grep -q -- "$expect" "$tmp/err.txt" || { echo "'$*': expected '$expect' in:"; cat "$tmp/err.txt"; exit 1; }
  test ! -e "$tmp/bad"
}
check_bad "'moon': unknown" moon --action "push together" --main a
check_bad "unknown fault 'wind'" scenario1 --action "push together" --main "red apple" --secondary pedestal --faults wind=0.1
check_bad "rate of 'slip' must be in \[0, 1\]" scenario1 --action "push together" --main "red apple" --secondary pedestal --faults slip=3
check_bad "ghost" scenario1 --action "push together" --main ghost --secondary pedestal
check_bad "unknown action" scenario1 --action "fly away" --main "red apple"
check_bad "must be contacts or cloud" scenario1 --action "push together" --main "red apple" --secondary pedestal --perception lidar
check_bad "trials" scenario1 --action "push together" --main "red apple" --secondary pedestal --trials -1
"$bin" execute --help | grep -q "Example:"
check_bad "rate of 'cut-miss' must be in \[0, 1\]" scenario4 --action cut --main cucumber --secondary knife --faults cut-miss=2
# A content needs format /2 and an open container that holds it.
sed 's|aploop.tabletop/2|aploop.tabletop/1|' "$(dirname "$0")/../../../data/tabletop/scenario3.json" >"$tmp/v1.json"
check_bad "content" "$tmp/v1.json" --action pour --main bottle --secondary bowl
sed 's|"particles": 24|"particles": 400|' "$(dirname "$0")/../../../data/tabletop/scenario3.json" >"$tmp/full.json"
check_bad "do not fit" "$tmp/full.json" --action pour --main bottle --secondary bowl
