#!/usr/bin/env bash
# `cmake --install` gives a package a program of one's own builds against: example 1, built
# alone with find_package(repose), runs.
set -euo pipefail
build=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 || fail "cmake --install: $(tail -5 "$work/install.log")"
[ -x "$work/prefix/bin/repose" ] && [ -f "$work/prefix/include/repose/engine/engine.hpp" ] \
  && [ -f "$work/prefix/lib/cmake/repose/reposeConfig.cmake" ] || fail "the install lacks the program, a header or the package"
cmake -S "$root/examples" -B "$work/b" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 \
  || fail "configuring the examples against the install: $(tail -20 "$work/configure.log")"
cmake --build "$work/b" --target energy_observer >"$work/build.log" 2>&1 || fail "building example 1: $(tail -20 "$work/build.log")"
"$work/b/energy_observer" "$work/e.csv" 2>"$work/run.err" || fail "example 1 built against the install: $(cat "$work/run.err")"
[ "$(wc -l < "$work/e.csv")" -gt 5 ] || fail "example 1 wrote $(wc -l < "$work/e.csv") lines"
"$work/prefix/bin/repose" --version || fail "the installed repose"
echo "ok: example 1 built against the installed package and ran ($(tail -1 "$work/run.err"))"
