#!/usr/bin/env bash
# Builds the libFuzzer targets with clang, AddressSanitizer and UBSan, and runs each over
# its corpus in fuzz/corpus/ for SECONDS (default 30), or with `ci`: a fixed seed and a
# fixed number of inputs (about 20 s each here). That is repeatable on one machine only:
# libFuzzer orders inputs of equal size as the directory lists them, so CI on another file
# system mutates other inputs (CI on 2026-12-18 found an out-of-memory that runs here missed).
# New inputs that add coverage go to build-fuzz/corpus-*; a failure leaves TARGET-crash-*
# (or -oom-, -timeout-) in build-fuzz/, prints the report and the input as base64, and fails.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
limits=(-max_total_time="$seconds")
if [ "$seconds" = ci ]; then limits=(-seed=1); fi
command -v clang++ >/dev/null || { echo "clang++ is missing (Debian package clang)"; exit 1; }
cmake -S . -B build-fuzz -DREPOSE_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_scene fuzz_snapshot fuzz_figure_set fuzz_calibration fuzz_checkpoint fuzz_cached_result
export ASAN_OPTIONS=detect_leaks=0  # VTK keeps singletons alive until exit
export UBSAN_OPTIONS=print_stacktrace=1
cd build-fuzz
for target in scene snapshot figure_set calibration checkpoint cached_result; do
  mkdir -p "corpus-$target"
  # Inputs earlier long runs found (kept as one archive rather than thousands of files).
  if [ -f "../fuzz/corpus/$target-found.tar.gz" ] && [ -z "$(ls -A "corpus-$target")" ]; then
    tar xzf "../fuzz/corpus/$target-found.tar.gz" -C "corpus-$target"
  fi
  echo "fuzz_$target: ${seconds}"
  runs=()
  if [ "$seconds" = ci ]; then runs=(-runs=$(case $target in scene) echo 150000;; snapshot) echo 20000;; calibration) echo 50000;; checkpoint) echo 20000;; cached_result) echo 50000;; *) echo 20000;; esac)); fi
  # New inputs go to a scratch corpus; the committed seeds in fuzz/corpus are read only.
  # A failure prints the report from its start (the stack of an out-of-memory or crash) and
  # the input as base64, so that a CI log alone is enough to reproduce it.
  if ! "./fuzz/fuzz_$target" "${limits[@]}" "${runs[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -artifact_prefix="./$target-" -print_final_stats=1 "corpus-$target" "../fuzz/corpus/$target" \
      >"fuzz-$target.log" 2>&1; then
    sed -n '/^==[0-9]*==/,$p' "fuzz-$target.log" | head -n 80
    tail -n 5 "fuzz-$target.log"
    for input in "./$target-"crash-* "./$target-"oom-* "./$target-"timeout-* "./$target-"leak-*; do
      [ -f "$input" ] || continue
      echo "input $input as base64 (base64 -d > input; ./fuzz/fuzz_$target input):"
      base64 -w 100 "$input" | head -n 120
    done
    exit 1
  fi
  tail -n 12 "fuzz-$target.log"
done
