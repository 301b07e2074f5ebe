#!/usr/bin/env bash
# Reliability checks (README, "Fuzzing and sanitizers"), on a machine after scripts/setup.sh:
#   1. build-asan/: every target and test with ASan + UBSan (gcc), and its whole ctest suite
#      (but package_subdirectory, which only compiles the library once more, unsanitized);
#   2. valgrind (memcheck) on `kirchhoff paper` from build/ (built here when missing);
#   3. build-fuzz/: the libFuzzer targets (clang, ASan + UBSan), each run FUZZ_SECONDS (60) from
#      the seed corpus of tests/fuzz/make_seeds.py; its executions printed.
# Fails on any test failure, sanitizer report, valgrind error or fuzzer crash (the input is left
# in build-fuzz/artifacts/). Usage: scripts/check-reliability.sh   (JOBS=2, FUZZ_SECONDS=60)
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir=$PWD
jobs=${JOBS:-2}
fuzz_seconds=${FUZZ_SECONDS:-60}
started=$(date +%s)
elapsed() { echo "$(( $(date +%s) - started )) s"; }

# Sanitizer reports end the process with an error; suppressions only for third-party code
# (tests/sanitizer/*.supp say why each is there).
export LSAN_OPTIONS="suppressions=$source_dir/tests/sanitizer/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$source_dir/tests/sanitizer/ubsan.supp"

echo "== 1. ASan + UBSan build (build-asan/) and its test suite"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release "-DKIRCHHOFF_SANITIZE=address;undefined" \
  -DKIRCHHOFF_BUILD_BENCH=OFF -DKIRCHHOFF_BUILD_DOCS=OFF | tail -n 1
cmake --build build-asan -j"$jobs"
ctest --test-dir build-asan --output-on-failure -j"$jobs" -E '^package_subdirectory$'
echo "-- sanitizer suite passed ($(elapsed))"

echo "== 2. valgrind memcheck on kirchhoff paper (build/)"
if [ ! -x build/kirchhoff ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release | tail -n 1
  cmake --build build -j"$jobs" --target kirchhoff_cli
fi
valgrind_out=$(mktemp -d)
valgrind_started=$(date +%s)
# OpenMPI's own suppressions (the program initialises MPI); errors and definite leaks fail.
valgrind --tool=memcheck --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
  --suppressions=/usr/share/openmpi/openmpi-valgrind.supp --suppressions=tests/sanitizer/valgrind.supp \
  --log-file="$valgrind_out/memcheck.log" build/kirchhoff paper --out "$valgrind_out/paper" > "$valgrind_out/paper.txt" \
  || { tail -n 60 "$valgrind_out/memcheck.log"; echo "valgrind: errors in kirchhoff paper"; exit 1; }
grep -E "ERROR SUMMARY|definitely lost" "$valgrind_out/memcheck.log" | sed 's/^==[0-9]*== /valgrind: /'
echo "-- valgrind clean: kirchhoff paper in $(( $(date +%s) - valgrind_started )) s under memcheck"
rm -rf "$valgrind_out"

echo "== 3. libFuzzer targets (build-fuzz/, clang), ${fuzz_seconds} s each"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DKIRCHHOFF_FUZZ=ON -DKIRCHHOFF_BUILD_TESTS=OFF -DKIRCHHOFF_BUILD_BENCH=OFF -DKIRCHHOFF_BUILD_DOCS=OFF \
  | tail -n 1
cmake --build build-fuzz -j"$jobs" --target fuzz_reader fuzz_closed_form fuzz_solve
rm -rf build-fuzz/seeds build-fuzz/corpus
python3 tests/fuzz/make_seeds.py . build-fuzz/seeds
mkdir -p build-fuzz/artifacts
summary=()
for target in reader closed_form solve; do
  mkdir -p "build-fuzz/corpus/$target"
  log="build-fuzz/fuzz_$target.log"
  # -timeout: one input running 60 s (wall, on a loaded machine) is a hang (a finding); -rss_limit_mb: 4 GB a finding.
  if ! "build-fuzz/tests/fuzz/fuzz_$target" "build-fuzz/corpus/$target" "build-fuzz/seeds/$target" \
       -max_total_time="$fuzz_seconds" -timeout=60 -rss_limit_mb=4096 -print_final_stats=1 \
       -artifact_prefix="build-fuzz/artifacts/$target-" > "$log" 2>&1; then
    tail -n 80 "$log"
    echo "fuzz_$target: crash (input in build-fuzz/artifacts/)"
    exit 1
  fi
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  summary+=("fuzz_$target: $executions executions in ${fuzz_seconds} s, no crash")
done
printf '%s\n' "${summary[@]}"
echo "== reliability checks passed in $(elapsed)"
