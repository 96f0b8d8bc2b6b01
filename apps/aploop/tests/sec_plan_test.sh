#!/usr/bin/env bash
# End-to-end checks of `aploop plan`: the four thesis scenarios, JSON output,
# exit codes and one-line errors for bad input. $1 = aploop binary, $2 = source dir.
set -euo pipefail
bin="$1"
src="$2"
sc="$src/data/scenarios"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# steps as "action|main|secondary" lines of the best plan
steps() { jq -r '.plans[0].steps[] | "\(.action)|\(.main)|\(.secondary // "")"'; }

out=$("$bin" plan "$sc/scenario1.json" --action "push together" --main "red apple" --secondary pedestal --json)
[ "$(echo "$out" | jq -r .status)" = solved ] || fail "scenario 1 status"
[ "$(echo "$out" | steps)" = "push together|red apple|pedestal" ] || fail "scenario 1 plan: $(echo "$out" | steps)"

out=$("$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate --json)
expected=$'put on top|red apple|table\nput on top|green apple|table\nput on top|cutting board|plate'
[ "$(echo "$out" | steps)" = "$expected" ] || fail "scenario 2 plan: $(echo "$out" | steps)"
[ "$(echo "$out" | jq .plans[0].actions)" = 3 ] || fail "scenario 2 actions"
[ "$(echo "$out" | jq .plans[0].sec_length)" = 12 ] || fail "scenario 2 sec_length"

out=$("$bin" plan "$sc/scenario3.json" --action pour --main bottle --secondary bowl --json)
expected=$'put on top|red apple|table\npour|bottle|bowl'
[ "$(echo "$out" | steps)" = "$expected" ] || fail "scenario 3 plan: $(echo "$out" | steps)"

out=$("$bin" plan "$sc/scenario4.json" --action cut --main cucumber --secondary knife --json)
[ "$(echo "$out" | steps)" = "cut|cucumber|knife" ] || fail "scenario 4 without rules: cut now"
out=$("$bin" plan "$sc/scenario4.json" --action cut --main cucumber --secondary knife \
  --rules "$src/data/rules/kitchen.json" --json)
expected=$'put on top|green apple|table\nput on top|cucumber|cutting board\ncut|cucumber|knife'
[ "$(echo "$out" | steps)" = "$expected" ] || fail "scenario 4 with rules: $(echo "$out" | steps)"

# --all: every solution ranked, the first equals the best, ranks never go down.
out=$("$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate \
  --all --max-length 4 --max-plans 50 --json)
[ "$(echo "$out" | jq '.plans | length')" = 50 ] || fail "--all keeps --max-plans plans"
[ "$(echo "$out" | jq '.solutions > 50')" = true ] || fail "--all counts all solutions"
[ "$(echo "$out" | jq '[.plans[].actions] == ([.plans[].actions] | sort)')" = true ] || fail "--all ranking"

# Text output and --output (atomic write).
"$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate \
  --output "$tmp/plan.txt"
grep -q "1. put on top: red apple -> table" "$tmp/plan.txt" || fail "text plan"

# PDDL export: domain, problem and our plan in the IPC format with its cost.
"$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate \
  --emit-pddl "$tmp/pddl" >/dev/null 2>&1
grep -q "(:requirements .*" "$tmp/pddl/domain.pddl" || fail "domain.pddl"
grep -q "(:goal (done))" "$tmp/pddl/problem.pddl" || fail "problem.pddl"
[ "$(tail -1 "$tmp/pddl/plan.txt")" = "; cost = 3012 (general cost)" ] || fail "plan.txt cost"
[ "$(grep -c '^(' "$tmp/pddl/plan.txt")" = 3 ] || fail "plan.txt steps"

# Unsolvable within the limit: exit 1, status unsolvable, no plans.
set +e
out=$("$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate \
  --max-length 2 --json)
rc=$?
set -e
[ $rc -eq 1 ] || fail "unsolvable exit code $rc"
[ "$(echo "$out" | jq -r .status)" = unsolvable ] || fail "unsolvable status"
[ "$(echo "$out" | jq '.plans | length')" = 0 ] || fail "unsolvable plans"

# Bad input: exit 2 and exactly one line on stderr naming the file/object/problem.
expect_error() {  # expected-substring, then the command
  local want="$1"; shift
  set +e
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  set -e
  [ $rc -eq 2 ] || fail "exit $rc (want 2) for: $*"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "not one line: $(cat "$tmp/err")"
  grep -qF -- "$want" "$tmp/err" || fail "message '$(cat "$tmp/err")' lacks '$want'"
}
expect_error "scenario3.json: target main 'sauce' is absent" \
  "$bin" plan "$sc/scenario3.json" --action pour --main sauce --secondary bowl
expect_error "target main 'mug': no such object" \
  "$bin" plan "$sc/scenario1.json" --action push --main mug
expect_error "unknown action 'teleport'" \
  "$bin" plan "$sc/scenario1.json" --action teleport --main "red apple"
expect_error "'put on top' needs a secondary object" \
  "$bin" plan "$sc/scenario1.json" --action "put on top" --main "red apple"
echo '{"format": "aploop.scene/1", "objects": [' >"$tmp/broken.json"
expect_error "broken.json: malformed JSON" \
  "$bin" plan "$tmp/broken.json" --action push --main x
cat >"$tmp/asym.json" <<'JSON'
{"format": "aploop.scene/1", "objects": [{"id": 0, "name": "table", "kinds": ["support"]},
  {"id": 1, "name": "cup", "on": "table"}], "sem": ["0 T", "N 1"]}
JSON
expect_error "asym.json: relation matrix is not symmetric at 'cup'-'table'" \
  "$bin" plan "$tmp/asym.json" --action push --main cup
cat >"$tmp/cycle.json" <<'JSON'
{"format": "aploop.scene/1", "objects": [{"id": 0, "name": "table", "kinds": ["support"]},
  {"id": 1, "name": "a", "on": "b"}, {"id": 2, "name": "b", "on": "a"}],
 "touching": [["a", "b"]]}
JSON
expect_error "cycle.json: support cycle through object 'a'" \
  "$bin" plan "$tmp/cycle.json" --action push --main a
expect_error "planner.max_length = 0: must be >= 1" \
  "$bin" plan "$sc/scenario1.json" --action push --main "red apple" --max-length 0
expect_error "missing.json: no such file" \
  "$bin" plan "$tmp/missing.json" --action push --main a
expect_error "unknown recipe 'soup'" \
  "$bin" plan "$sc/scenario4.json" --recipe soup --rules "$src/data/rules/kitchen.json"

# --help has an example.
"$bin" plan --help | grep -q "Example:" || fail "plan --help example"
echo "sec_plan_test: ok"
