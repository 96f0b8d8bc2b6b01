#!/usr/bin/env bash
# Option values the options structs refuse (core/validate.hpp): each must end
# with exit 2, one stderr line naming the option and the value, and nothing
# written. These once ran to exit 0 with nonsense (issue 9, bad-input audit).
set -u
bin="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

# refuse NAME NEEDLE OUTPUT command...: the command must exit 2 with exactly
# one stderr line that contains NEEDLE, and leave nothing in $tmp but the
# fixture (OUTPUT, a staging folder or a temporary file would show).
refuse() {
  local name=$1 needle=$2 output=$3
  shift 3
  local err rc problem=""
  err=$("$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -ne 2 ]; then
    problem="exit $rc, expected 2"
  elif [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ]; then
    problem="more than one line"
  elif [[ "$err" != *"$needle"* ]]; then
    problem="message lacks '$needle'"
  elif [ -e "$output" ] || [ -n "$(ls -A "$tmp" | grep -vx 'clean.png')" ]; then
    problem="left $(ls -A "$tmp" | tr '\n' ' ')behind"
  fi
  if [ -n "$problem" ]; then
    echo "FAIL: $name: $problem: $err"
    fails=$((fails + 1))
  else
    echo "ok: $name"
  fi
}

# --- aploop sim ---------------------------------------------------------------
sim() { "$bin" sim --scene indoor --camera cata480 --supersampling 1 --quiet "$@"; }
for v in -1 0 nan; do
  refuse "sim --duration $v" "dataset.duration = $v: must be in (0, 3600] s" "$tmp/ds" \
    sim --duration "$v" --out "$tmp/ds"
done
for v in nan -1; do
  refuse "sim --gaussian $v" "dataset.render.gaussian_sigma = $v: must be in [0, 255]" \
    "$tmp/ds" sim --duration 0.1 --gaussian "$v" --out "$tmp/ds"
done
for v in -0.1 nan; do
  refuse "sim --salt-pepper $v" "dataset.render.salt_pepper = $v: must be in [0, 1]" \
    "$tmp/ds" sim --duration 0.1 --salt-pepper "$v" --out "$tmp/ds"
done
for v in -1 nan; do
  refuse "sim --snapshot $v" "sim: --snapshot = $v: must lie within the flight" \
    "$tmp/shot.png" sim --snapshot "$v" --out "$tmp/shot.png"
done

# --- aploop noise -------------------------------------------------------------
# A small clean image (written by aploop itself, so no fixture is needed).
if ! sim --snapshot 0 --preset short --out "$tmp/clean.png" >/dev/null 2>&1; then
  echo "FAIL: could not render the clean image"
  exit 1
fi
for args in "--sigma nan|noise.sigma = nan: must be >= 0" \
            "--sigma -1|noise.sigma = -1: must be >= 0" \
            "--impulses nan|noise.impulses = nan: must be in [0, 1]" \
            "--impulses 1.5|noise.impulses = 1.5: must be in [0, 1]"; do
  opt="${args%%|*}"
  needle="${args#*|}"
  # shellcheck disable=SC2086
  refuse "noise $opt" "$needle" "$tmp/noisy.png" "$bin" noise "$tmp/clean.png" "$tmp/noisy.png" $opt
done

# Valid values still work.
if sim --duration 0.1 --gaussian 0 --salt-pepper 0 --no-images --out "$tmp/ok" >/dev/null 2>&1 &&
   [ -s "$tmp/ok/groundtruth.tum" ]; then
  echo "ok: sim with valid values"
else
  echo "FAIL: sim with valid values"
  fails=$((fails + 1))
fi
rm -rf "$tmp/ok"

if [ "$fails" -ne 0 ]; then
  echo "$fails failure(s)"
  exit 1
fi
echo "options validation CLI OK"
