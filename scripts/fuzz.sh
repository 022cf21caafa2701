#!/usr/bin/env bash
# Builds the libFuzzer targets with clang, AddressSanitizer and UBSan, and runs each over
# its corpus in fuzz/corpus/ for SECONDS (default 30), or with `ci`: a fixed seed and a
# fixed number of inputs (about 20 s each here), so that CI is repeatable. New inputs that
# add coverage go to build-fuzz/corpus-*; a crash leaves crash-* files in build-fuzz/ and
# fails the script.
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
  "./fuzz/fuzz_$target" "${limits[@]}" "${runs[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
      -print_final_stats=1 "corpus-$target" "../fuzz/corpus/$target" 2>&1 | tail -n 12
done
