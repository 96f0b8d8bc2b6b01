#!/usr/bin/env bash
# The installed aploop works without the source tree: installs the build into
# a temporary prefix, moves the prefix (so nothing can depend on where it was
# installed), builds tests/install_consumer against it with find_package and
# runs it, then runs the moved P/bin/aploop plan and checks it reads the
# prefix's own data.   $1 = build dir, $2 = consumer source dir, $3 = cmake.
set -euo pipefail
build="$1"
consumer="$2"
cmake="${3:-cmake}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
unset APLOOP_DATA_DIR

"$cmake" --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
mv "$tmp/prefix" "$tmp/moved"
p="$tmp/moved"
for f in bin/aploop lib/libaploop_core.a lib/libaploop_sec.a include/aploop/sec/planner.hpp \
         lib/cmake/aploop/aploopConfig.cmake lib/cmake/aploop/aploopConfigVersion.cmake \
         share/aploop/data/sec/ontology.json share/aploop/data/scenarios/scenario2.json; do
  [ -e "$p/$f" ] || fail "not installed: $f"
done
[ ! -e "$p/include/aploop/core/testing" ] || fail "test-only headers installed"
# No implementation library may leak into the installed public headers.
if grep -rlE '#include <(ceres|glog|nlohmann|opengv|spdlog|yaml-cpp|hwy)/' "$p/include"; then
  fail "installed headers include implementation libraries (listed above)"
fi

# 1. A separate project: find_package(aploop) and the public sec API.
"$cmake" -S "$consumer" -B "$tmp/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$p" >"$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log"; fail "consumer configure"; }
"$cmake" --build "$tmp/consumer" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "consumer build"; }
out=$("$tmp/consumer/plan_scenario2") || fail "consumer run (exit $?): $out"
echo "$out"
grep -qF "put on top: cutting board -> plate" <<<"$out" || fail "consumer printed no step putting the cutting board on the plate"

# 2. The installed CLI, run from elsewhere, finds the data of its own prefix.
scene="$p/share/aploop/data/scenarios/scenario2.json"
cd "$tmp"
out=$("$p/bin/aploop" plan "$scene" --action "put on top" --main "cutting board" --secondary plate --json) \
  || fail "installed aploop plan (exit $?)"
[ "$(jq -r .status <<<"$out")" = solved ] || fail "installed aploop: scenario 2 not solved: $out"
[ "$(jq .plans[0].actions <<<"$out")" = 3 ] || fail "installed aploop: scenario 2 plan is not 3 actions"
# Proof that the ontology came from the prefix, not the source tree: break
# the prefix's copy and the error must name it.
echo '{' >"$p/share/aploop/data/sec/ontology.json"
set +e
err=$("$p/bin/aploop" plan "$scene" --action "put on top" --main "cutting board" --secondary plate 2>&1 >/dev/null)
rc=$?
set -e
[ "$rc" = 2 ] || fail "broken installed ontology: exit $rc, expected 2"
grep -qF "$p/share/aploop/data/sec/ontology.json" <<<"$err" || fail "the installed aploop did not read its prefix's ontology: $err"
# 3. The commands with a program of their own (P/libexec/aploop) run from
# the moved prefix through P/bin/aploop.
for cmd in perceive execute; do
  "$p/bin/aploop" "$cmd" --help >"$tmp/help.txt" || fail "installed aploop $cmd --help (exit $?)"
  grep -qF "Usage: aploop $cmd" "$tmp/help.txt" || fail "installed aploop $cmd --help: $(head -3 "$tmp/help.txt")"
done
echo "install test: ok"
