#!/usr/bin/env bash
# End-to-end checks of `aploop afford` and `aploop scene`. $1 = aploop binary, $2 = source dir.
set -euo pipefail
bin="$1"
src="$2"
sc="$src/data/scenarios"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$("$bin" afford "$sc/scenario2.json" --main "cutting board" --secondary plate --json)
verdict() { echo "$out" | jq -r --arg a "$1" '.actions[] | select(.action == $a) | .verdict'; }
[ "$(echo "$out" | jq '.actions | length')" = 33 ] || fail "all actions listed"
[ "$(verdict "put on top")" = "not allowed" ] || fail "put on top should be blocked by the towers"
echo "$out" | jq -r '.actions[] | select(.action == "put on top") | .reason' | grep -q "has shape 3" \
  || fail "reason names the subgraph"
[ "$(echo "$out" | jq '.actions[] | select(.action == "put on top") | .layer')" = 2 ] || fail "layer"
[ "$(verdict punch)" = allowed ] || fail "punch is always allowed"
[ "$(verdict lever)" = "needs high-level knowledge" ] || fail "lever needs knowledge"

out=$("$bin" afford "$sc/scenario4.json" --main cucumber --primitives)
echo "$out" | grep -q "cut .*allowed" || fail "cut afforded"
echo "$out" | grep -q "grasp(cucumber)" || fail "primitives printed"

"$bin" scene "$sc/scenario3.json" --dot "$tmp/s3.dot" >"$tmp/scene.txt" 2>/dev/null
grep -q "T 1 T N A" "$tmp/scene.txt" || fail "SEM rows printed"
grep -q "bowl: \[1: bowl+table\] \[3: bowl+table+red apple\]" "$tmp/scene.txt" || fail "structure"
grep -q "graph scene" "$tmp/s3.dot" || fail "dot written"

set +e
"$bin" afford "$sc/scenario3.json" --main sauce 2>"$tmp/err"
rc=$?
set -e
[ $rc -eq 2 ] || fail "absent main exit $rc"
grep -q "scenario3.json: --main 'sauce' is absent" "$tmp/err" || fail "message: $(cat "$tmp/err")"
"$bin" afford --help | grep -q "Example:" || fail "afford --help example"
"$bin" scene --help | grep -q "Example:" || fail "scene --help example"
echo "sec_afford_test: ok"
