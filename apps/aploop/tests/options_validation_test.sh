#!/usr/bin/env bash
# Option values the options structs refuse (core/validate.hpp): each must end
# with exit 2, one stderr line naming the option and the value, and nothing
# written. These once ran to exit 0 with nonsense (issue 9, bad-input audit).
set -u
bin="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }

# expect_error NAME NEEDLE OUTPUT -- command...: exit 2, one stderr line
# containing NEEDLE, OUTPUT absent and no staging or temporary file left.
expect_error() {
  local name="$1" needle="$2" output="$3"
  shift 4
  "$@" >"$tmp/out.txt" 2>"$tmp/err.txt"
  local rc=$?
  local lines
  lines=$(wc -l <"$tmp/err.txt")
  if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2: $(cat "$tmp/err.txt")"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines error lines: $(cat "$tmp/err.txt")"; return; fi
  if ! grep -qF -- "$needle" "$tmp/err.txt"; then
    bad "$name: message lacks '$needle': $(cat "$tmp/err.txt")"
    return
  fi
  if [ -n "$output" ] && [ -e "$output" ]; then bad "$name: left $output behind"; return; fi
  if ls -A "$tmp" | grep -qv -e '^out.txt$' -e '^err.txt$' -e '^clean.png$'; then
    bad "$name: left $(ls -A "$tmp" | tr '\n' ' ')"
    return
  fi
  ok "$name"
}

# --- aploop sim ---------------------------------------------------------------
sim() { "$bin" sim --scene indoor --camera cata480 --supersampling 1 --quiet "$@"; }
for v in -1 0 nan; do
  expect_error "sim --duration $v" "dataset.duration = $v: must be in (0, 3600] s" "$tmp/ds" \
    -- sim --duration "$v" --out "$tmp/ds"
done
for v in nan -1; do
  expect_error "sim --gaussian $v" "dataset.render.gaussian_sigma = $v: must be in [0, 255]" \
    "$tmp/ds" -- sim --duration 0.1 --gaussian "$v" --out "$tmp/ds"
done
for v in -0.1 nan; do
  expect_error "sim --salt-pepper $v" "dataset.render.salt_pepper = $v: must be in [0, 1]" \
    "$tmp/ds" -- sim --duration 0.1 --salt-pepper "$v" --out "$tmp/ds"
done
for v in -1 nan; do
  expect_error "sim --snapshot $v" "sim: --snapshot = $v: must lie within the flight" \
    "$tmp/shot.png" -- sim --snapshot "$v" --out "$tmp/shot.png"
done

# --- aploop noise -------------------------------------------------------------
# A small clean image (written by aploop itself, so no fixture is needed).
sim --snapshot 0 --preset short --out "$tmp/clean.png" >/dev/null 2>&1 ||
  bad "could not render the clean image"
for args in "--sigma nan|noise.sigma = nan: must be >= 0" \
            "--sigma -1|noise.sigma = -1: must be >= 0" \
            "--impulses nan|noise.impulses = nan: must be in [0, 1]" \
            "--impulses 1.5|noise.impulses = 1.5: must be in [0, 1]"; do
  opt="${args%%|*}"
  needle="${args#*|}"
  # shellcheck disable=SC2086
  expect_error "noise $opt" "$needle" "$tmp/noisy.png" -- "$bin" noise "$tmp/clean.png" "$tmp/noisy.png" $opt
done

# Valid values still work.
if sim --duration 0.1 --gaussian 0 --salt-pepper 0 --no-images --out "$tmp/ok" >/dev/null 2>&1 &&
   [ -s "$tmp/ok/groundtruth.tum" ]; then
  ok "sim with valid values"
else
  bad "sim with valid values failed"
fi
rm -rf "$tmp/ok"

if [ "$fails" -ne 0 ]; then
  echo "$fails failure(s)"
  exit 1
fi
echo "options validation CLI OK"
